"""Scenario schema: the validated, typed form of a scenario YAML (SI units, Hz)."""

from __future__ import annotations

import enum
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag, model_validator

# Numbers are strict: a YAML string such as "8" is a type error, not a silent conversion.
PositiveFloat = Annotated[float, Field(strict=True, gt=0)]
NonNegativeFloat = Annotated[float, Field(strict=True, ge=0)]

#: Fewest time steps per period of the highest drive frequency. Below ~20 the zero-order-hold
#: of the drive and the integrator's phase error exceed 0.1 dB (see bench/integrator_error.py).
MIN_STEPS_PER_PERIOD = 20
#: Most time steps one time-domain run may take (per drive input and multisine run): 27x the
#: longest shipped run (a lumped chain's 80 sine dwells, 1.8e6 steps); beyond it a run takes
#: days and its per-step bookkeeping gigabytes (a run-up's frame selection holds a few
#: values per step).
MAX_TIME_STEPS = 50_000_000


#: Most cells along one side of a plate mesh (``model.plate.mesh``, or what ``cells`` implies).
MAX_PLATE_MESH = 200


class Strict(BaseModel):
    """Base for every scenario section: unknown keys are errors, records are frozen, numbers
    are finite (inf and nan are errors)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class Integrator(str, enum.Enum):
    """MuJoCo integrators satsim allows (flex elasticity needs Euler, RK4 or discrete)."""

    EULER = "Euler"
    RK4 = "RK4"
    IMPLICIT = "implicit"
    IMPLICITFAST = "implicitfast"
    DISCRETE = "discrete"


class Method(str, enum.Enum):
    """How the response is computed."""

    SINE_DWELL = "sine_dwell"
    FREQUENCY_DOMAIN = "frequency_domain"
    MULTISINE = "multisine"  # all lines at once, periodic (analysis.multisine)
    RUN_UP = "run_up"  # wheel speed sweep with imbalance excitation (analysis.run_up)


#: Methods that compute an FRF on ``analysis.frequencies_hz`` (a run-up sweeps wheel speed).
FRF_METHODS = (Method.SINE_DWELL, Method.FREQUENCY_DOMAIN, Method.MULTISINE)
#: Methods that step MuJoCo through sines of ``analysis.frequencies_hz``.
TIME_DOMAIN_FRF_METHODS = (Method.SINE_DWELL, Method.MULTISINE)


class ExcitationKind(str, enum.Enum):
    """What drives the model."""

    UNIT_FORCE = "unit_force"  # the paper's unit forces at the drive inputs (FRF methods)
    IMBALANCE = "imbalance"  # wheel imbalance loads (run_up)


class InitialState(str, enum.Enum):
    """Where each dwell starts."""

    LINEAR_STEADY_STATE = "linear_steady_state"
    REST = "rest"


class Axis(str, enum.Enum):
    X = "x"
    Y = "y"
    Z = "z"


class Mount(enum.StrEnum):
    """What carries an isolator model's wheel."""

    ISOLATOR = "isolator"  # the hexapod's legs
    RIGID = "rigid"  # the platform fixed to the ground


class BottomJoint(enum.StrEnum):
    """How the cube's bottom plate is joined to the side plates."""

    RIGID = "rigid"  # shared edge vertices
    ELASTIC = "elastic"  # the elastic spring-dashpots only


class Spacing(enum.StrEnum):
    """Spacing of a grid of values between two ends."""

    LINEAR = "linear"
    LOG = "log"


class MultisinePhases(enum.StrEnum):
    """Phases of a multisine's lines."""

    SCHROEDER = "schroeder"
    RANDOM = "random"  # seeded


class ProfileKind(enum.StrEnum):
    """Shape of a run-up's speed profile."""

    LINEAR = "linear"  # a constant acceleration ramp
    STEPPED = "stepped"  # speed plateaus


class SpeedControl(enum.StrEnum):
    """How a run-up's wheel speed is made."""

    PRESCRIBED = "prescribed"
    TORQUE = "torque"


class MotorReaction(enum.StrEnum):
    """Where a run-up motor's feedforward torque reacts (RunUp)."""

    STRUCTURE = "structure"
    INERTIAL = "inertial"


# ----------------------------------------------------------------------------------- model


class Stage(Strict):
    """One stage of a lumped chain: a mass on a spring-dashpot to the stage below."""

    name: Annotated[str, Field(strict=True, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
    mass: PositiveFloat  # kg
    stiffness: PositiveFloat  # N/m
    damping: NonNegativeFloat  # N s/m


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

    e1: PositiveFloat = 160e9
    e2: PositiveFloat = 9.0e9
    g12: PositiveFloat = 8.0e9
    g13: PositiveFloat = 4.8e9
    g23: PositiveFloat = 4.8e9
    nu12: Annotated[float, Field(strict=True, gt=-1, lt=0.5)] = 0.36
    density: PositiveFloat = 1600.0
    thickness: PositiveFloat = 0.15e-3


class Core(Strict):
    """Honeycomb core (the paper's aluminium honeycomb by default; Pa, kg/m^3, m)."""

    e1: PositiveFloat = 1.57e5
    e2: PositiveFloat = 1.57e5
    g12: PositiveFloat = 2.954e4
    g13: PositiveFloat = 0.0738e9
    g23: PositiveFloat = 0.1107e9
    nu12: Annotated[float, Field(strict=True, gt=-1, lt=0.5)] = 0.33
    density: PositiveFloat = 42.0
    thickness: PositiveFloat = 28.8e-3


class Laminate(Strict):
    """Sandwich: ``face_layup_deg`` plies, core, then the mirror image (paper: [0/45/-45/90])."""

    ply: Ply = Ply()
    core: Core = Core()
    face_layup_deg: Annotated[list[float], Field(min_length=1)] = [0.0, 45.0, -45.0, 90.0]


class Boundary(str, enum.Enum):
    """Plate edge condition."""

    FREE = "free"
    SIMPLY_SUPPORTED = "simply_supported"
    CLAMPED = "clamped"
    ELASTIC = "elastic"


class ElasticEdges(Strict):
    """Spring-dashpots from the plate edges to the ground (paper, Sec. 5): totals over all points.

    ``normal_points`` plate-normal elements (each gets total / normal_points) and
    ``inplane_points`` support points shared by the two in-plane directions (each gets
    total / (inplane_points / 2), as the paper's 64 elements with K/32).
    """

    normal_stiffness: PositiveFloat = 340_000.0  # N/m, total
    normal_damping: NonNegativeFloat = 2000.0  # N s/m, total
    inplane_stiffness: PositiveFloat = 600_000.0  # N/m, total per in-plane direction
    inplane_damping: NonNegativeFloat = 2000.0  # N s/m, total per in-plane direction
    normal_points: Annotated[int, Field(strict=True, ge=4)] = 60
    inplane_points: Annotated[int, Field(strict=True, ge=4)] = 64


class PlateDamping(Strict):
    """Stiffness-proportional flex damping set by a modal damping ratio at a reference frequency.

    zeta(f) = ratio * f / reference_hz (stiffness-proportional damping grows linearly with f).
    """

    ratio: NonNegativeFloat = 0.005
    reference_hz: PositiveFloat = 50.0


class Plate(Strict):
    """A rectangular honeycomb plate in the x-z plane, normal +y (the paper's Y)."""

    size: Annotated[list[PositiveFloat], Field(min_length=2, max_length=2)]  # [a (x), b (z)] m
    mass: PositiveFloat  # kg, total (structure + uniform non-structural mass)
    # Mesh density: triangle bases across sqrt(a b); satsim picks the near-equilateral [nx, ny]
    # with the parities the boundary needs. An explicit ``mesh: [nx, ny]`` overrides it.
    cells: Annotated[int, Field(strict=True, ge=4, le=120)] = 24
    mesh: Annotated[list[Annotated[int, Field(strict=True, ge=2, le=MAX_PLATE_MESH)]],
                    Field(min_length=2, max_length=2)] | None = None  # [nx, ny] along a, b
    boundary: Boundary
    elastic: ElasticEdges = ElasticEdges()
    laminate: Laminate = Laminate()
    damping: PlateDamping = PlateDamping()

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
    drive_point: Annotated[list[float], Field(min_length=2, max_length=2)] | None = None  # centre


class Hexapod(Strict):
    """Six axial spring-dashpot legs between a base and a rigid platform (Gough-Stewart layout).

    Base points in three pairs centred at 0, 120, 240 deg (``base_pair_angle_deg`` apart within
    a pair), platform points in pairs centred at 60, 180, 300 deg; each leg joins a base point
    to the nearer platform point of the neighbouring pair. Angles about the plate normal.
    """

    leg_stiffness: PositiveFloat = 50_000.0  # N/m, each leg
    leg_damping: NonNegativeFloat = 100.0  # N s/m, each leg
    base_radius: PositiveFloat = 0.16  # m
    platform_radius: PositiveFloat = 0.10  # m
    height: PositiveFloat = 0.08  # m, between base and platform attachment planes
    base_pair_angle_deg: Annotated[float, Field(strict=True, ge=0, lt=120)] = 20.0
    platform_pair_angle_deg: Annotated[float, Field(strict=True, ge=0, lt=120)] = 20.0
    platform_mass: PositiveFloat = 1.5  # kg (paper: < 2 kg)
    platform_thickness: PositiveFloat = 0.012  # m (a disk of platform_radius)


class Flywheel(Strict):
    """A reaction wheel as a solid cylinder on a hinge about its spin axis.

    ``mount_angle_deg`` tilts the spin axis away from the plate normal, about ``mount_axis``
    (right-hand rule): 0 = spin axis along +y (normal), 90 = in the plate plane.
    """

    mass: PositiveFloat = 8.0  # kg
    radius: PositiveFloat = 0.12  # m
    thickness: PositiveFloat = 0.06  # m
    mount_angle_deg: Annotated[float, Field(strict=True, ge=-180, le=180)] = 0.0
    mount_axis: Axis = Axis.X
    clearance: NonNegativeFloat = 0.01  # m between platform top and the wheel's lowest point

    def spin_axis(self) -> np.ndarray:
        """Unit spin axis: +y tilted by mount_angle_deg about mount_axis (right-hand rule)."""
        y = np.array([0.0, 1.0, 0.0])
        if self.mount_axis is Axis.Y:
            return y
        a = np.radians(self.mount_angle_deg)
        axis = np.zeros(3)
        axis["xyz".index(self.mount_axis.value)] = 1.0
        # Rodrigues: rotate y about `axis` by a.
        return y * np.cos(a) + np.cross(axis, y) * np.sin(a) + axis * np.dot(axis, y) * (1 - np.cos(a))


class IsolatorModel(Strict):
    """Flywheel on a hexapod isolator, on rigid ground (``plate`` absent) or on a plate."""

    kind: Literal["isolator"]
    isolator: Hexapod = Hexapod()
    flywheel: Flywheel = Flywheel()
    plate: Plate | None = None
    position: Annotated[list[float], Field(min_length=2, max_length=2)] | None = None  # [x, z]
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


class Cube(Strict):
    """Six honeycomb plates of edge ``size`` forming a closed box, y up (bottom plate normal).

    Edges are joined rigidly (shared edge vertices; the bending model carries the edge rotation
    across the fold), except the bottom plate's four edges when ``bottom_joint`` is elastic:
    then its edge
    points are tied to the side plates by the ``elastic`` spring-dashpots only.
    """

    size: PositiveFloat = 1.145  # m; 1.145^3 = 1.5 m^3, the paper's "1.5 m^3" cube
    plate_mass: PositiveFloat = 50.0  # kg on every plate
    cells: Annotated[int, Field(strict=True, ge=4, le=60)] = 10  # triangle bases per edge
    bottom_joint: BottomJoint = BottomJoint.RIGID
    elastic: ElasticEdges = ElasticEdges()
    laminate: Laminate = Laminate()
    damping: PlateDamping = PlateDamping()


class CubeModel(Strict):
    """Cube satellite with flywheel-isolator units on its bottom plate."""

    kind: Literal["cube"]
    cube: Cube = Cube()
    isolator: Hexapod = Hexapod()
    wheels: Annotated[list[WheelUnit], Field(min_length=0, max_length=12)] = Field(
        default_factory=_default_wheels)


Model = Annotated[LumpedModel | PlateModel | IsolatorModel | CubeModel,
                  Field(discriminator="kind")]


def wheel_count(model: LumpedModel | PlateModel | IsolatorModel | CubeModel) -> int:
    """Flywheels in a model: one per cube wheel unit, one on an isolator, none otherwise."""
    if isinstance(model, CubeModel):
        return len(model.wheels)
    return 1 if isinstance(model, IsolatorModel) else 0

# -------------------------------------------------------------------------------- analysis


class FrequencyGrid(Strict):
    """A linear or logarithmic grid of drive frequencies (Hz), both ends included."""

    spacing: Spacing
    start_hz: PositiveFloat
    stop_hz: PositiveFloat
    count: Annotated[int, Field(strict=True, ge=1, le=100_000)]

    @model_validator(mode="after")
    def _ordered(self) -> FrequencyGrid:
        if self.stop_hz < self.start_hz:
            raise ValueError(
                f"@stop_hz: stop_hz ({self.stop_hz:g}) must be >= start_hz ({self.start_hz:g})"
            )
        return self

    def values(self) -> np.ndarray:
        if self.spacing == Spacing.LINEAR:
            return np.linspace(self.start_hz, self.stop_hz, self.count)
        return np.geomspace(self.start_hz, self.stop_hz, self.count)


def _frequencies_tag(value: Any) -> str | None:
    if isinstance(value, (list, tuple)):
        return "list"
    if isinstance(value, dict):
        return "grid"
    return None


Frequencies = Annotated[
    Annotated[Annotated[list[PositiveFloat], Field(min_length=1)], Tag("list")] | Annotated[FrequencyGrid, Tag("grid")],
    Discriminator(
        _frequencies_tag,
        custom_error_type="frequencies_type",
        custom_error_message="expected a list of frequencies in Hz or a grid "
        "{spacing: linear|log, start_hz, stop_hz, count}",
    ),
]


class Settle(Strict):
    """Settling before the measured window: the larger of ``cycles`` periods and ``min_time_s``."""

    initial_state: InitialState = InitialState.LINEAR_STEADY_STATE
    cycles: NonNegativeFloat = 4.0
    min_time_s: NonNegativeFloat = 0.02


class Dwell(Strict):
    """Measured window: the larger of ``cycles`` periods and ``min_time_s``."""

    cycles: PositiveFloat = 8.0
    min_time_s: NonNegativeFloat = 0.02


class Multisine(Strict):
    """Periodic multisine: lines at multiples of ``resolution_hz`` nearest the requested
    frequencies; ``settle_periods`` discarded, then ``periods`` measured (the last gives the
    FRF; with two or more, the change between the last two is the residual transient).

    ``runs`` simulations started from the linearised periodic steady state at evenly spaced
    phases of the period (run r at r T / runs) step in parallel threads. Under Euler with one
    measured period and no settling they start on the Euler step's own periodic orbit and
    split the period between them (run r steps from r T / runs to the next run's start): the
    joined period gives the FRF, and the state mismatch at the joins gives each line's
    residual transient; two runs on two cores cost the wall time of half a period. Otherwise
    each run steps every period and the FRF is their mean; with one measured period the
    change between the first two runs is the residual transient. 0: one run per available
    core (at least two when ``periods`` is 1 and the period is not split).
    """

    resolution_hz: PositiveFloat = 1.0
    periods: Annotated[int, Field(strict=True, ge=1, le=100)] = 2
    settle_periods: Annotated[int, Field(strict=True, ge=0, le=100)] = 0
    runs: Annotated[int, Field(strict=True, ge=0, le=64)] = 1
    phases: MultisinePhases = MultisinePhases.SCHROEDER
    seed: Annotated[int, Field(strict=True, ge=0)] = 0


class ImbalanceMethod(str, enum.Enum):
    """How imbalance loads are made."""

    APPLIED = "applied"  # forces/torques computed each step from the wheel's angle and speed
    PHYSICAL = "physical"  # rotor with an offset mass and a product of inertia; MuJoCo makes them


class Harmonic(Strict):
    """One Masterson-Miller harmonic: amplitude C * Omega^2 at h times the wheel speed."""

    harmonic: PositiveFloat  # h_i (1 = imbalance)
    radial_force: NonNegativeFloat = 0.0  # C_i, N / (rad/s)^2
    axial_force: NonNegativeFloat = 0.0  # N / (rad/s)^2
    radial_torque: NonNegativeFloat = 0.0  # N m / (rad/s)^2


class Imbalance(Strict):
    """Wheel disturbance model (the same for every wheel of the model). Defaults: Honeywell
    HR12 (12 N m s) as tabulated in Basilisk's reaction-wheel library: U_s = 1.5e-6 kg m
    (static), U_d = 2.2e-7 kg m^2 (dynamic).

    ``phases_deg``: each wheel's angle at t = 0 (where its imbalance starts), one per wheel
    in model order (model.wheels for a cube, one for an isolator). Default: wheel 0 at 0,
    the others drawn uniformly in [0, 360) from ``seed`` (satsim.pipeline.runup.wheel_phases).
    """

    static: NonNegativeFloat = 1.5e-6  # U_s, kg m: radial force U_s Omega^2
    dynamic: NonNegativeFloat = 2.2e-7  # U_d, kg m^2: radial torque U_d Omega^2
    harmonics: list[Harmonic] = []
    seed: Annotated[int, Field(strict=True, ge=0)] = 0  # phases of the harmonics and wheels
    phases_deg: list[Annotated[float, Field(strict=True, ge=-360, le=360)]] | None = None
    method: ImbalanceMethod = ImbalanceMethod.APPLIED
    source: str = "Honeywell HR12, Basilisk simulation framework reaction wheel table"

    def orders(self) -> tuple[float, ...]:
        """Orders with a non-zero load, ascending (1 if there is any imbalance); the same set
        as ``satsim.excitation.imbalance.disturbance_model(self).orders()``."""
        out = {1.0} if self.static > 0 or self.dynamic > 0 else set()
        out |= {float(h.harmonic) for h in self.harmonics
                if max(h.radial_force, h.axial_force, h.radial_torque) > 0}
        return tuple(sorted(out))


class Excitation(Strict):
    """What drives the model: the paper's unit forces, or wheel imbalance."""

    kind: ExcitationKind = ExcitationKind.UNIT_FORCE
    imbalance: Imbalance = Imbalance()


class SpeedProfile(Strict):
    """Wheel speed against time for a run-up."""

    kind: ProfileKind = ProfileKind.LINEAR
    start_rpm: PositiveFloat = 1000.0
    stop_rpm: PositiveFloat = 8000.0
    duration_s: PositiveFloat = 20.0
    steps: Annotated[int, Field(strict=True, ge=1)] = 8  # plateaus, for kind: stepped
    control: SpeedControl = SpeedControl.PRESCRIBED


class RunUp(Strict):
    """A run-up sweep: wheel speed profile and order tracking settings.

    ``motor_reaction``: where the motor's feedforward torque I dOmega/dt reacts.
    ``structure``: on the wheel's housing (a real motor; on a free-floating satellite the
    run-up turns the whole satellite). ``inertial``: on inertial space (an ideal attitude
    control absorbs the spin-up momentum; the structure sees the imbalance loads, the
    gyroscopic coupling and the servo's drift corrections only).
    """

    profile: SpeedProfile = SpeedProfile()
    orders: Annotated[list[PositiveFloat], Field(min_length=1)] = [1.0]
    motor_reaction: MotorReaction = MotorReaction.STRUCTURE

    def top_speed_rpm(self) -> float:
        return max(self.profile.start_rpm, self.profile.stop_rpm)


class Analysis(Strict):
    """How the response is computed. ``frequencies_hz`` belongs to the FRF methods (required
    there); a run-up takes its frequencies from ``run_up`` (wheel speed times order)."""

    method: Method = Method.SINE_DWELL
    frequencies_hz: Frequencies | None = None
    timestep_s: Annotated[float, Field(strict=True, gt=0, le=0.01)] = 1e-4
    integrator: Integrator = Integrator.RK4
    force_amplitude_n: PositiveFloat = 1.0
    settle: Settle = Settle()
    dwell: Dwell = Dwell()
    multisine: Multisine = Multisine()  # used when method is multisine
    run_up: RunUp = RunUp()  # used when method is run_up
    threads: Annotated[int, Field(strict=True, ge=0, le=256)] = 0  # 0 = all available cores

    def frequencies(self) -> np.ndarray:
        """Drive frequencies in Hz, sorted, duplicates removed (empty for a run-up without
        ``frequencies_hz``)."""
        f = self.frequencies_hz
        if f is None:
            return np.zeros(0)
        values = f.values() if isinstance(f, FrequencyGrid) else np.asarray(f, dtype=float)
        return np.unique(values)

    @model_validator(mode="after")
    def _resolvable(self) -> Analysis:
        if self.method in FRF_METHODS and self.frequencies_hz is None:
            raise ValueError(
                f"@frequencies_hz: required field is missing for analysis.method "
                f"{self.method.value!r}; allowed: a list of frequencies in Hz or a grid "
                f"{{spacing: linear|log, start_hz, stop_hz, count}}")
        if self.method not in TIME_DOMAIN_FRF_METHODS:
            return self
        fmax = float(np.max(self.frequencies()))
        limit = 1.0 / (MIN_STEPS_PER_PERIOD * self.timestep_s)
        if fmax > limit:
            raise ValueError(
                f"@frequencies_hz: frequency {fmax:g} Hz cannot be resolved with timestep_s = {self.timestep_s:g}: "
                f"allowed frequencies are <= 1/({MIN_STEPS_PER_PERIOD} * timestep_s) = "
                f"{limit:g} Hz; lower the frequency or the timestep"
            )
        return self


# --------------------------------------------------------------------------------- outputs


class Log(Strict):
    """Time-domain logs: log.mcap (MCAP, JSON-schema channels) and recording.rrd (Rerun).

    Of each dwell the last ``periods`` periods are kept, ``frames_per_period`` frames each. Of a
    multisine the last period is kept, with ``frames_per_period`` frames per period of its
    highest line (at most 1000 frames). A run-up keeps ``frames_per_period`` frames per period
    of its highest order at the current speed (equally spaced in wheel angle) over the whole
    sweep if that is at most 2000 frames (``simulation.runup.MAX_LOG_FRAMES``); otherwise
    bursts of ``periods`` periods of that order at that rate, as many as fit in 2000 frames
    (62 with the defaults), starting at evenly spaced times.
    ``magnify`` scales deformations in the Rerun view (default: automatic, so the largest
    displacement shows as ~5 % of the model's size).
    """

    mcap: bool = True
    rerun: bool = True
    frames_per_period: Annotated[int, Field(strict=True, ge=2, le=1000)] = 16
    periods: Annotated[float, Field(strict=True, gt=0, le=100)] = 2.0
    magnify: PositiveFloat | None = None


class Outputs(Strict):
    """What a run writes besides frf.csv and summary.json."""

    plot: bool = True
    log: Log = Log()


class Study(Strict):
    """A one-parameter study: the run repeats for each value and overlays the curves."""

    parameter: Annotated[str, Field(strict=True, min_length=1)]  # key path, e.g. model.chain.0.damping
    values: Annotated[list[Any], Field(min_length=1)]
    label: str | None = None  # legend title, e.g. "C_plate (N s/m)"


class Scenario(Strict):
    """A complete scenario."""

    name: Annotated[str, Field(strict=True, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    model: Model
    analysis: Analysis
    excitation: Excitation = Excitation()
    outputs: Outputs = Outputs()
    study: Study | None = None

    @model_validator(mode="after")
    def _fits_the_method(self) -> Scenario:
        problems = method_problems(self)
        if problems:  # one "@path: message" per line (scenario.load splits them)
            raise ValueError("\n".join(f"@{p}" for p in problems))
        return self


def time_steps(a: Analysis) -> tuple[float, str]:
    """Time steps of one run of ``a``'s method (per drive input and multisine run; 0 for the
    frequency domain) and how to shorten it (for messages)."""
    h = a.timestep_s
    if a.method is Method.RUN_UP:
        return (a.run_up.profile.duration_s / h,
                ("analysis.run_up.profile.duration_s / timestep_s; raise timestep_s or shorten "
                "duration_s"))
    if a.method is Method.MULTISINE:
        ms = a.multisine
        per_period = max(2.0, round(1.0 / (ms.resolution_hz * h)))
        return ((ms.settle_periods + ms.periods) * per_period,
                ("(settle_periods + periods) / (resolution_hz * timestep_s) of "
                "analysis.multisine; raise timestep_s or resolution_hz, or take fewer periods"))
    if a.method is Method.SINE_DWELL:
        f = a.frequencies()
        settle = np.maximum(a.settle.cycles / f, a.settle.min_time_s)
        window = np.ceil(np.maximum(a.dwell.cycles, a.dwell.min_time_s * f) - 1e-9) / f
        return (float(np.sum(settle + window) / h),
                ("every line's settling and dwell / timestep_s; raise timestep_s, shorten "
                "analysis.settle or analysis.dwell, or take fewer or higher frequencies"))
    return 0.0, ""


def step_problems(a: Analysis) -> list[str]:
    """The run's time steps beyond MAX_TIME_STEPS, as a problem of analysis.timestep_s."""
    steps, what = time_steps(a)
    if steps <= MAX_TIME_STEPS:
        return []
    why, fix = what.split("; ", 1)
    return [(f"analysis.timestep_s: {a.timestep_s:g} s makes the {a.method.value} run "
            f"{steps:.3g} time steps ({why}); allowed: at most {MAX_TIME_STEPS:.3g}; {fix}")]


def method_problems(sc: Scenario) -> list[str]:
    """Why the scenario's sections do not fit its ``analysis.method``, one "path: message"
    per problem (empty when they fit): the excitation, model kind, wheel phases, time step
    and study that the method needs."""
    a, model, exc = sc.analysis, sc.model, sc.excitation
    problems = []
    phases = exc.imbalance.phases_deg
    n = wheel_count(model)
    if phases is not None and len(phases) != n:
        problems.append(
            f"excitation.imbalance.phases_deg: {len(phases)} angle(s) given for the "
            f"{n} wheel(s) of model.kind {model.kind!r}; allowed: a list of {n} "
            f"angle(s) in degrees, one per wheel in model order")
    problems += step_problems(a)
    if a.method is not Method.RUN_UP:
        if exc.kind is not ExcitationKind.UNIT_FORCE:
            problems.append(
                f"excitation.kind: {exc.kind.value!r} drives run-ups only; analysis.method "
                f"{a.method.value!r} drives unit forces; allowed: 'unit_force' (or "
                f"analysis.method: 'run_up')")
        return problems
    if exc.kind is not ExcitationKind.IMBALANCE:
        problems.append(f"excitation.kind: {exc.kind.value!r} cannot drive a run-up; "
                        f"allowed: 'imbalance'")
    if not isinstance(model, IsolatorModel | CubeModel):
        problems.append(f"model.kind: run_up needs a flywheel model; allowed: 'isolator', "
                        f"'cube'; got {model.kind!r}")
    rpm = a.run_up.top_speed_rpm()
    if isinstance(model, CubeModel) and a.run_up.motor_reaction is MotorReaction.STRUCTURE:
        speed = rpm * 2 * np.pi / 60.0  # each wheel's momentum: polar inertia m r^2 / 2 x speed
        h = sum((0.5 * u.flywheel.mass * u.flywheel.radius**2 * speed * u.flywheel.spin_axis()
                 for u in model.wheels), np.zeros(3))
        problems.append(
            f"analysis.run_up.motor_reaction: 'structure' lets the wheels' spin-up torque turn "
            f"the free-floating cube (net wheel momentum {np.linalg.norm(h):.3g} N m s at "
            f"{rpm:g} rpm), and the order tracks and linear "
            f"predictions assume it at rest; allowed for model.kind 'cube': 'inertial' (an "
            f"ideal attitude control absorbs the spin-up momentum)")
    hmax = max([*a.run_up.orders, *exc.imbalance.orders(), 1.0])
    top_hz = hmax * rpm / 60.0
    limit = 1.0 / (MIN_STEPS_PER_PERIOD * a.timestep_s)
    if top_hz > limit:
        problems.append(
            f"analysis.timestep_s: order {hmax:g} at {rpm:g} rpm is {top_hz:g} Hz, which "
            f"timestep_s = {a.timestep_s:g} cannot resolve: allowed frequencies are "
            f"<= 1/({MIN_STEPS_PER_PERIOD} * timestep_s) = {limit:g} Hz; lower the timestep, "
            f"the speed or the orders")
    if sc.study is not None:
        problems.append("study: not supported with analysis.method 'run_up' (one run-up per "
                        "run); allowed with 'sine_dwell', 'frequency_domain', 'multisine'")
    return problems
