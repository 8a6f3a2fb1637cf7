"""Compile a generated model and resolve its inputs and outputs against the MjModel."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.errors import ScenarioError
from satsim.modelgen.types import GeneratedModel, GroundReactionTerm, SensorTerm, SpringForceTerm


@dataclass(frozen=True)
class Plant:
    """A compiled model with linear output maps.

    An output is y = W0 s + W1 ds/dt + Wu u + offset, s = sensordata, u = drive inputs.

    Attributes:
      model: the compiled MjModel.
      input_names: (n_inputs,) drive input names.
      G: (n_inputs x nu) actuator controls per unit of each input (ctrl = G[j] u_j(t)).
      output_names, output_units: (n_outputs,) names and FRF units.
      W0, W1: (n_outputs x nsensordata) weights of sensor values and of their rates.
      Wu: (n_outputs x n_inputs) direct weights of the drive inputs.
      offsets: (n_outputs,) constant part (spring reference terms).
    """

    source: GeneratedModel
    model: mujoco.MjModel
    input_names: tuple[str, ...]
    G: np.ndarray
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    W0: np.ndarray
    W1: np.ndarray
    Wu: np.ndarray
    offsets: np.ndarray

    def input_index(self, name: str) -> int:
        return self.input_names.index(name)

    def output_index(self, name: str) -> int:
        return self.output_names.index(name)


def _sensor_slice(model: mujoco.MjModel, name: str) -> tuple[int, int]:
    sensor = model.sensor(name)
    return int(sensor.adr[0]), int(sensor.dim[0])


def _spring_terms(model: mujoco.MjModel, term: SpringForceTerm) -> tuple[list[SensorTerm], float]:
    """Expand a spring-dashpot force into pos/vel sensor terms plus a constant."""
    if term.element_type == "joint":
        joint = model.joint(term.element)
        k = float(joint.stiffness[0])
        c = float(model.dof_damping[joint.dofadr[0]])
        ref = float(model.qpos_spring[joint.qposadr[0]])
    elif term.element_type == "tendon":
        t = model.tendon(term.element).id
        k = float(model.tendon_stiffness[t])
        c = float(model.tendon_damping[t])
        lo, hi = model.tendon_lengthspring[t]
        if lo != hi:
            raise ValueError(f"tendon {term.element!r} has a dead band; satsim needs one length")
        ref = float(lo)
    else:
        raise ValueError(f"unknown element type {term.element_type!r}")
    w = term.weight
    terms = [SensorTerm(f"{term.element}_pos", 0, w * k), SensorTerm(f"{term.element}_vel", 0, w * c)]
    return terms, -w * k * ref


def site_force_directions(model: mujoco.MjModel) -> np.ndarray:
    """(nu x 3) world force per unit ctrl of each site actuator at qpos0; NaN for the others."""
    d = mujoco.MjData(model)
    mujoco.mj_kinematics(model, d)
    out = np.full((model.nu, 3), np.nan)
    for a in range(model.nu):
        if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_SITE:
            site = model.actuator_trnid[a, 0]
            out[a] = d.site_xmat[site].reshape(3, 3) @ model.actuator_gear[a, :3]
    return out


def drive_directions(model: mujoco.MjModel, G: np.ndarray) -> np.ndarray:
    """(n_inputs x 3) total world force per unit of each input (site force actuators), at qpos0."""
    used = np.flatnonzero(np.any(G != 0, axis=0))
    per_actuator = site_force_directions(model)[used]
    if np.isnan(per_actuator).any():
        raise ValueError("ground reaction outputs need site force actuators as drives")
    return G[:, used] @ per_actuator


def input_matrix(model: mujoco.MjModel, generated: GeneratedModel) -> np.ndarray:
    """(n_inputs x nu) G: an input is an actuator of its name or a weighted pattern."""
    G = np.zeros((len(generated.inputs), model.nu))
    for j, name in enumerate(generated.inputs):
        pattern = generated.input_patterns.get(name, {name: 1.0})
        for act, weight in pattern.items():
            G[j, model.actuator(act).id] += weight
    return G


def compile_model(xml: str) -> mujoco.MjModel:
    """The compiled MJCF; ScenarioError where MuJoCo refuses it (values the schema allows can
    still make a model MuJoCo rejects, e.g. a mass below mjMINVAL): one line with MuJoCo's
    reason and the element it names."""
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as err:
        lines = [ln.strip() for ln in str(err).splitlines() if ln.strip()]
        reason = lines[0].removeprefix("Error: ") if lines else "unknown error"
        where = f" ({'; '.join(lines[1:])})" if len(lines) > 1 else ""
        raise ScenarioError(f"model: MuJoCo cannot compile the generated model: {reason}"
                            f"{where}; allowed: values that give every moving body a mass and "
                            f"inertia above mjMINVAL (1e-15) and finite geometry") from None


def compile_plant(generated: GeneratedModel) -> Plant:
    """Compile the MJCF and build the output maps from the compiled model."""
    model = compile_model(generated.xml)
    G = input_matrix(model, generated)
    n_out = len(generated.outputs)
    W0 = np.zeros((n_out, model.nsensordata))
    W1 = np.zeros_like(W0)
    Wu = np.zeros((n_out, G.shape[0]))
    offsets = np.zeros(n_out)
    directions = None
    for row, spec in enumerate(generated.outputs):
        for term in spec.terms:
            expanded = [term]
            if isinstance(term, SpringForceTerm):
                expanded, const = _spring_terms(model, term)
                offsets[row] += const
            elif isinstance(term, GroundReactionTerm):
                if directions is None:
                    directions = drive_directions(model, G)
                Wu[row] += term.weight * directions[:, term.axis]
                total_mass = float(model.body_subtreemass[0])
                expanded = [SensorTerm(term.momentum_sensor, term.axis,
                                       -term.weight * total_mass, rate=True)]
            for t in expanded:
                adr, dim = _sensor_slice(model, t.sensor)
                if not 0 <= t.component < dim:
                    raise ValueError(f"sensor {t.sensor!r} has {dim} components, not {t.component}")
                (W1 if t.rate else W0)[row, adr + t.component] += t.weight
    return Plant(
        source=generated,
        model=model,
        input_names=tuple(generated.inputs),
        G=G,
        output_names=tuple(o.name for o in generated.outputs),
        output_units=tuple(o.unit for o in generated.outputs),
        W0=W0,
        W1=W1,
        Wu=Wu,
        offsets=offsets,
    )
