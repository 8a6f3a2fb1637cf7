"""Finite-element reference of the cube satellite: six shell faces, joints, wheel units, FRFs."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from satsim.theory import fe_solve
from satsim.theory import shell_fe as fe
from satsim.theory.hexapod import rigid_mass_matrix, skew
from satsim.theory.wheel_unit import documented_mount_frame, spin_axis
from satsim.theory.wheel_unit_fe import (
    Flywheel,
    Hexapod,
    base_points,
    body_mass_matrix,
    leg_directions,
    platform_points,
    wheel_centre,
)

#: Faces of the box [0, L]^3 as (name, origin, edge1, edge2) in units of L; edge1 x edge2 is
#: the outward normal.
FACES = (
    ("bottom", (0, 0, 0), (1, 0, 0), (0, 0, 1)),
    ("top", (0, 1, 0), (0, 0, 1), (1, 0, 0)),
    ("side_x0", (0, 0, 0), (0, 0, 1), (0, 1, 0)),
    ("side_x1", (1, 0, 0), (0, 1, 0), (0, 0, 1)),
    ("side_z0", (0, 0, 0), (0, 1, 0), (1, 0, 0)),
    ("side_z1", (0, 0, 1), (1, 0, 0), (0, 1, 0)),
)
#: Side face under each quarter of the bottom perimeter, in arc order from corner (0, 0):
#: z = 0 (x up), x = L (z up), z = L (x down), x = 0 (z down).
PERIMETER_SIDES = ("side_z0", "side_x1", "side_z1", "side_x0")
#: Frequency band of ``mean_accel_1_100hz`` (Hz, 1 Hz grid).
MEAN_BAND_HZ = (1.0, 100.0)
#: The FRF grid of the reference (Hz).
FRF_GRID_HZ = np.arange(1.0, 201.0)


@dataclass(frozen=True)
class ElasticJoint:
    """Spring-dashpots between the bottom plate's edge and the side plates (totals, SI)."""

    normal_stiffness: float = 340_000.0
    normal_damping: float = 2000.0
    inplane_stiffness: float = 600_000.0  # per in-plane direction
    inplane_damping: float = 2000.0
    normal_points: int = 60
    inplane_points: int = 64


@dataclass(frozen=True)
class WheelUnit:
    """A flywheel on its hexapod; ``position`` = (x / L, z / L) of the base centre."""

    position: tuple[float, float]
    flywheel: Flywheel = field(default_factory=Flywheel)


@dataclass(frozen=True)
class PayloadUnit:
    """A rigid payload on the top plate (SI units; docs/payload.md's geometry).

    Mass centre ``height`` above the top plate's mid-surface over the footprint centre
    ``position`` = (x / L, z / L); ``inertia`` (3,) principal moments about the mass centre
    along x, y, z. Mount k at angle 360 k / mount_count deg from +x towards +z on a circle of
    ``mount_radius`` in the plate's mid-surface, tied to the plate at that point (shape
    functions) by a spring-dashpot along each of x, y, z.
    """

    mass: float
    inertia: tuple[float, float, float]
    position: tuple[float, float]
    height: float
    mount_count: int
    mount_radius: float
    mount_stiffness: float
    mount_damping: float = 0.0

    def centre(self, size: float) -> np.ndarray:
        """(3,) mass centre (m) on the cube of edge ``size``."""
        return np.array([self.position[0] * size, size + self.height, self.position[1] * size])

    def mount_points(self, size: float) -> np.ndarray:
        """(mount_count, 3) mount points (m) in the top plate's mid-surface."""
        a = 2 * np.pi * np.arange(self.mount_count) / self.mount_count
        x0, z0 = self.position[0] * size, self.position[1] * size
        r = self.mount_radius
        return np.column_stack([x0 + r * np.cos(a), np.full_like(a, size), z0 + r * np.sin(a)])


@dataclass(frozen=True)
class CubeSpec:
    """Everything that defines the FE cube (SI units).

    Attributes:
      size: edge L (m). plate_mass: kg per face. shell: material (its mass_per_area is
        ignored: rho_h = plate_mass / L^2). cells: quads per edge. bottom_joint: 'rigid' or
        'elastic'. damping_ratio, reference_hz: plate damping beta = 2 zeta / (2 pi f_ref) on
        the bending stiffness. isolator, wheels: the wheel units (empty: bare box).
      ribbon: {face: world axis 'x' | 'y' | 'z'} along which ``shell.shear[0]`` runs on that
        face (``shell.shear[1]`` across it); None: along each face's edge1 (FACES).
      payload: a rigid payload on the top plate, or None.
    """

    size: float
    plate_mass: float
    shell: fe.Shell
    cells: int
    bottom_joint: str = "rigid"
    elastic: ElasticJoint = field(default_factory=ElasticJoint)
    damping_ratio: float = 0.005
    reference_hz: float = 50.0
    isolator: Hexapod = field(default_factory=Hexapod)
    wheels: tuple[WheelUnit, ...] = field(default_factory=tuple)
    ribbon: dict[str, str] | None = None
    payload: PayloadUnit | None = None

    @property
    def rho_h(self) -> float:
        return self.plate_mass / self.size**2


def payload_from_model(payload) -> PayloadUnit | None:
    """PayloadUnit from a scenario's ``model.payload`` (read by attribute), None for None.

    Raises:
      ValueError: rigid mounts (the reference models spring mounts only).
    """
    if payload is None:
        return None
    mounts = payload.mounts
    if mounts.rigid:
        raise ValueError("the FE reference models spring mounts only, not mounts.rigid: true")
    if payload.inertia is not None:
        inertia = tuple(float(v) for v in payload.inertia)
    else:  # the uniform box's, written here (the reference's own, not the schema's)
        a, b, c = payload.size
        inertia = tuple(payload.mass / 12.0 * v for v in (b * b + c * c, a * a + c * c,
                                                          a * a + b * b))
    return PayloadUnit(mass=payload.mass, inertia=inertia, position=tuple(payload.position),
                       height=payload.height, mount_count=mounts.count,
                       mount_radius=mounts.radius, mount_stiffness=mounts.stiffness,
                       mount_damping=mounts.damping or 0.0)


def spec_from_model(model, shell: fe.Shell, cells: int, wheels: bool = True) -> CubeSpec:
    """CubeSpec from a ``satsim.scenario.schema.CubeModel`` (read by attribute).

    Args:
      model: the scenario's model (kind 'cube'). shell: the equivalent shell (the caller
        builds it from the laminate). cells: quads per edge. wheels: False for the bare box
        (and no payload).
    """
    c, iso, el = model.cube, model.isolator, model.cube.elastic
    units = tuple(WheelUnit(position=tuple(w.position), flywheel=Flywheel(
        mass=w.flywheel.mass, radius=w.flywheel.radius, thickness=w.flywheel.thickness,
        mount_angle_deg=w.flywheel.mount_angle_deg,
        mount_axis=getattr(w.flywheel.mount_axis, "value", w.flywheel.mount_axis),
        clearance=w.flywheel.clearance)) for w in model.wheels) if wheels else ()
    return CubeSpec(
        size=c.size, plate_mass=c.plate_mass, shell=shell, cells=cells,
        bottom_joint=c.bottom_joint,
        elastic=ElasticJoint(el.normal_stiffness, el.normal_damping, el.inplane_stiffness,
                             el.inplane_damping, el.normal_points, el.inplane_points),
        damping_ratio=c.damping.ratio, reference_hz=c.damping.reference_hz,
        isolator=Hexapod(iso.leg_stiffness, iso.leg_damping, iso.base_radius,
                         iso.platform_radius, iso.height, iso.base_pair_angle_deg,
                         iso.platform_pair_angle_deg, iso.platform_mass,
                         iso.platform_thickness),
        wheels=units, ribbon=dict(c.ribbon.model_dump()),
        payload=payload_from_model(getattr(model, "payload", None)) if wheels else None)


# -------------------------------------------------------------------------------- geometry


def face_shells(spec: CubeSpec, shell: fe.Shell | None = None) -> dict[str, fe.Shell]:
    """{face: shell} with ``shell.shear`` (default ``spec.shell``'s) laid along each face's
    element axes (e1, e2) so that its first entry runs along the face's ``spec.ribbon`` axis;
    {} without shear or ribbon.

    Raises:
      ValueError: a ribbon axis that is neither of the face's edges.
    """
    shell = shell or spec.shell
    if shell.shear is None or spec.ribbon is None:
        return {}
    out = {}
    for name, _, e1, e2 in FACES:
        axis = "xyz".index(spec.ribbon[name])
        edges = (int(np.argmax(np.abs(e1))), int(np.argmax(np.abs(e2))))
        if axis not in edges:
            raise ValueError(f"ribbon {name}: {spec.ribbon[name]!r} is not in the face's plane")
        out[name] = replace(shell, shear=shell.shear if axis == edges[0] else shell.shear[::-1])
    return out


def box_mesh(size: float, cells: int, separate_bottom: bool) -> fe.ShellMesh:
    """The six faces, ``cells`` x ``cells`` squares each, parts in FACES order.

    Coincident nodes are shared (rigid joints: all 6 DOF), except that a separate bottom keeps
    its own nodes (elastic joint).
    """
    faces = [fe.grid_mesh(size * np.array(o), size * np.array(e1), size * np.array(e2),
                          cells, cells, name) for name, o, e1, e2 in FACES]
    groups = [1 if (separate_bottom and f.part_names[0] == "bottom") else 0 for f in faces]
    return fe.merge(faces, groups)


def perimeter_point(size: float, arc: float) -> tuple[np.ndarray, str]:
    """World point (3,) at arc length ``arc`` round the bottom perimeter and its side face."""
    side = int(np.clip(arc // size, 0, 3))
    s = arc - side * size
    x, z = ((s, 0.0), (size, s), (size - s, size), (0.0, size - s))[side]
    return np.array([x, 0.0, z]), PERIMETER_SIDES[side]


def elastic_points(size: float, count: int) -> list[tuple[np.ndarray, str]]:
    """Points k = 0..count-1 at arc (k + 1/2) 4 L / count, with their side face names."""
    return [perimeter_point(size, (k + 0.5) * 4 * size / count) for k in range(count)]


def _point_row(mesh: fe.ShellMesh, part: str, point: np.ndarray, axis: np.ndarray,
               ndof: int) -> sp.csr_matrix:
    """(1, ndof) displacement along ``axis`` at ``point`` of face ``part`` (shape functions)."""
    element = fe.locate(mesh, mesh.part_names.index(part), point)
    dofs, n = fe.point_translation(mesh, element, point)
    return sp.csr_matrix((axis @ n, (np.zeros(24, int), dofs)), shape=(1, ndof))


def _spring_matrix(rows: list[sp.csr_matrix], coefficients: list[float]) -> sp.csr_matrix:
    """sum_i c_i g_i^T g_i for 1 x n rows g_i."""
    if not rows:
        return None
    g = sp.vstack(rows).tocsr()
    return (g.T @ sp.diags(np.asarray(coefficients, float)) @ g).tocsr()


# ---------------------------------------------------------------------------------- system


@dataclass(frozen=True)
class CubeSystem:
    """Assembled linear model (DOFs: 6 per shell node, 6 per wheel unit, then 6 of the payload
    if any; SI).

    Attributes:
      stiffness, mass, damping: (n, n) K, M, C.
      bending: (n, n) the plates' bending stiffness (C_plate = beta * bending).
      load: (n,) the 'all_wheels' drive: (1, 1, 1) N at every wheel centre.
      outputs: (6, n) displacement at the top centre (x, y, z) then the +x side centre.
      part_names: face names, then 'wheel_0', ..., then 'payload'.
      part_mass: list of (n, n) mass matrices of each part (sums to ``mass``).
      mesh: the shell mesh.
      gyroscopic: per wheel unit, (n, n) G_u per rad/s of that wheel's spin: the spinning rotor
        adds Omega_u G_u to the damping matrix (``imbalance_loads``' docstring).
      payload_outputs: (6, n) the payload's mass-centre translation (x, y, z) then rotation
        (x, y, z), or None without a payload.
    """

    stiffness: sp.csr_matrix
    mass: sp.csr_matrix
    damping: sp.csr_matrix
    bending: sp.csr_matrix
    load: np.ndarray
    outputs: sp.csr_matrix
    part_names: tuple[str, ...]
    part_mass: tuple[sp.csr_matrix, ...]
    mesh: fe.ShellMesh
    gyroscopic: tuple[sp.csr_matrix, ...] = ()
    payload_outputs: sp.csr_matrix | None = None

    @property
    def first_unit_dof(self) -> int:
        return self.mesh.dof_count

    @property
    def gyroscopic_common(self) -> sp.csr_matrix:
        """sum_u G_u: every wheel at one speed."""
        return sum(self.gyroscopic[1:], self.gyroscopic[0])


def stiffness_damping_beta(spec: CubeSpec) -> float:
    """beta = 2 zeta_ref / (2 pi f_ref) (s)."""
    return 2 * spec.damping_ratio / (2 * np.pi * spec.reference_hz)


def _elastic_joint(spec: CubeSpec, mesh: fe.ShellMesh, ndof: int):
    """(K, C) of the bottom-to-side spring-dashpots."""
    el, L = spec.elastic, spec.size
    rows, ks, cs = [], [], []
    axes = np.eye(3)
    plan = [(p, side, axes[1], el.normal_stiffness / el.normal_points,
             el.normal_damping / el.normal_points)
            for p, side in elastic_points(L, el.normal_points)]
    half = el.inplane_points / 2
    plan += [(p, side, axes[0] if k % 2 == 0 else axes[2], el.inplane_stiffness / half,
              el.inplane_damping / half)
             for k, (p, side) in enumerate(elastic_points(L, el.inplane_points))]
    for p, side, axis, k, c in plan:
        rows.append(_point_row(mesh, "bottom", p, axis, ndof) - _point_row(mesh, side, p, axis,
                                                                           ndof))
        ks.append(k)
        cs.append(c)
    return _spring_matrix(rows, ks), _spring_matrix(rows, cs)


def _body_point_row(body_dof: int, arm: np.ndarray, axis: np.ndarray, ndof: int
                    ) -> sp.csr_matrix:
    """(1, ndof) displacement along ``axis`` of a rigid body's point at ``arm`` from its
    reference point: axis . (u + theta x arm) = [axis, arm x axis] . [u, theta]."""
    return sp.csr_matrix((np.concatenate([axis, np.cross(arm, axis)]),
                          (np.zeros(6, int), body_dof + np.arange(6))), shape=(1, ndof))


def _legs(spec: CubeSpec, mesh: fe.ShellMesh, ndof: int, first_body_dof: int):
    """(K, C) of all wheel units' legs (plate base point to body)."""
    iso, L = spec.isolator, spec.size
    n = leg_directions(iso)
    rows = []
    for u, unit in enumerate(spec.wheels):
        origin = np.array([unit.position[0] * L, 0.0, unit.position[1] * L])
        arms = platform_points(iso) - wheel_centre(iso, unit.flywheel)
        body = first_body_dof + 6 * u
        for b, ni, ai in zip(base_points(iso) + origin, n, arms):
            rows.append(_body_point_row(body, ai, ni, ndof)
                        - _point_row(mesh, "bottom", b, ni, ndof))
    count = len(rows)
    return (_spring_matrix(rows, [iso.leg_stiffness] * count),
            _spring_matrix(rows, [iso.leg_damping] * count))


def _payload_mounts(spec: CubeSpec, mesh: fe.ShellMesh, ndof: int, body: int):
    """(K, C) of the payload's mounts: along x, y, z between its mount points and the top
    plate at the same points."""
    pl, L = spec.payload, spec.size
    centre = pl.centre(L)
    rows = [_body_point_row(body, p - centre, axis, ndof) - _point_row(mesh, "top", p, axis, ndof)
            for p in pl.mount_points(L) for axis in np.eye(3)]
    return (_spring_matrix(rows, [pl.mount_stiffness] * len(rows)),
            _spring_matrix(rows, [pl.mount_damping] * len(rows)))


def _block(matrix: np.ndarray, first: int, ndof: int) -> sp.csr_matrix:
    """A dense square block placed at DOFs first.. of an (ndof, ndof) sparse matrix."""
    b = sp.coo_matrix(matrix)
    return sp.coo_matrix((b.data, (b.row + first, b.col + first)), shape=(ndof, ndof)).tocsr()


def wheel_polar_inertia(wheel: Flywheel) -> float:
    """The solid-cylinder wheel's polar moment of inertia (kg m^2)."""
    return 0.5 * wheel.mass * wheel.radius**2


def build_system(spec: CubeSpec) -> CubeSystem:
    """Assemble K, M, C, the 'all_wheels' load and the sensor outputs of the cube."""
    elastic = spec.bottom_joint == "elastic"
    if spec.bottom_joint not in ("rigid", "elastic"):
        raise ValueError(f"bottom_joint must be 'rigid' or 'elastic', not {spec.bottom_joint!r}")
    L = spec.size
    mesh = box_mesh(L, spec.cells, separate_bottom=elastic)
    shell = fe.Shell(spec.shell.bending, spec.shell.poisson, spec.shell.membrane, spec.rho_h,
                     spec.shell.drill_factor, spec.shell.shear)
    mats = fe.assemble(mesh, shell, face_shells(spec, shell))
    nshell = mesh.dof_count
    nunits = len(spec.wheels)
    nbodies = 6 * nunits + (6 if spec.payload is not None else 0)
    ndof = nshell + nbodies

    def pad(a):
        a = sp.csr_matrix(a)
        return sp.block_diag([a, sp.csr_matrix((nbodies, nbodies))]).tocsr() if nbodies else a

    bending = pad(mats.bending)
    stiffness = pad(mats.stiffness)
    damping = stiffness_damping_beta(spec) * bending
    if elastic:
        k, c = _elastic_joint(spec, mesh, ndof)
        stiffness, damping = stiffness + k, damping + c
    if nunits:
        k, c = _legs(spec, mesh, ndof, nshell)
        stiffness, damping = stiffness + k, damping + c
    part_mass = [pad(sp.diags(pm)) for pm in mats.part_mass]
    load = np.zeros(ndof)
    gyro = []
    for u, unit in enumerate(spec.wheels):
        body = nshell + 6 * u
        part_mass.append(_block(body_mass_matrix(spec.isolator, unit.flywheel), body, ndof))
        load[body:body + 3] = 1.0
        g = np.zeros((6, 6))
        g[3:, 3:] = -wheel_polar_inertia(unit.flywheel) * skew(spin_axis(unit.flywheel))
        gyro.append(_block(g, body, ndof))
    names = mesh.part_names + tuple(f"wheel_{u}" for u in range(nunits))
    payload_outputs = None
    if spec.payload is not None:
        pl, body = spec.payload, nshell + 6 * nunits
        c0 = pl.centre(L)
        part_mass.append(_block(rigid_mass_matrix(pl.mass, c0, np.diag(pl.inertia), c0),
                                body, ndof))
        k, c = _payload_mounts(spec, mesh, ndof, body)
        stiffness, damping = stiffness + k, damping + c
        payload_outputs = sp.csr_matrix((np.ones(6), (np.arange(6), body + np.arange(6))),
                                        shape=(6, ndof))
        names += ("payload",)
    mass = sum(part_mass[1:], part_mass[0]).tocsr()
    axes = np.eye(3)
    sensors = [("top", np.array([L / 2, L, L / 2])), ("side_x1", np.array([L, L / 2, L / 2]))]
    outputs = sp.vstack([_point_row(mesh, face, p, axes[i], ndof)
                         for face, p in sensors for i in range(3)]).tocsr()
    return CubeSystem(stiffness.tocsr(), mass, damping.tocsr(), bending, load, outputs, names,
                      tuple(p.tocsr() for p in part_mass), mesh, tuple(gyro), payload_outputs)


def imbalance_loads(spec: CubeSpec, system: CubeSystem) -> np.ndarray:
    """(n_units, 2, n) complex load phasors of each wheel's imbalance per (rad/s)^2 of spin:
    [static per kg m, dynamic per kg m^2], for loads Re(phasor e^{i Omega t}).

    A wheel spins at Omega about its axis a (``wheel_unit.spin_axis``); e1, e2 = a x e1 is its
    mount frame (``wheel_unit.documented_mount_frame``) and r(t) = e1 cos(Omega t) + e2
    sin(Omega t) the direction that turns with it, at the wheel's angle 0:

    - static imbalance U_s (a mass offset along r): the force U_s Omega^2 r(t) on the housing
      at the wheel centre, phasor U_s Omega^2 (e1 - i e2);
    - dynamic imbalance U_d (a product of inertia): a couple of U_d Omega^2 turning with the
      wheel in the plane normal to a; at relative phase 0 the moment on the housing is
      U_d Omega^2 a x r(t), phasor U_d Omega^2 (e2 + i e1) (docs/runup.md's convention: Im of
      U_s Omega^2 (i, 1) and U_d Omega^2 (-1, i) along (e1, e2)). A relative phase delta
      multiplies it by e^{i delta}; a wheel angle theta both by e^{i theta}.

    The gyroscopic coupling: the rotor's angular momentum I_p Omega a turns with the housing's
    rotation theta, so the housing takes the moment -I_p Omega theta' x a: G = -I_p [a x] per
    rad/s on the unit's rotations (``CubeSystem.gyroscopic``; the rotor's polar inertia is not
    in the unit's mass: a free hinge).
    """
    n = system.stiffness.shape[0]
    out = np.zeros((len(spec.wheels), 2, n), complex)
    for u, unit in enumerate(spec.wheels):
        e1, e2, _ = documented_mount_frame(spin_axis(unit.flywheel)).T
        body = system.first_unit_dof + 6 * u
        out[u, 0, body:body + 3] = e1 - 1j * e2
        out[u, 1, body + 3:body + 6] = e2 + 1j * e1
    return out


# ----------------------------------------------------------------------------------- modes

#: Relative frequency spacing below which modes of the symmetric box count as one degenerate
#: group (the structured mesh keeps the box's symmetry to round-off, ~1e-10).
DEGENERACY_RTOL = 1e-6
#: Rigid-body modes of the free box lie below this (Hz); the first elastic mode is > 5 Hz.
RIGID_BODY_HZ = 1e-2


@dataclass(frozen=True)
class CubeModes:
    """Free-free modes of the cube.

    Attributes:
      frequencies_hz: (n,) ascending, rigid-body modes included.
      energy: (n, parts) kinetic-energy fraction of each part per mode (rows sum to 1); for a
        degenerate group, the group's mean (independent of the basis chosen in the group).
      part_names: the parts (faces, then wheel units).
      groups: index tuples of degenerate groups, in order.
      peak_share: (n,) the largest kinetic-energy fraction any one part can hold in a mode of
        the group (largest eigenvalue of Phi_g^T M_part Phi_g over parts); for a single mode,
        its largest part fraction. Tells a mode pair or triple localised on faces (e.g. 0.5:
        one face of an opposite pair) from one spread over the box (1/6).
      peak_part: (n,) the part of ``peak_share`` (the first of equals).
      shapes: (ndof, n) M-normalised shapes if asked for, else None.
    """

    frequencies_hz: np.ndarray
    energy: np.ndarray
    part_names: tuple[str, ...]
    groups: tuple[tuple[int, ...], ...]
    peak_share: np.ndarray
    peak_part: tuple[str, ...]
    shapes: np.ndarray | None = None

    def leading(self, mode: int, share: float = 0.5) -> str:
        """Parts holding at least ``share`` of the largest part's kinetic energy, '+'-joined."""
        return leading_label(self.energy[mode], self.part_names, share)


def leading_label(energy: np.ndarray, names: tuple[str, ...], share: float = 0.5) -> str:
    """Name the leading part(s) of one mode's kinetic-energy fractions (n_parts,)."""
    wheel_idx = [i for i, n in enumerate(names) if n.startswith("wheel_")]
    names = list(names)
    e = np.asarray(energy, float)
    if wheel_idx:  # all wheel units count as one part
        keep = [i for i in range(len(names)) if i not in wheel_idx]
        e = np.append(e[keep], e[wheel_idx].sum())
        names = [names[i] for i in keep] + ["wheels"]
    lead = [n for n, v in zip(names, e) if v >= share * e.max()]
    sides = {"side_x0", "side_x1", "side_z0", "side_z1"}
    if set(lead) >= sides | {"top", "bottom"}:
        return "all faces"
    if set(lead) >= sides:
        rest = [n for n in lead if n not in sides]
        return "+".join(["4 sides"] + rest)
    return "+".join(lead)


def degenerate_groups(freqs: np.ndarray, rtol: float = DEGENERACY_RTOL) -> list[list[int]]:
    """Consecutive modes within ``rtol`` (relative; absolute below RIGID_BODY_HZ) of the
    group's first, as index lists."""
    groups: list[list[int]] = []
    for i, f in enumerate(freqs):
        if groups:
            f0 = freqs[groups[-1][0]]
            if abs(f - f0) <= max(rtol * abs(f0), RIGID_BODY_HZ if abs(f0) < RIGID_BODY_HZ
                                  else 0.0):
                groups[-1].append(i)
                continue
        groups.append([i])
    return groups


def cube_modes(spec: CubeSpec, count: int, system: CubeSystem | None = None,
               keep_shapes: bool = False) -> CubeModes:
    """The lowest ``count`` free-free modes (rigid-body modes included) and their leading parts."""
    system = build_system(spec) if system is None else system
    freqs, shapes = fe_solve.modes(system.stiffness, system.mass, count)
    energy = np.column_stack([np.einsum("ij,ij->j", shapes, pm @ shapes)
                              for pm in system.part_mass])
    energy /= energy.sum(axis=1, keepdims=True)
    groups = degenerate_groups(freqs)
    share = np.zeros(len(freqs))
    part = [""] * len(freqs)
    for g in groups:
        energy[g] = energy[g].mean(axis=0)
        phi = shapes[:, g]
        peaks = [np.linalg.eigvalsh(phi.T @ (pm @ phi)).max() for pm in system.part_mass]
        best = int(np.argmax(np.round(peaks, 9)))
        share[g] = peaks[best] / np.trace(phi.T @ (system.mass @ phi)) * len(g)
        for i in g:
            part[i] = system.part_names[best]
    return CubeModes(freqs, energy, system.part_names, tuple(tuple(g) for g in groups),
                     share, tuple(part), shapes if keep_shapes else None)


def sample_matrix(system: CubeSystem, per_face: int) -> sp.csr_matrix:
    """(3 P, ndof) world translations at a per_face x per_face grid of points inside each face
    (cell centres of that grid), faces in FACES order: a mesh-independent view of a shape."""
    L = system.mesh.nodes.max()
    s = (np.arange(per_face) + 0.5) / per_face
    axes = np.eye(3)
    rows = []
    for name, o, e1, e2 in FACES:
        for a in s:
            for b in s:
                p = L * (np.array(o) + a * np.array(e1) + b * np.array(e2))
                rows.extend(_point_row(system.mesh, name, p, axes[i], system.stiffness.shape[0])
                            for i in range(3))
    return sp.vstack(rows).tocsr()


# ------------------------------------------------------------------------------------ FRFs


#: Modes kept by the reduced FRF: up to this multiple of the highest FRF frequency.
CUTOFF_FACTOR = 3.0
#: Margin on the asymptotic mode count, so that one Lanczos run passes the cutoff (the bare
#: box at 24 cells has 104 plate modes below 600 Hz against 109 from the formula).
MODE_COUNT_MARGIN = 1.25


def expected_mode_count(spec: CubeSpec, cutoff_hz: float) -> int:
    """Modes below ``cutoff_hz``, estimated: 6 rigid, 6 per wheel unit and payload, the plates'
    asymptotic count N(f) = area f / 2 sqrt(rho_h / D) for all six faces, with a margin."""
    plates = 6 * spec.size**2 * cutoff_hz / 2 * np.sqrt(spec.rho_h / spec.shell.bending)
    bodies = len(spec.wheels) + (spec.payload is not None)
    return int(MODE_COUNT_MARGIN * plates) + 6 + 6 * bodies + 10


def reduced_basis(spec: CubeSpec, system: CubeSystem, max_hz: float,
                  cutoff_factor: float = CUTOFF_FACTOR) -> np.ndarray:
    """Ritz basis of the reduced FRF up to ``max_hz`` (modes to cutoff_factor * max_hz)."""
    cutoff = cutoff_factor * max_hz
    basis, _ = fe_solve.ritz_basis(system.stiffness, system.mass, system.damping, system.load,
                                   cutoff, expected_mode_count(spec, cutoff))
    return basis


def accel_frf(spec: CubeSpec, frequencies_hz: np.ndarray = FRF_GRID_HZ, method: str = "direct",
              cutoff_factor: float = CUTOFF_FACTOR, system: CubeSystem | None = None,
              basis: np.ndarray | None = None) -> np.ndarray:
    """Complex acceleration FRFs (m/s^2 per N of the 'all_wheels' drive), (f, 6):
    top centre x, y, z, then +x side centre x, y, z.

    Args:
      method: 'direct' (one sparse LU of K - w^2 M + i w C per frequency) or 'reduced'
        (Galerkin projection, full non-proportional damping, on the modes up to
        cutoff_factor * max(frequencies) plus static and damping residuals:
        fe_solve.ritz_basis). basis: a basis from :func:`reduced_basis` to reuse.
    """
    system = build_system(spec) if system is None else system
    args = (system.stiffness, system.mass, system.damping, system.load, system.outputs,
            np.asarray(frequencies_hz, float))
    if method == "direct":
        return fe_solve.frf_direct(*args)
    if method == "reduced":
        if basis is None:
            basis = reduced_basis(spec, system, float(np.max(args[-1])), cutoff_factor)
        return fe_solve.frf_reduced(*args, basis)
    raise ValueError(f"method must be 'direct' or 'reduced', not {method!r}")


def resultants(frf: np.ndarray) -> np.ndarray:
    """(f, 2) resultant magnitudes sqrt(|h_x|^2 + |h_y|^2 + |h_z|^2) of top and side."""
    return np.column_stack([np.linalg.norm(frf[:, 0:3], axis=1),
                            np.linalg.norm(frf[:, 3:6], axis=1)])


def band_mean(values: np.ndarray, frequencies_hz: np.ndarray) -> float:
    """Trapezoid mean over the grid: trapezoid(v, f) / (f[-1] - f[0])."""
    f = np.asarray(frequencies_hz, float)
    return float(np.trapezoid(values, f) / (f[-1] - f[0]))


def mean_accel_1_100hz(spec: CubeSpec, method: str = "direct",
                       cutoff_factor: float = CUTOFF_FACTOR, system: CubeSystem | None = None
                       ) -> dict[str, float]:
    """{'top', 'side'}: mean resultant acceleration over the 1 Hz grid 1..100 Hz (m/s^2 per N)."""
    f = np.arange(MEAN_BAND_HZ[0], MEAN_BAND_HZ[1] + 0.5)
    r = resultants(accel_frf(spec, f, method, cutoff_factor, system))
    return {"top": band_mean(r[:, 0], f), "side": band_mean(r[:, 1], f)}
