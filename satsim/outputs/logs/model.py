"""What the logs draw and report of one case's compiled model (``ModelInfo``).

``model_info`` reads the compiled MjModel and the plant's input and output matrices: the
bodies logged with poses, hinges, accelerometers, tendons through sites (legs), flexes and
their drawable cells, each input's world drive direction and each output's value unit.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.simulation.plant import compile_plant, site_force_directions


@dataclass(frozen=True)
class FlexInfo:
    """One flex: its vertices in ``MjData.flexvert_xpos`` and its drawable cells.

    Attributes:
      name: flex name. vertadr, vertnum: its vertex range.
      dim: 1 (lines), 2 (triangles) or 3 (tetrahedra; drawn by their surface triangles).
      cells: (k x 2) edges for dim 1, else (k x 3) triangles, vertex ids local to the flex.
      rgba: (4,) colour, 0..1.
    """

    name: str
    vertadr: int
    vertnum: int
    dim: int
    cells: np.ndarray
    rgba: np.ndarray


@dataclass(frozen=True)
class ModelInfo:
    """What the logs draw and report of one case's compiled model.

    Attributes:
      model: the compiled MjModel.
      input_names: (n_inputs,). G: (n_inputs x nu) ctrl per unit of each input.
      drive_world: (n_inputs x 3) total world force per unit input at qpos0 (NaN for inputs
        that drive non-site actuators).
      output_names, value_units: (n_outputs,) names and units of W0 s + offset.
      W0: (n_outputs x nsensordata), offsets: (n_outputs,), complete: (n_outputs,) True where
        the output has no rate (W1) or direct (Wu) part, i.e. W0 s + offset is all of it.
      bodies, body_names: bodies logged with poses (not the world, not bare flex vertices).
      hinges: (name, qposadr, dofadr) of each hinge joint not on a flex vertex body.
      accelerometers: (sensor name, sensordata address, site name).
      tendons: (name, site ids of its path) of each tendon that runs through sites.
      flexes: FlexInfo of each flex.
      keep_dofs: (nv,) True for DOFs drawn unmagnified (those hinges without stiffness: rotors).
      extent: model size (m), MuJoCo's stat.extent.
    """

    model: mujoco.MjModel
    input_names: tuple[str, ...]
    G: np.ndarray
    drive_world: np.ndarray
    output_names: tuple[str, ...]
    value_units: tuple[str, ...]
    W0: np.ndarray
    offsets: np.ndarray
    complete: np.ndarray
    bodies: np.ndarray
    body_names: tuple[str, ...]
    hinges: tuple[tuple[str, int, int], ...]
    accelerometers: tuple[tuple[str, int, str], ...]
    tendons: tuple[tuple[str, np.ndarray], ...]
    flexes: tuple[FlexInfo, ...]
    keep_dofs: np.ndarray
    extent: float


def object_name(model: mujoco.MjModel, obj: mujoco.mjtObj, i: int, prefix: str) -> str:
    """The object's name, or prefix + its id where it has none."""
    return mujoco.mj_id2name(model, obj, i) or f"{prefix}{i}"


def value_unit(frf_unit: str) -> str:
    """Unit of an output's value from its FRF unit (per newton of drive): "N/N" -> "N"."""
    return frf_unit[:-2] if frf_unit.endswith("/N") else f"{frf_unit}*N"


def _flex_cells(model: mujoco.MjModel, f: int) -> np.ndarray:
    dim = int(model.flex_dim[f])
    if dim == 3:  # tetrahedra: draw the surface (shell fragments are triangles)
        adr, num = int(model.flex_shelldataadr[f]), int(model.flex_shellnum[f])
        return np.asarray(model.flex_shell[adr:adr + 3 * num], dtype=np.uint32).reshape(-1, 3)
    adr, num = int(model.flex_elemdataadr[f]), int(model.flex_elemnum[f])
    k = dim + 1
    return np.asarray(model.flex_elem[adr:adr + k * num], dtype=np.uint32).reshape(-1, k)


def model_info(generated, *, absolute_outputs: bool = False, plant=None) -> ModelInfo:
    """Describe ``generated`` (a GeneratedModel) for the logs; ``absolute_outputs``: its
    output units are already absolute (a run-up's N, m/s^2), not per newton of drive;
    ``plant``: ``generated`` compiled already."""
    plant = plant or compile_plant(generated)
    m = plant.model
    per_actuator = site_force_directions(m)
    G = np.asarray(plant.G, dtype=float)
    drive_world = np.full((len(G), 3), np.nan)
    for j, row in enumerate(G):
        used = row != 0
        if not np.isnan(per_actuator[used]).any():
            drive_world[j] = row[used] @ per_actuator[used]
    flex_bodies = set(np.asarray(m.flex_vertbodyid).tolist()) if m.nflex else set()
    bodies = np.array([b for b in range(1, m.nbody)
                       if b not in flex_bodies or m.body_geomnum[b] > 0], dtype=int)
    # A shell's own rotation joints (on its flex vertex bodies, with core shear) are part of
    # the shell's deformation: logged through the flex, drawn magnified; not hinge channels.
    rotor_like = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
                  and int(m.jnt_bodyid[j]) not in flex_bodies]
    hinges = tuple((object_name(m, mujoco.mjtObj.mjOBJ_JOINT, j, "joint"), int(m.jnt_qposadr[j]),
                    int(m.jnt_dofadr[j])) for j in rotor_like)
    keep = np.zeros(m.nv, dtype=bool)
    for j in rotor_like:
        if m.jnt_stiffness[j] == 0:
            keep[m.jnt_dofadr[j]] = True
    accels = tuple((object_name(m, mujoco.mjtObj.mjOBJ_SENSOR, s, "sensor"), int(m.sensor_adr[s]),
                    object_name(m, mujoco.mjtObj.mjOBJ_SITE, int(m.sensor_objid[s]), "site"))
                   for s in range(m.nsensor)
                   if m.sensor_type[s] == mujoco.mjtSensor.mjSENS_ACCELEROMETER)
    tendons = []  # spatial tendons, whose path starts at a site (not the shells' fixed ones)
    is_site = np.asarray(m.wrap_type) == mujoco.mjtWrap.mjWRAP_SITE
    for t in np.flatnonzero(is_site[m.tendon_adr]) if m.ntendon else []:
        adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
        sites = [int(m.wrap_objid[w]) for w in range(adr, adr + num) if is_site[w]]
        if len(sites) >= 2:
            tendons.append((object_name(m, mujoco.mjtObj.mjOBJ_TENDON, int(t), "tendon"),
                            np.array(sites)))
    flexes = tuple(FlexInfo(name=object_name(m, mujoco.mjtObj.mjOBJ_FLEX, f, "flex"),
                            vertadr=int(m.flex_vertadr[f]), vertnum=int(m.flex_vertnum[f]),
                            dim=int(m.flex_dim[f]), cells=_flex_cells(m, f),
                            rgba=np.array(m.flex_rgba[f], dtype=float))
                   for f in range(m.nflex))
    rate_part = np.any(plant.W1 != 0, axis=1) | np.any(plant.Wu != 0, axis=1)
    return ModelInfo(
        model=m, input_names=tuple(plant.input_names), G=G, drive_world=drive_world,
        output_names=tuple(plant.output_names),
        value_units=tuple(u if absolute_outputs else value_unit(u) for u in plant.output_units),
        W0=np.asarray(plant.W0), offsets=np.asarray(plant.offsets), complete=~rate_part,
        bodies=bodies,
        body_names=tuple(object_name(m, mujoco.mjtObj.mjOBJ_BODY, int(b), "body") for b in bodies),
        hinges=hinges, accelerometers=accels, tendons=tuple(tendons), flexes=flexes,
        keep_dofs=keep, extent=float(m.stat.extent))
