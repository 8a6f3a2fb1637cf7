"""MJCF for a honeycomb plate: an explicit MuJoCo 2D flex shell over area-lumped vertex bodies.

Each moving mesh vertex is a body with its area-lumped mass (plate plus non-structural mass)
on three world-aligned slide joints; pinned vertices are given to the world body. One
``<flex dim="2">`` with ``elastic2d="both"`` spans all vertices: an isotropic shell matched to
the laminate's membrane stiffness A and bending stiffness D (``satsim.modelgen.laminate``).
Elastic edges are spring-dashpot fixed tendons over the edge vertices' slide joints. See
docs/plate.md for the constructions and their accuracy.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

from satsim.errors import ScenarioError
from satsim.modelgen import laminate as lam
from satsim.modelgen.mjcf import fmt, new_mujoco, option, to_text
from satsim.modelgen.plate_mesh import PlateMesh, perimeter_points, plate_mesh
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.schema import Analysis, Boundary, Integrator, Method, PlateModel
from satsim.theory import plate as theory

#: Integrators under which MuJoCo 4.0.1 evaluates flex elasticity (implicit and implicitfast
#: raise a runtime error for it).
FLEX_INTEGRATORS = (Integrator.EULER, Integrator.RK4, Integrator.DISCRETE)

#: Explicit stability of a mode (omega, zeta) under MuJoCo's semi-implicit Euler (flex damping
#: is explicit): h omega < 2 (sqrt(1 + zeta^2) - zeta); undamped 2 / omega. RK4: h lambda inside
#: the RK4 stability region for both poles (undamped 2.785 / omega). Flex stiffness damping
#: makes the top mesh modes heavily damped (zeta = pi beta f), which lowers the limit.
#: A margin covers the error of the omega_max estimate.
STABILITY_MARGIN = 0.9
_RK4_IMAG_LIMIT = 2.8284271247461903  # |R(i y)| <= 1 for |y| <= 2 sqrt(2)

#: Highest natural angular frequency of the flex shell with area-lumped masses (h = a / nx):
#: omega_max^2 = (C_b sqrt(D / rho_h) / h^2)^2 + (C_m sqrt(A / rho_h) / h)^2.
#: MuJoCo 4.0.1's 2D bending is a quadratic form applied to all three coordinates, so the
#: in-plane DOFs carry the bending operator on top of the membrane (their omega^2 add, an
#: upper bound by Weyl's inequality); the top mode is in-plane below ~40 cells across.
#: (C_b, C_m): the largest values measured on 1 x 1 m (7 to 33 cells), 0.6 x 0.9, 0.5 x 1.2
#: and 2 x 1 m plates (6 to 14 cells), rounded up, per kind of mesh: pinned edges (SS,
#: clamped: C_b 6.3-7.2, C_m 2.05-2.28), free edges (free, elastic: 7.3-7.6, 2.6-2.8), free
#: edges with light corners (PlateMesh.light_corners: 12.0-12.1, 4.3). C_m is the membrane
#: part, sqrt(omega_inplane^2 - omega_bending^2) h / sqrt(A / rho_h). The tests check on
#: further plates that the estimate bounds the true omega_max from above, within 20 %
#: (1.02-1.11 x on 78 plates and meshes tried).
OMEGA_MAX_COEFFICIENTS = {"pinned": (7.3, 2.35), "free": (7.7, 2.8),
                          "free, light corners": (12.3, 4.4)}

#: Effective Poisson ratio of MuJoCo 4.0.1's 2D flex bending in its twisting (Gaussian
#: curvature) term, on equilateral meshes: bending a flat sheet to a cylinder stores D/2 per unit
#: curvature^2 but a unit twist w = xz stores 4D/3 = D (1 - nu) with nu = -1/3, whatever the
#: flex's ``poisson`` (measured on a 1 m patch at 32 and 64 cells, extrapolated; see
#: docs/plate.md). SS and clamped frequencies do not depend on it (the term integrates to zero
#: when w = 0 on the edges); free and elastic edges do.
FLEX_BENDING_NU = -1.0 / 3.0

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
      beta: flex stiffness-proportional damping (s): zeta(f) = pi beta f.
      springs: {(vertex, axis): (stiffness N/m, damping N s/m)} for elastic edges.
      normal_springs: vertices carrying the plate-normal springs (one entry per vertex).
      omega_max: estimated highest natural angular frequency (rad/s).
    """

    shell: lam.EquivalentShell
    rho_h: float
    mesh: PlateMesh
    drive: int
    beta: float
    springs: dict[tuple[int, str], tuple[float, float]]
    normal_springs: tuple[int, ...]
    omega_max: float


def damping_coefficient(ratio: float, reference_hz: float) -> float:
    """Flex Rayleigh stiffness coefficient beta (s) giving modal damping ``ratio`` at
    ``reference_hz``: beta = 2 zeta_ref / (2 pi f_ref), so zeta(f) = zeta_ref f / f_ref."""
    return 2.0 * ratio / (2.0 * np.pi * reference_hz)


def omega_max_estimate(mesh: PlateMesh, shell: lam.EquivalentShell, rho_h: float) -> float:
    """Estimated highest natural angular frequency (rad/s) of the flex plate."""
    h = mesh.cell[0]
    if mesh.pinned.any():
        kind = "pinned"
    else:
        kind = "free, light corners" if mesh.light_corners else "free"
    c_b, c_m = OMEGA_MAX_COEFFICIENTS[kind]
    bending = c_b * np.sqrt(shell.bending / rho_h) / h**2
    membrane = c_m * np.sqrt(shell.membrane / rho_h) / h
    return float(np.hypot(bending, membrane))


def _rk4_gain(z: complex) -> float:
    return abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)


def explicit_step_limit(omega: float, zeta: float, integrator: Integrator) -> float | None:
    """Largest stable timestep (s) for a mode of angular frequency ``omega`` (rad/s) and
    damping ratio ``zeta``; None for integrators that are implicit in the flex forces.

    Euler (symplectic, damping explicit): 2 (sqrt(1 + zeta^2) - zeta) / omega, exact.
    RK4: the largest h with |R(h s)| <= 1 for both poles s of the mode, by bisection
    (2.785 / omega undamped).
    """
    if integrator is Integrator.EULER:
        return 2.0 * (np.sqrt(1.0 + zeta**2) - zeta) / omega
    if integrator is not Integrator.RK4:
        return None
    if zeta < 1:
        poles = [omega * complex(-zeta, np.sqrt(1 - zeta**2))]
    else:
        r = np.sqrt(zeta**2 - 1)
        poles = [complex(-omega * (zeta - r)), complex(-omega * (zeta + r))]
    lo, hi = 0.0, 2 * _RK4_IMAG_LIMIT / omega
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if all(_rk4_gain(mid * p) <= 1 + 1e-12 for p in poles):
            lo = mid
        else:
            hi = mid
    return lo


def stable_timestep(omega_max: float, beta: float, integrator: Integrator) -> float | None:
    """Largest explicit timestep (s) for the plate, with ``STABILITY_MARGIN``; None for the
    implicit ``discrete`` integrator. The top mode has zeta = beta omega_max / 2."""
    limit = explicit_step_limit(omega_max, 0.5 * beta * omega_max, integrator)
    return None if limit is None else STABILITY_MARGIN * limit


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
        a drive point off the plate or on a support, or (time-domain methods) an explicit
        timestep above the stability limit.
    """
    plate = model.plate
    a, b = plate.size
    nx, ny = plate.mesh
    if analysis.integrator not in FLEX_INTEGRATORS:
        allowed = ", ".join(i.value for i in FLEX_INTEGRATORS)
        raise ScenarioError(
            f"analysis.integrator: {analysis.integrator.value!r} does not evaluate flex "
            f"elasticity in MuJoCo 4.0.1; allowed for plates: {allowed}")
    try:
        shell = lam.equivalent_shell(plate.laminate)
        lam.nonstructural_mass_per_area(plate.laminate, plate.mass, a * b)
    except ValueError as err:
        raise ScenarioError(f"model.plate: {err}") from None
    rho_h = plate.mass / (a * b)
    try:
        mesh = plate_mesh(a, b, nx, ny, plate.boundary.value, rho_h)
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
    w_max = omega_max_estimate(mesh, shell, rho_h)
    dt_max = stable_timestep(w_max, beta, analysis.integrator)
    time_domain = analysis.method is not Method.FREQUENCY_DOMAIN
    if time_domain and dt_max is not None and analysis.timestep_s > dt_max:
        raise ScenarioError(
            f"analysis.timestep_s: {analysis.timestep_s:g} s exceeds the "
            f"{analysis.integrator.value} stability limit of this plate, {dt_max:.3g} s "
            f"(omega_max ~ {w_max:.3g} rad/s, zeta there {0.5 * beta * w_max:.3g}, margin "
            f"{STABILITY_MARGIN:g}); lower the timestep, coarsen the mesh or use 'discrete'")
    return PlateDesign(shell=shell, rho_h=rho_h, mesh=mesh, drive=drive, beta=beta,
                       springs=springs, normal_springs=normal, omega_max=w_max)


def shear_corner_hz(model: PlateModel) -> float:
    """f_c (Hz) of the core-shear correction f = f_K (1 + f_K / f_c)^(-1/2) for this plate.

    The flex is a Kirchhoff shell: it leaves out the core's transverse shear, which lowers
    every mode. The estimate uses the geometric mean of the core's S_xz, S_yz (exact for SS
    modes with an isotropic core; within 3.5 % of the exact Mindlin result on the paper
    plate's first six SS modes, see tests/test_plate_theory.py).
    """
    plate = model.plate
    shell = lam.equivalent_shell(plate.laminate)
    sx, sz = lam.core_shear_stiffness(plate.laminate)
    rho_h = plate.mass / (plate.size[0] * plate.size[1])
    return float(theory.shear_corner_frequency(shell.bending, rho_h, np.sqrt(sx * sz)))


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


def plate_mjcf(model: PlateModel, analysis: Analysis, *, name: str,
               drive_patch: bool = False) -> GeneratedModel:
    """Build the plate MJCF with a unit +y drive force and its outputs.

    Inputs: ``drive``, 1 N along +y at the vertex nearest ``drive_point`` (default centre),
    one unit-gain site actuator. With ``drive_patch`` the newton is shared by that vertex and
    its ring neighbours in proportion to their masses (:func:`drive_patch_weights`; actuators
    ``drive`` and ``drive_v<i>``, one input pattern): the same load as h -> 0, but it hardly
    excites the mesh's stiff local modes, which cuts the time-integration error of the
    driving-point acceleration ~15x (docs/plate.md §8).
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
    h = mesh.cell[0]
    patch = drive_patch_weights(mesh, d.drive) if drive_patch else {d.drive: 1.0}
    for i in mesh.free:
        x, z = mesh.vertices[i]
        body = ET.SubElement(world, "body", name=vertex_body(i), pos=fmt([x, 0.0, z]))
        m = float(mesh.mass[i])
        # Point mass on slide joints: the rotational inertia never enters; keep it positive.
        inertia = 0.4 * m * (0.25 * h) ** 2
        ET.SubElement(body, "inertial", pos="0 0 0", mass=fmt(m), diaginertia=fmt([inertia] * 3))
        for axis, vec in _AXES.items():
            ET.SubElement(body, "joint", name=vertex_joint(i, axis), type="slide", axis=fmt(vec))
        if i == mesh.center:
            ET.SubElement(body, "site", name="center_site", size=fmt(0.01 * max(a, b)))
        if i == d.drive:
            ET.SubElement(body, "site", name="drive_site", size=fmt(0.01 * max(a, b)))
        elif drive_patch and int(i) in patch:
            ET.SubElement(body, "site", name=f"drive_site_v{i}", size=fmt(0.005 * max(a, b)))

    bodies, local = [], []
    for i, (x, z) in enumerate(mesh.vertices):
        if mesh.pinned[i]:
            bodies.append("world")
            local.append(fmt([x, 0.0, z]))
        else:
            bodies.append(vertex_body(i))
            local.append("0 0 0")
    deformable = ET.SubElement(root, "deformable")
    flex = ET.SubElement(deformable, "flex", name=_PREFIX, dim="2",
                         radius=fmt(0.5 * lam.thickness(model.plate.laminate)),
                         body=" ".join(bodies), vertex=" ".join(local),
                         element=" ".join(str(int(v)) for v in mesh.triangles.ravel()),
                         rgba="0.75 0.72 0.6 1")
    ET.SubElement(flex, "contact", contype="0", conaffinity="0", selfcollide="none")
    ET.SubElement(flex, "elasticity", young=fmt(shell.young), poisson=fmt(shell.poisson),
                  thickness=fmt(shell.thickness), damping=fmt(d.beta), elastic2d="both")

    if d.springs:
        # MuJoCo 4.0.1 rejects joint damping on flex vertex bodies: each edge spring-dashpot is
        # a fixed tendon over one vertex slide joint (length = joint displacement).
        tendons = ET.SubElement(root, "tendon")
        for (v, axis), (k, c) in sorted(d.springs.items()):
            fixed = ET.SubElement(tendons, "fixed", name=spring_tendon(v, axis), stiffness=fmt(k),
                                  damping=fmt(c), springlength="0")
            ET.SubElement(fixed, "joint", joint=vertex_joint(v, axis), coef="1")
    actuators = ET.SubElement(root, "actuator")
    ET.SubElement(actuators, "general", name="drive", site="drive_site", gear="0 1 0 0 0 0",
                  gainprm="1", biasprm="0 0 0")
    pattern = {"drive": patch[d.drive]}
    for v in sorted(patch):
        if v != d.drive:
            ET.SubElement(actuators, "general", name=f"drive_v{v}", site=f"drive_site_v{v}",
                          gear="0 1 0 0 0 0", gainprm="1", biasprm="0 0 0")
            pattern[f"drive_v{v}"] = patch[v]
    sensors = ET.SubElement(root, "sensor")
    ET.SubElement(sensors, "accelerometer", name="center_acc", site="center_site")
    outputs = [OutputSpec(name="accel_center", unit="m/s^2/N",
                          terms=(SensorTerm("center_acc", 1),),
                          description="plate-normal acceleration at the plate centre")]
    if d.drive != mesh.center:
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

    dt_max = stable_timestep(d.omega_max, d.beta, analysis.integrator)
    notes = {
        "shell": (f"E_eq = {shell.young:.6g} Pa, nu = {shell.poisson:.4f}, t_eq = "
                  f"{shell.thickness:.6g} m, D = {shell.bending:.6g} N m, A = "
                  f"{shell.membrane:.6g} N/m"),
        "mass": f"{model.plate.mass:g} kg, rho_h = {d.rho_h:.6g} kg/m^2 "
                f"(laminate {shell.mass_per_area:.6g} kg/m^2 + non-structural)",
        "mesh": (f"{len(mesh.vertices)} vertices ({len(mesh.free)} moving, nv = "
                 f"{3 * len(mesh.free)}), {len(mesh.triangles)} triangles, ends = {mesh.ends}"),
        "damping": f"flex beta = {d.beta:.6g} s: zeta(f) = {model.plate.damping.ratio:g} * f / "
                   f"{model.plate.damping.reference_hz:g} Hz",
        "stability": (f"omega_max ~ {d.omega_max:.4g} rad/s; explicit timestep limit "
                      + ("n/a (discrete)" if dt_max is None else f"{dt_max:.3g} s")),
        "known_errors": (f"Kirchhoff shell: core shear lowers a mode at f to ~f (1 + f / "
                         f"{shear_corner_hz(model):.4g} Hz)^-1/2; free/elastic edges: flex "
                         f"twisting stiffness is D (1 - nu) with nu = -1/3, not "
                         f"{shell.poisson:.3f}"),
    }
    return GeneratedModel(name=name, xml=to_text(root), inputs=("drive",),
                          outputs=tuple(outputs), notes=notes,
                          input_patterns={"drive": pattern} if drive_patch else {})
