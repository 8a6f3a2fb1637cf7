"""Scenario schema, ``model``: lumped chains, plates (laminate, mesh, boundaries, damping),
the flywheel on its isolator, and the cube with its wheel units (SI units)."""

from __future__ import annotations

from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from satsim.errors import ScenarioError
from satsim.scenario.base import (
    MAX_EDGE_POINTS,
    MAX_PLATE_MESH,
    Axis,
    BottomJoint,
    Boundary,
    Mount,
    Strict,
)
from satsim.scenario.ranges import (
    Clearance,
    Coordinate,
    CoreDensity,
    CoreThickness,
    Damping,
    DampingRatio,
    Density,
    Frequency,
    Inertia,
    Length,
    Mass,
    Modulus,
    Stiffness,
    Thickness,
)


class Stage(Strict):
    """One stage of a lumped chain: a mass on a spring-dashpot to the stage below."""

    name: Annotated[str, Field(strict=True, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
    mass: Mass  # kg
    stiffness: Stiffness  # N/m
    damping: Damping  # N s/m


class LumpedModel(Strict):
    """A chain of stages from the fixed base outward; the force acts on the last mass."""

    kind: Literal["lumped"]
    chain: Annotated[list[Stage], Field(min_length=1)]
    axis: Axis = Axis.Y  # direction of motion (paper: Y = plate normal)

    @model_validator(mode="after")
    def _unique_names(self) -> LumpedModel:
        names = [s.name for s in self.chain]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"@chain: stage names must be unique; repeated: {', '.join(dup)}")
        return self


class Ply(Strict):
    """An orthotropic ply (the paper's CFRP by default; Pa, kg/m^3, m)."""

    e1: Modulus = 160e9
    e2: Modulus = 9.0e9
    g12: Modulus = 8.0e9
    g13: Modulus = 4.8e9
    g23: Modulus = 4.8e9
    nu12: Annotated[float, Field(strict=True, gt=-1, lt=0.5)] = 0.36
    density: Density = 1600.0
    thickness: Thickness = 0.15e-3


class Core(Strict):
    """Honeycomb core (the paper's aluminium honeycomb by default; Pa, kg/m^3, m)."""

    e1: Modulus = 1.57e5
    e2: Modulus = 1.57e5
    g12: Modulus = 2.954e4
    g13: Modulus = 0.0738e9
    g23: Modulus = 0.1107e9
    nu12: Annotated[float, Field(strict=True, gt=-1, lt=0.5)] = 0.33
    density: CoreDensity = 42.0
    thickness: CoreThickness = 28.8e-3
    #: Plate axis along which the core's axis 1 (the honeycomb ribbon, L: g13) runs; axis 2
    #: (g23) is the other in-plane axis.
    ribbon: Literal["x", "z"] = "x"


class Laminate(Strict):
    """Sandwich: ``face_layup_deg`` plies, core, then the mirror image (paper: [0/45/-45/90])."""

    ply: Ply = Ply()
    core: Core = Core()
    face_layup_deg: Annotated[list[Annotated[float, Field(strict=True, ge=-360, le=360)]],
                             Field(min_length=1, max_length=200)] = [0.0, 45.0, -45.0, 90.0]  # noqa: RUF012


class ElasticEdges(Strict):
    """Spring-dashpots from the plate edges to the ground (paper, Sec. 5): totals over all points.

    ``normal_points`` plate-normal elements (each gets total / normal_points) and
    ``inplane_points`` support points shared by the two in-plane directions (each gets
    total / (inplane_points / 2), as the paper's 64 elements with K/32).
    """

    normal_stiffness: Stiffness = 340_000.0  # N/m, total
    normal_damping: Damping = 2000.0  # N s/m, total
    inplane_stiffness: Stiffness = 600_000.0  # N/m, total per in-plane direction
    inplane_damping: Damping = 2000.0  # N s/m, total per in-plane direction
    normal_points: Annotated[int, Field(strict=True, ge=4, le=MAX_EDGE_POINTS)] = 60
    inplane_points: Annotated[int, Field(strict=True, ge=4, le=MAX_EDGE_POINTS)] = 64


class PlateDamping(Strict):
    """Stiffness-proportional flex damping set by a modal damping ratio at a reference frequency.

    zeta(f) = ratio * f / reference_hz (stiffness-proportional damping grows linearly with f).
    """

    ratio: DampingRatio = 0.005
    reference_hz: Frequency = 50.0


#: Mass scaling of the rotation joints with ``shear: first_order``: their inertia is this times
#: the laminate's rotary inertia (int rho y^2 dy per area). The explicit step limit grows in
#: proportion (the rotations' damped modes set it) and the modes fall by about
#: (s - 1) (I / rho_h) k^2 / 2. The default 32 gives the main job's cube an Euler step of
#: 1.35e-5 s and lowers the paper plate's and box's modes by 0.5-1 % up to 200-400 Hz
#: (docs/plate.md section 5, docs/cube.md); 4 moves them by under 0.2 % at an 8x finer step.
#: 1 is the physical section.
RotaryInertiaScale = Annotated[float, Field(strict=True, ge=1.0, le=1000.0)]


def _rotary_needs_shear(owner):
    """Refuse a rotary_inertia_scale given to a model without rotation joints."""
    if "rotary_inertia_scale" in owner.model_fields_set and owner.shear != "first_order":
        raise ValueError(f"@rotary_inertia_scale: only used with shear: first_order (the "
                         f"rotations' joints), not {owner.shear!r}; allowed: leave it out or "
                         f"set shear: first_order")
    return owner


class Plate(Strict):
    """A rectangular honeycomb plate in the x-z plane, normal +y (the paper's Y)."""

    size: Annotated[list[Length], Field(min_length=2, max_length=2)]  # [a (x), b (z)] m
    mass: Mass  # kg, total (structure + uniform non-structural mass)
    # Mesh density: triangle bases across sqrt(a b); satsim picks the near-equilateral [nx, ny]
    # with the parities the boundary needs. An explicit ``mesh: [nx, ny]`` overrides it.
    cells: Annotated[int, Field(strict=True, ge=4, le=120)] = 24
    mesh: Annotated[list[Annotated[int, Field(strict=True, ge=2, le=MAX_PLATE_MESH)]],
                    Field(min_length=2, max_length=2)] | None = None  # [nx, ny] along a, b
    boundary: Boundary
    elastic: ElasticEdges = ElasticEdges()
    laminate: Laminate = Laminate()
    damping: PlateDamping = PlateDamping()
    #: Transverse shear: "first_order" (the default) adds the laminate's transverse shear
    #: stiffness per plate direction (for a sandwich the core's S = G_c d^2 / t_c; Mindlin
    #: triangles over deflection and rotation joints; docs/plate.md); "kirchhoff" leaves it
    #: out (the plate rigid in shear, the model before 2026-12-22, kept for comparisons).
    shear: Literal["kirchhoff", "first_order"] = "first_order"
    #: A simply supported edge holds w and the rotation about its normal ("hard", Navier's
    #: support, the Kirchhoff plate's only one) or w alone ("soft", a knife edge: needs
    #: ``shear: first_order``, whose rotations are free).
    support: Literal["hard", "soft"] = "hard"
    rotary_inertia_scale: RotaryInertiaScale = 32.0

    @model_validator(mode="after")
    def _rotary_with_shear(self) -> Plate:
        return _rotary_needs_shear(self)

    @model_validator(mode="after")
    def _meshable(self) -> Plate:
        """The density must give a near-equilateral mesh inside the explicit mesh's bounds:
        about cells sqrt(a/b) triangle bases along a and cells sqrt(b/a) / (sqrt(3)/2) rows
        along b, each from 2 to MAX_PLATE_MESH."""
        if self.mesh is not None:
            return self
        a, b = self.size
        nx, ny = self.cells * (a / b) ** 0.5, self.cells * (b / a) ** 0.5 / (3 ** 0.5 / 2)
        if not (2 <= nx <= MAX_PLATE_MESH and 2 <= ny <= MAX_PLATE_MESH):
            lo = max((2 / self.cells) ** 2, (self.cells / (MAX_PLATE_MESH * 3 ** 0.5 / 2)) ** 2)
            hi = min((MAX_PLATE_MESH / self.cells) ** 2, self.cells ** 2 / 3)
            raise ValueError(
                f"@size: a {a:g} x {b:g} m plate at cells {self.cells} needs about "
                f"[{nx:.3g}, {ny:.3g}] near-equilateral cells; allowed: 2 to {MAX_PLATE_MESH} "
                f"along each side, i.e. a / b from {lo:.3g} to {hi:.3g} at cells {self.cells} "
                f"(or change model.plate.cells)")
        return self


class PlateModel(Strict):
    """A single plate; a unit normal force at ``drive_point`` (plate coordinates, m)."""

    kind: Literal["plate"]
    plate: Plate
    drive_point: Annotated[list[Coordinate], Field(min_length=2, max_length=2)] | None = None  # centre


class Hexapod(Strict):
    """Six axial spring-dashpot legs between a base and a rigid platform (Gough-Stewart layout).

    Base points in three pairs centred at 0, 120, 240 deg (``base_pair_angle_deg`` apart within
    a pair), platform points in pairs centred at 60, 180, 300 deg; each leg joins a base point
    to the nearer platform point of the neighbouring pair. Angles about the plate normal.
    """

    leg_stiffness: Stiffness = 50_000.0  # N/m, each leg
    leg_damping: Damping = 100.0  # N s/m, each leg
    base_radius: Length = 0.16  # m
    platform_radius: Length = 0.10  # m
    height: Length = 0.08  # m, between base and platform attachment planes
    base_pair_angle_deg: Annotated[float, Field(strict=True, ge=0, lt=120)] = 20.0
    platform_pair_angle_deg: Annotated[float, Field(strict=True, ge=0, lt=120)] = 20.0
    platform_mass: Mass = 1.5  # kg (paper: < 2 kg)
    platform_thickness: Thickness = 0.012  # m (a disk of platform_radius)


class Flywheel(Strict):
    """A reaction wheel as a solid cylinder on a hinge about its spin axis.

    ``mount_angle_deg`` tilts the spin axis away from the plate normal, about ``mount_axis``
    (right-hand rule): 0 = spin axis along +y (normal), 90 = in the plate plane.
    """

    mass: Mass = 8.0  # kg
    radius: Length = 0.12  # m
    thickness: Thickness = 0.06  # m
    mount_angle_deg: Annotated[float, Field(strict=True, ge=-180, le=180)] = 0.0
    mount_axis: Axis = Axis.X
    clearance: Clearance = 0.01  # m between platform top and the wheel's lowest point

    def spin_axis(self) -> np.ndarray:
        """Unit spin axis: +y tilted by mount_angle_deg about mount_axis (right-hand rule)."""
        y = np.array([0.0, 1.0, 0.0])
        if self.mount_axis is Axis.Y:
            return y
        a = np.radians(self.mount_angle_deg)
        axis = np.zeros(3)
        axis["xyz".index(self.mount_axis.value)] = 1.0
        # Rodrigues: rotate y about `axis` by a.
        return (y * np.cos(a) + np.cross(axis, y) * np.sin(a)
                + axis * np.dot(axis, y) * (1 - np.cos(a)))


class IsolatorModel(Strict):
    """Flywheel on a hexapod isolator, on rigid ground (``plate`` absent) or on a plate."""

    kind: Literal["isolator"]
    isolator: Hexapod = Hexapod()
    flywheel: Flywheel = Flywheel()
    plate: Plate | None = None
    position: Annotated[list[Coordinate], Field(min_length=2, max_length=2)] | None = None  # [x, z] m
    # "rigid": the wheel on a rigid mount (platform fixed to the ground; run_up measures the
    # load into the mount); "isolator": on the legs.
    mount: Mount = Mount.ISOLATOR

    @model_validator(mode="after")
    def _rigid_without_plate(self) -> IsolatorModel:
        if self.mount == Mount.RIGID and self.plate is not None:
            raise ValueError("@mount: 'rigid' puts the wheel on the ground; remove model.plate "
                             "or use mount: isolator")
        return self


class WheelUnit(Strict):
    """One flywheel + isolator on the cube's bottom plate.

    ``position`` is the isolator centre as fractions [x/L, z/L] of the bottom plate.
    """

    position: Annotated[list[Annotated[float, Field(strict=True, gt=0, lt=1)]],
                        Field(min_length=2, max_length=2)]
    flywheel: Flywheel = Flywheel()


def _default_wheels() -> list[WheelUnit]:
    """Two wheels at 90 deg and four at 45 deg (tilt of the spin axis from the plate normal,
    about x or z, signs alternating), on a 3 x 2 grid."""
    layout = [((0.2, 0.28), 90.0, "x"), ((0.5, 0.28), 45.0, "x"), ((0.8, 0.28), -45.0, "z"),
              ((0.2, 0.72), 45.0, "z"), ((0.5, 0.72), -45.0, "x"), ((0.8, 0.72), 90.0, "z")]
    return [WheelUnit(position=list(p), flywheel=Flywheel(mount_angle_deg=a, mount_axis=Axis(ax)))
            for p, a, ax in layout]


#: World axis ('x', 'y' or 'z') normal to each face of the cube.
CUBE_FACE_NORMALS = {"bottom": "y", "top": "y", "side_x0": "x", "side_x1": "x",
                     "side_z0": "z", "side_z1": "z"}


class CubeRibbon(Strict):
    """World axis along which each face's laminate x runs: the honeycomb core's ribbon (its
    axis 1, ``g13``) and the faces' 0 deg plies. An axis in the face's plane (not its normal).
    The defaults: x on the top and bottom, horizontal on the sides."""

    bottom: Literal["x", "y", "z"] = "x"
    top: Literal["x", "y", "z"] = "x"
    side_x0: Literal["x", "y", "z"] = "z"
    side_x1: Literal["x", "y", "z"] = "z"
    side_z0: Literal["x", "y", "z"] = "x"
    side_z1: Literal["x", "y", "z"] = "x"

    @model_validator(mode="after")
    def _in_plane(self) -> CubeRibbon:
        for face, normal in CUBE_FACE_NORMALS.items():
            if getattr(self, face) == normal:
                allowed = " or ".join(a for a in "xyz" if a != normal)
                raise ValueError(f"@{face}: {normal!r} is the face's normal; allowed: "
                                 f"{allowed} (an axis in the face's plane)")
        return self


class Cube(Strict):
    """Six honeycomb plates of edge ``size`` forming a closed box, y up (bottom plate normal).

    Edges are joined rigidly (shared edge vertices; the bending model carries the edge rotation
    across the fold), except the bottom plate's four edges when ``bottom_joint`` is elastic:
    then its edge
    points are tied to the side plates by the ``elastic`` spring-dashpots only.
    """

    size: Length = 1.145  # m; 1.145^3 = 1.5 m^3, the paper's "1.5 m^3" cube
    plate_mass: Mass = 50.0  # kg on every plate
    cells: Annotated[int, Field(strict=True, ge=4, le=60)] = 10  # triangle bases per edge
    bottom_joint: BottomJoint = BottomJoint.RIGID
    elastic: ElasticEdges = ElasticEdges()
    laminate: Laminate = Laminate()
    damping: PlateDamping = PlateDamping()
    #: As Plate.shear: "first_order" models the core's transverse shear (Mindlin triangles,
    #: rotations shared at the folds); the laminate's x runs along ``ribbon`` on every face.
    shear: Literal["kirchhoff", "first_order"] = "first_order"
    ribbon: CubeRibbon = CubeRibbon()
    rotary_inertia_scale: RotaryInertiaScale = 32.0  # as Plate's

    @model_validator(mode="after")
    def _rotary_with_shear(self) -> Cube:
        return _rotary_needs_shear(self)

    @model_validator(mode="after")
    def _ribbon_per_face(self) -> Cube:
        if "ribbon" in self.laminate.core.model_fields_set:
            raise ValueError("@laminate.core.ribbon: not used on the cube; allowed: leave it out "
                             "and give each face's ribbon axis in model.cube.ribbon (e.g. "
                             "model.cube.ribbon.top: z)")
        return self


class PayloadMounts(Strict):
    """Mount points of a payload: ``count`` points on a circle of ``radius`` around its
    footprint centre in the top plate's plane, each tied to the top plate at that point by
    spring-dashpots of ``stiffness`` and ``damping`` along x, y and z, or rigidly to the
    nearest top-plate vertex (``rigid``).
    """

    count: Annotated[int, Field(strict=True, ge=3, le=24)] = 3
    radius: Length  # m
    stiffness: Stiffness | None = None  # N/m per mount per direction
    damping: Damping | None = None  # N s/m per mount per direction
    rigid: Annotated[bool, Field(strict=True)] = False

    @model_validator(mode="after")
    def _stiffness_or_rigid(self) -> PayloadMounts:
        if self.rigid:
            given = [f for f in ("stiffness", "damping") if getattr(self, f) is not None]
            if given:
                raise ValueError(f"@{given[0]}: not used with rigid: true; allowed: leave "
                                 f"stiffness and damping out, or rigid: false")
        elif self.stiffness is None:
            raise ValueError("@stiffness: required unless rigid: true; allowed: > 0 (N/m per "
                             "mount per direction)")
        return self


class Payload(Strict):
    """A rigid payload on the cube's top plate (e.g. an optical instrument on its mounts).

    Mass centre ``height`` above the top plate's mid-surface (+y), over the footprint centre
    ``position`` ([x/L, z/L] of the top plate). Inertia about the mass centre along the
    cube's axes: ``inertia`` [Ixx, Iyy, Izz], or that of a uniform box of ``size`` [a, b, c]
    along x, y, z (exactly one of the two).
    """

    mass: Mass  # kg
    inertia: Annotated[list[Inertia], Field(min_length=3, max_length=3)] | None = None
    size: Annotated[list[Length], Field(min_length=3, max_length=3)] | None = None
    position: Annotated[list[Annotated[float, Field(strict=True, gt=0, lt=1)]],
                        Field(min_length=2, max_length=2)] = [0.5, 0.5]  # noqa: RUF012
    height: Length  # m
    mounts: PayloadMounts

    @model_validator(mode="after")
    def _one_inertia(self) -> Payload:
        if (self.inertia is None) == (self.size is None):
            which = "both were given" if self.inertia is not None else "neither was given"
            raise ValueError(f"@inertia: give exactly one of inertia ([Ixx, Iyy, Izz] kg m^2 "
                             f"about the mass centre) or size ([a, b, c] m, a uniform box); "
                             f"{which}")
        if self.inertia is not None:
            i = sorted(self.inertia)
            if i[2] > i[0] + i[1]:
                raise ValueError(f"@inertia: {self.inertia} is not a rigid body's; allowed: "
                                 f"each moment <= the sum of the other two (kg m^2)")
        return self

    def principal_inertia(self) -> np.ndarray:
        """(3,) [Ixx, Iyy, Izz] about the mass centre (kg m^2), given or of the box."""
        if self.inertia is not None:
            return np.array(self.inertia, float)
        a, b, c = self.size
        return self.mass / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])

    def footprint(self) -> np.ndarray:
        """(2,) half extents along x and z (m) of what stands on the plate: the mount circle
        and, for a box, its base."""
        half = np.full(2, self.mounts.radius)
        if self.size is not None:
            half = np.maximum(half, [0.5 * self.size[0], 0.5 * self.size[2]])
        return half


class CubeModel(Strict):
    """Cube satellite with flywheel-isolator units on its bottom plate, and optionally a
    payload on its top plate."""

    kind: Literal["cube"]
    cube: Cube = Cube()
    isolator: Hexapod = Hexapod()
    wheels: Annotated[list[WheelUnit], Field(min_length=0, max_length=12)] = Field(
        default_factory=_default_wheels)
    payload: Payload | None = None

    @model_validator(mode="after")
    def _payload_on_plate(self) -> CubeModel:
        p = self.payload
        if p is None:
            return self
        L = self.cube.size
        half = p.footprint()
        centre = np.array(p.position) * L
        if np.any(centre - half <= 0) or np.any(centre + half >= L):
            lo, hi = half / L, 1 - half / L
            raise ValueError(
                f"@payload.position: {p.position} puts the payload's footprint (half extents "
                f"x {half[0]:g}, z {half[1]:g} m: mount radius or box base) off the {L:g} m top "
                f"plate; allowed: x/L in ({lo[0]:.3g}, {hi[0]:.3g}), z/L in ({lo[1]:.3g}, "
                f"{hi[1]:.3g})")
        return self


Model = Annotated[LumpedModel | PlateModel | IsolatorModel | CubeModel,
                  Field(discriminator="kind")]


def wheel_count(model: LumpedModel | PlateModel | IsolatorModel | CubeModel) -> int:
    """Flywheels in a model: one per cube wheel unit, one on an isolator, none otherwise."""
    if isinstance(model, CubeModel):
        return len(model.wheels)
    return 1 if isinstance(model, IsolatorModel) else 0


def mount_of(model: Model, override: str | None = None) -> Mount:
    """Where a run-up's or speed map's wheels are mounted: ``override`` (a caller's choice,
    e.g. run_runup's ``mount``), else ``model.mount`` where the model has it (isolator
    models), else the isolator.

    Raises:
      ScenarioError: ``override`` is not a mount.
    """
    if override is None:
        return Mount(getattr(model, "mount", Mount.ISOLATOR))
    if override not in tuple(Mount):
        raise ScenarioError(f"model.mount: {override!r} is not allowed; allowed: "
                            f"{', '.join(repr(m.value) for m in Mount)}")
    return Mount(override)
