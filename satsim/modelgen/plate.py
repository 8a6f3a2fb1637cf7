"""MJCF for a honeycomb plate: a MuJoCo 2D flex membrane plus satsim's Kirchhoff bending.

Each moving mesh vertex is a body with its area-lumped mass (plate plus non-structural mass)
on three world-aligned slide joints; pinned vertices are given to the world body. One
``<flex dim="2">`` with ``elastic2d="stretch"`` spans all vertices: the membrane of an isotropic
shell matched to the laminate's A and D (``satsim.modelgen.laminate``). The bending energy is
satsim's rotation-free Kirchhoff triangle (``satsim.modelgen.bending``) as fixed tendons on the
plate-normal slide joints, because MuJoCo's flex bending is less accurate, holds no clamp and
costs more per simulated second (docs/flex_bending.md). Elastic edges are spring-dashpot fixed tendons over the edge vertices'
slide joints. See docs/plate.md for the constructions and their accuracy.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from satsim.errors import ScenarioError
from satsim.modelgen import laminate as lam
from satsim.modelgen.bending import BendingTerm, bending_terms, plate_d_matrix
from satsim.modelgen.mindlin import mindlin_terms
from satsim.modelgen.mjcf import fmt, new_mujoco, option, to_text
from satsim.modelgen.plate_mesh import PlateMesh, perimeter_points, plate_mesh, recommended_mesh
from satsim.modelgen.shell import add_bending_tendons, add_membrane_flex
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.schema import Analysis, Boundary, Integrator, PlateModel

#: Integrators under which MuJoCo 4.x evaluates flex elasticity (implicit and implicitfast
#: raise a runtime error for it).
FLEX_INTEGRATORS = (Integrator.EULER, Integrator.RK4, Integrator.DISCRETE)

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_PREFIX = "plate"


@dataclass(frozen=True)
class PlateDesign:
    """Everything derived from the scenario before the XML is written.

    Attributes:
      shell: the equivalent isotropic shell.
      rho_h: total mass per area (kg/m^2), structure plus non-structural mass.
      mesh: the plate mesh with supports and lumped masses.
      drive: index of the driven vertex.
      beta: stiffness-proportional damping of the bending energy (s): zeta(f) = pi beta f.
      springs: {(vertex, axis): (stiffness N/m, damping N s/m)} for elastic edges.
      normal_springs: vertices carrying the plate-normal springs (one entry per vertex).
      bending: rank-one terms of the bending energy (vertex indices of ``mesh``).
      shear_stiffness: (S_x, S_z) N/m for ``shear: first_order`` (then ``bending`` holds
        the Mindlin triangle's terms over w, phi_x, phi_z: satsim.modelgen.mindlin), or None.
      rotations: (n x 2) bool for ``first_order``: which vertices have a phi_x, phi_z joint.
    """

    shell: lam.EquivalentShell
    rho_h: float
    mesh: PlateMesh
    drive: int
    beta: float
    springs: dict[tuple[int, str], tuple[float, float]]
    normal_springs: tuple[int, ...]
    bending: tuple[BendingTerm, ...]
    shear_stiffness: tuple[float, float] | None = None
    rotations: np.ndarray | None = None


def held_rotations(mesh: PlateMesh, boundary: Boundary, support: str = "hard") -> np.ndarray:
    """(n x 3) bool: (w, phi_x, phi_z) held per vertex. Pinned vertices hold w; a hard simply
    supported edge also holds the rotation about its normal (phi_z on x = 0, a; phi_x on
    z = 0, b: as the Kirchhoff plate's pinned edge), a soft one nothing more; clamped edges
    hold both."""
    held = np.zeros((len(mesh.vertices), 3), bool)
    held[:, 0] = mesh.pinned
    soft = boundary is Boundary.SIMPLY_SUPPORTED and support == "soft"
    if boundary in (Boundary.SIMPLY_SUPPORTED, Boundary.CLAMPED) and not soft:
        a, b = mesh.size
        x, z = mesh.vertices[:, 0], mesh.vertices[:, 1]
        tol = 1e-9 * max(a, b)
        on_x = mesh.pinned & ((np.abs(x) < tol) | (np.abs(x - a) < tol))
        on_z = mesh.pinned & ((np.abs(z) < tol) | (np.abs(z - b) < tol))
        clamped = boundary is Boundary.CLAMPED
        held[:, 1] = on_z | (clamped & mesh.pinned)
        held[:, 2] = on_x | (clamped & mesh.pinned)
    return held


def vertex_areas(mesh: PlateMesh) -> np.ndarray:
    """(n,) a third of the area of each triangle at every vertex (m^2)."""
    p = mesh.vertices[mesh.triangles]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
    out = np.zeros(len(mesh.vertices))
    np.add.at(out, mesh.triangles, np.repeat(area[:, None] / 3.0, 3, axis=1))
    return out


def damping_coefficient(ratio: float, reference_hz: float) -> float:
    """Rayleigh stiffness coefficient beta (s) of the bending energy giving modal damping
    ``ratio`` at ``reference_hz``: beta = 2 zeta_ref / (2 pi f_ref), so zeta(f) = zeta_ref f /
    f_ref for bending modes."""
    return 2.0 * ratio / (2.0 * np.pi * reference_hz)


def _edge_springs(model: PlateModel, mesh: PlateMesh
                  ) -> tuple[dict[tuple[int, str], tuple[float, float]], tuple[int, ...]]:
    """Split the ElasticEdges totals over perimeter points (reference.md §1, paper Sec. 5).

    ``normal_points`` points, each total / normal_points along y; ``inplane_points`` points,
    alternately along x and z, each total / (inplane_points / 2), so each in-plane direction
    gets its total exactly. Points are spread evenly by arc length around the four edges and
    snapped to edge vertices; points landing on one vertex add up on its joint.
    """
    e = model.plate.elastic
    springs: dict[tuple[int, str], list[float]] = {}

    def add(v: int, axis: str, k: float, c: float) -> None:
        acc = springs.setdefault((v, axis), [0.0, 0.0])
        acc[0] += k
        acc[1] += c

    for v in perimeter_points(mesh, e.normal_points):
        add(int(v), "y", e.normal_stiffness / e.normal_points, e.normal_damping / e.normal_points)
    half = e.inplane_points / 2
    for k, v in enumerate(perimeter_points(mesh, e.inplane_points)):
        add(int(v), "x" if k % 2 == 0 else "z", e.inplane_stiffness / half,
            e.inplane_damping / half)
    normal = tuple(sorted({v for (v, axis) in springs if axis == "y"}))
    return {key: (val[0], val[1]) for key, val in springs.items()}, normal


def design(model: PlateModel, analysis: Analysis) -> PlateDesign:
    """Validate the plate scenario and derive shell, mesh, damping and springs.

    Raises:
      ScenarioError: with the key path, for an integrator without flex elasticity, a mesh
        without a centre vertex or too far from equilateral, a mass below the laminate's own,
        or a drive point off the plate or on a support. (The time step is checked against the
        compiled model's own stability limit before stepping: satsim.simulation.stability.)
    """
    plate = model.plate
    a, b = plate.size
    if analysis.integrator not in FLEX_INTEGRATORS:
        allowed = ", ".join(i.value for i in FLEX_INTEGRATORS)
        raise ScenarioError(
            f"analysis.integrator: {analysis.integrator.value!r} does not evaluate flex "
            f"elasticity in MuJoCo 4.x; allowed for plates: {allowed}")
    try:
        shell = lam.equivalent_shell(plate.laminate)
        lam.nonstructural_mass_per_area(plate.laminate, plate.mass, a * b)
    except ValueError as err:
        raise ScenarioError(f"model.plate: {err}") from None
    rho_h = plate.mass / (a * b)
    if plate.mesh is None:
        try:
            nx, ny = recommended_mesh(a, b, plate.boundary, cells=plate.cells)
        except ValueError as err:
            raise ScenarioError(f"model.plate.cells: {err}") from None
    else:
        nx, ny = plate.mesh
    try:
        mesh = plate_mesh(a, b, nx, ny, plate.boundary, rho_h)
    except ValueError as err:
        raise ScenarioError(f"model.plate.mesh: {err}") from None
    point = (a / 2, b / 2) if model.drive_point is None else tuple(model.drive_point)
    if not (0 <= point[0] <= a and 0 <= point[1] <= b):
        raise ScenarioError(f"model.drive_point: {list(point)} is outside the plate "
                            f"[0, {a:g}] x [0, {b:g}]")
    drive = mesh.nearest(point, moving=False)
    on_edge = point[0] in (0, a) or point[1] in (0, b)
    supported = plate.boundary in (Boundary.SIMPLY_SUPPORTED, Boundary.CLAMPED)
    if mesh.pinned[drive] or (supported and on_edge):
        raise ScenarioError(f"model.drive_point: {list(point)} is on a support of the "
                            f"{plate.boundary.value} plate; choose a point inside the plate")
    springs, normal = _edge_springs(model, mesh) if plate.boundary is Boundary.ELASTIC else ({}, ())
    beta = damping_coefficient(plate.damping.ratio, plate.damping.reference_hz)
    stiffness = rotations = None
    if plate.support == "soft" and (plate.boundary is not Boundary.SIMPLY_SUPPORTED
                                    or plate.shear != "first_order"):
        raise ScenarioError(
            f"model.plate.support: 'soft' holds only the deflection of a simply supported "
            f"edge, which needs the plate's own rotations: allowed with boundary: "
            f"simply_supported and shear: first_order (here {plate.boundary.value}, "
            f"{plate.shear})")
    if plate.shear == "first_order":
        stiffness = lam.transverse_shear_stiffness(plate.laminate)
        held = held_rotations(mesh, plate.boundary, plate.support)
        terms = mindlin_terms(mesh.vertices, mesh.triangles, held,
                              plate_d_matrix(shell.bending, shell.poisson), *stiffness)
        rotations = ~held[:, 1:]
    else:
        points = np.column_stack([mesh.vertices[:, 0], np.zeros(len(mesh.vertices)),
                                  mesh.vertices[:, 1]])
        terms = bending_terms(points, mesh.triangles, bending=shell.bending,
                              poisson=shell.poisson,
                              normals=np.tile([0.0, 1.0, 0.0], (len(mesh.triangles), 1)),
                              pinned=mesh.pinned, clamped=mesh.clamped_edges)
    return PlateDesign(shell=shell, rho_h=rho_h, mesh=mesh, drive=drive, beta=beta,
                       springs=springs, normal_springs=normal, bending=tuple(terms),
                       shear_stiffness=stiffness, rotations=rotations)


def shear_corner_hz(model: PlateModel) -> float:
    """f_c = S / (2 pi sqrt(rho_h D)) (Hz) of this plate's core-shear correction
    f = f_K (1 + f_K / f_c)^(-1/2).

    The flex is a Kirchhoff shell: it leaves out the core's transverse shear, which lowers
    every mode. The estimate uses the geometric mean of the core's S_xz, S_yz (exact for SS
    modes with an isotropic core; within 3.5 % of the exact Mindlin result on the paper
    plate's first six SS modes, see tests/theory/test_plate_theory.py).
    """
    plate = model.plate
    shell = lam.equivalent_shell(plate.laminate)
    sx, sz = lam.core_shear_stiffness(plate.laminate)
    rho_h = plate.mass / (plate.size[0] * plate.size[1])
    return float(np.sqrt(sx * sz) / (2 * np.pi * np.sqrt(rho_h * shell.bending)))


def shear_corrected_hz(model: PlateModel, frequencies_hz: np.ndarray) -> np.ndarray:
    """Model (Kirchhoff) frequencies -> estimated frequencies with core shear (Hz), per mode.

    Rigid-body modes (f ~ 0) are unchanged. Report beside ``modes``: the difference is a known
    model error, not part of the MuJoCo model.
    """
    f = np.asarray(frequencies_hz, float)
    return f / np.sqrt(1.0 + np.clip(f, 0, None) / shear_corner_hz(model))


def vertex_body(i: int) -> str:
    """Body name of mesh vertex ``i``."""
    return f"{_PREFIX}_v{i}"


def vertex_joint(i: int, axis: str) -> str:
    """Slide joint of mesh vertex ``i`` along world ``axis`` ("x", "y" or "z")."""
    return f"{_PREFIX}_v{i}_{axis}"


def spring_tendon(i: int, axis: str) -> str:
    """Fixed tendon of the edge spring-dashpot on vertex ``i`` along ``axis``."""
    return f"{_PREFIX}_edge_v{i}_{axis}"


def drive_patch_weights(mesh: PlateMesh, drive: int) -> dict[int, float]:
    """{vertex: share of the drive force}: the driven vertex and its moving ring neighbours,
    in proportion to their masses (a uniform pressure over their lumped areas), summing to 1."""
    ring = np.unique(mesh.triangles[np.any(mesh.triangles == drive, axis=1)].ravel())
    ring = ring[~mesh.pinned[ring]]
    share = mesh.mass[ring] / mesh.mass[ring].sum()
    return {int(v): float(s) for v, s in zip(ring, share)}


def _moving_vertices(d: PlateDesign) -> list[int]:
    """Vertices with a body of their own: the unpinned ones and pinned ones with a rotation."""
    mesh = d.mesh
    return [int(i) for i in range(len(mesh.vertices))
            if not mesh.pinned[i] or (d.rotations is not None and d.rotations[i].any())]


def _rotary_inertia(model: PlateModel, d: PlateDesign) -> np.ndarray | None:
    """(n,) rotary inertia of each vertex's section (kg m^2) for ``first_order``, else None."""
    if d.rotations is None:
        return None
    return (model.plate.rotary_inertia_scale * lam.rotary_inertia(model.plate.laminate)
            * vertex_areas(d.mesh))


def _vertex_inertial(mesh: PlateMesh, i: int, rotary: np.ndarray | None
                     ) -> tuple[float, list[float]]:
    """(mass, diagonal inertia) of vertex ``i``'s body."""
    m = float(mesh.mass[i]) if not mesh.pinned[i] else 1e-3 * float(np.max(mesh.mass))
    # Point mass on slide joints: the rotational inertia never enters (Kirchhoff); keep it
    # positive. With rotation joints it is the section's rotary inertia about x and z.
    inertia = [0.4 * m * (0.25 * mesh.cell[0]) ** 2] * 3
    if rotary is not None:
        inertia = [float(rotary[i])] * 3  # about y: no joint, any valid value
    return m, inertia


def _add_vertex_joints(body: ET.Element, d: PlateDesign, i: int) -> None:
    """Slide joints of an unpinned vertex ``i`` and its rotation hinges, if any."""
    if not d.mesh.pinned[i]:
        for axis, vec in _AXES.items():
            ET.SubElement(body, "joint", name=vertex_joint(i, axis), type="slide",
                          axis=fmt(vec))
    if d.rotations is not None:
        # the normal's slopes: turning by q about +z tilts it to slope phi_x = q, about -x
        # to phi_z = q (so offset sites on the vertex move as the plate does)
        for k, (axis, vec) in enumerate((("px", (0.0, 0.0, 1.0)), ("pz", (-1.0, 0.0, 0.0)))):
            if d.rotations[i, k]:
                ET.SubElement(body, "joint", name=vertex_joint(i, axis), type="hinge",
                              axis=fmt(vec))


def _add_vertex_sites(body: ET.Element, d: PlateDesign, i: int, patch: dict[int, float],
                      drive_patch: bool) -> None:
    """Centre, drive and drive-patch sites on vertex ``i``'s body."""
    mesh = d.mesh
    a, b = mesh.size
    if i == mesh.center:
        ET.SubElement(body, "site", name="center_site", size=fmt(0.01 * max(a, b)))
    if i == d.drive:
        ET.SubElement(body, "site", name="drive_site", size=fmt(0.01 * max(a, b)))
    elif drive_patch and int(i) in patch:
        ET.SubElement(body, "site", name=f"drive_site_v{i}", size=fmt(0.005 * max(a, b)))


def _add_vertex_bodies(world: ET.Element, model: PlateModel, d: PlateDesign,
                       moving: list[int], patch: dict[int, float], drive_patch: bool) -> None:
    """One body per moving vertex, with its inertial, joints and sites."""
    mesh = d.mesh
    rotary = _rotary_inertia(model, d)
    for i in moving:
        x, z = mesh.vertices[i]
        body = ET.SubElement(world, "body", name=vertex_body(i), pos=fmt([x, 0.0, z]))
        m, inertia = _vertex_inertial(mesh, i, rotary)
        ET.SubElement(body, "inertial", pos="0 0 0", mass=fmt(m), diaginertia=fmt(inertia))
        _add_vertex_joints(body, d, i)
        _add_vertex_sites(body, d, i, patch, drive_patch)


def _flex_vertices(mesh: PlateMesh, moving: list[int]) -> tuple[list[str], list[str]]:
    """(body, local position) of each flex vertex: the world at its place, or its own body."""
    bodies, local = [], []
    has_body = set(moving)
    for i, (x, z) in enumerate(mesh.vertices):
        if i not in has_body:
            bodies.append("world")
            local.append(fmt([x, 0.0, z]))
        else:
            bodies.append(vertex_body(i))
            local.append("0 0 0")
    return bodies, local


def _add_edge_springs(tendons: ET.Element,
                      springs: dict[tuple[int, str], tuple[float, float]]) -> None:
    """One spring-dashpot fixed tendon per elastic-edge vertex joint."""
    # MuJoCo 4.x rejects joint damping on flex vertex bodies: each edge spring-dashpot is
    # a fixed tendon over one vertex slide joint (length = joint displacement).
    for (v, axis), (k, c) in sorted(springs.items()):
        fixed = ET.SubElement(tendons, "fixed", name=spring_tendon(v, axis), stiffness=fmt(k),
                              damping=fmt(c), springlength="0")
        ET.SubElement(fixed, "joint", joint=vertex_joint(v, axis), coef="1")


def _add_drive_actuators(root: ET.Element, patch: dict[int, float],
                         drive: int) -> dict[str, float]:
    """The drive actuators (one per patch vertex); returns the input pattern {actuator: share}."""
    actuators = ET.SubElement(root, "actuator")
    ET.SubElement(actuators, "general", name="drive", site="drive_site", gear="0 1 0 0 0 0",
                  gainprm="1", biasprm="0 0 0")
    pattern = {"drive": patch[drive]}
    for v in sorted(patch):
        if v != drive:
            ET.SubElement(actuators, "general", name=f"drive_v{v}", site=f"drive_site_v{v}",
                          gear="0 1 0 0 0 0", gainprm="1", biasprm="0 0 0")
            pattern[f"drive_v{v}"] = patch[v]
    return pattern


def _add_plate_sensors(root: ET.Element, d: PlateDesign) -> list[OutputSpec]:
    """Accelerometers and edge-spring tendon sensors; returns the outputs built on them."""
    sensors = ET.SubElement(root, "sensor")
    ET.SubElement(sensors, "accelerometer", name="center_acc", site="center_site")
    outputs = [OutputSpec(name="accel_center", unit="m/s^2/N",
                          terms=(SensorTerm("center_acc", 1),),
                          description="plate-normal acceleration at the plate centre")]
    if d.drive != d.mesh.center:
        ET.SubElement(sensors, "accelerometer", name="drive_acc", site="drive_site")
        outputs.append(OutputSpec(name="accel_drive", unit="m/s^2/N",
                                  terms=(SensorTerm("drive_acc", 1),),
                                  description="plate-normal acceleration at the drive point"))
    for (v, axis) in sorted(d.springs):
        t = spring_tendon(v, axis)
        ET.SubElement(sensors, "tendonpos", name=f"{t}_pos", tendon=t)
        ET.SubElement(sensors, "tendonvel", name=f"{t}_vel", tendon=t)
    if d.normal_springs:
        outputs.append(OutputSpec(
            name="transmissibility", unit="N/N",
            terms=tuple(SpringForceTerm("tendon", spring_tendon(v, "y"))
                        for v in d.normal_springs),
            description="plate-normal force into the ground through the edge springs per "
                        "newton of drive"))
    return outputs


def _plate_notes(model: PlateModel, d: PlateDesign) -> dict[str, str]:
    """The generated model's notes: shell, mass, mesh, bending, damping, known errors."""
    mesh, shell = d.mesh, d.shell
    notes = {
        "shell": (f"E_eq = {shell.young:.6g} Pa, nu = {shell.poisson:.4f}, t_eq = "
                  f"{shell.thickness:.6g} m, D = {shell.bending:.6g} N m, A = "
                  f"{shell.membrane:.6g} N/m"),
        "mass": f"{model.plate.mass:g} kg, rho_h = {d.rho_h:.6g} kg/m^2 "
                f"(laminate {shell.mass_per_area:.6g} kg/m^2 + non-structural)",
        "mesh": (f"{len(mesh.vertices)} vertices ({len(mesh.free)} moving, nv = "
                 f"{3 * len(mesh.free) + (0 if d.rotations is None else int(d.rotations.sum()))}"
                 f"), {len(mesh.triangles)} triangles, ends = {mesh.ends}"),
        "bending": f"{len(d.bending)} fixed tendons (rotation-free Kirchhoff triangles and "
                   f"dispersion correction); flex bending off",
        "damping": f"bending beta = {d.beta:.6g} s: zeta(f) = {model.plate.damping.ratio:g} * f / "
                   f"{model.plate.damping.reference_hz:g} Hz; membrane undamped",
        "known_errors": (f"Kirchhoff shell: core shear lowers a mode at f to ~f (1 + f / "
                         f"{shear_corner_hz(model):.4g} Hz)^-1/2"),
    }
    if d.rotations is not None:
        sx, sz = d.shear_stiffness
        notes["bending"] = (f"{len(d.bending)} fixed tendons: Mindlin triangles (bending and "
                            f"transverse shear over w, phi_x, phi_z; satsim.modelgen.mindlin)")
        notes["shear"] = (f"first order: S_x = {sx:.6g}, S_z = {sz:.6g} N/m, rotary inertia "
                          f"{model.plate.rotary_inertia_scale:g} x the laminate's "
                          f"(model.plate.rotary_inertia_scale; docs/plate.md section 5)")
        notes["known_errors"] = ("the explicit step is set by the rotations' damped mesh "
                                 "modes, several times finer than the Kirchhoff plate's "
                                 "(docs/plate.md section 5)")
    return notes


def plate_mjcf(model: PlateModel, analysis: Analysis, *, name: str,
               drive_patch: bool = False, flex_bending: bool = False) -> GeneratedModel:
    """Build the plate MJCF with a unit +y drive force and its outputs.

    Inputs: ``drive``, 1 N along +y at the vertex nearest ``drive_point`` (default centre),
    one unit-gain site actuator. With ``drive_patch`` the newton is shared by that vertex and
    its ring neighbours in proportion to their masses (:func:`drive_patch_weights`; actuators
    ``drive`` and ``drive_v<i>``, one input pattern): the same load as h -> 0, but it hardly
    excites the mesh's stiff local modes, which cuts the time-integration error of the
    driving-point acceleration ~15x (docs/plate.md §8).
    ``flex_bending`` (comparisons only: tests, bench, docs/flex_bending.md) uses MuJoCo's
    own flex bending (4.2: CR1) (``elastic2d="both"``, flex damping beta) instead of satsim's tendons.
    Outputs: ``accel_center`` (y acceleration of the centre vertex, m/s^2 per N), and for the
    elastic boundary ``transmissibility`` (sum of the plate-normal edge spring-dashpot forces
    into the ground per newton of drive).
    """
    d = design(model, analysis)
    mesh, shell = d.mesh, d.shell
    a, b = mesh.size
    root = new_mujoco(name)
    option(root, analysis)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos=fmt([a / 2, 2.0 * max(a, b), b / 2]), dir="0 -1 0",
                  directional="true")
    patch = drive_patch_weights(mesh, d.drive) if drive_patch else {d.drive: 1.0}
    moving = _moving_vertices(d)
    _add_vertex_bodies(world, model, d, moving, patch, drive_patch)
    bodies, local = _flex_vertices(mesh, moving)
    deformable = ET.SubElement(root, "deformable")
    add_membrane_flex(deformable, _PREFIX, bodies=bodies, vertex=local,
                      triangles=mesh.triangles, shell=shell,
                      radius=0.5 * lam.thickness(model.plate.laminate), rgba="0.75 0.72 0.6 1",
                      flex_bending_beta=d.beta if flex_bending else None)
    tendons = ET.SubElement(root, "tendon")
    if not flex_bending:
        add_bending_tendons(tendons, list(d.bending), joint=vertex_joint, beta=d.beta,
                            prefix=f"{_PREFIX}_bend")
    if d.rotations is not None and flex_bending:
        raise ValueError("flex_bending compares Kirchhoff plates: shear must be kirchhoff")
    if d.springs:
        _add_edge_springs(tendons, d.springs)
    pattern = _add_drive_actuators(root, patch, d.drive)
    outputs = _add_plate_sensors(root, d)
    return GeneratedModel(name=name, xml=to_text(root), inputs=("drive",),
                          outputs=tuple(outputs), notes=_plate_notes(model, d),
                          input_patterns={"drive": pattern} if drive_patch else {})
