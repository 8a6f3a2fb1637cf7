"""Scenario schema: the validated, typed form of a scenario YAML (SI units, Hz).

The sections live in ``base`` (strict records, limits, enums), ``models`` (``model``) and
``analysis`` (``analysis``, ``excitation``); this module adds ``outputs``, the ``Scenario``
itself and the rules that join sections (what each ``analysis.method`` needs), and is where
the rest of satsim imports every schema name from.
"""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import Field, model_validator

from satsim.scenario.analysis import (  # noqa: F401 (the schema's public names)
    Analysis,
    Dwell,
    Excitation,
    Frequencies,
    FrequencyGrid,
    Harmonic,
    Imbalance,
    Multisine,
    RunUp,
    Settle,
    SpeedMap,
    SpeedProfile,
)
from satsim.scenario.base import (  # noqa: F401 (the schema's public names)
    MAX_PLATE_MESH,
    MAX_TIME_STEPS,
    MIN_STEPS_PER_PERIOD,
    Axis,
    BottomJoint,
    Boundary,
    ExcitationKind,
    ImbalanceMethod,
    InitialState,
    Integrator,
    Method,
    MotorReaction,
    Mount,
    MultisinePhases,
    NonNegativeFloat,
    PositiveFloat,
    ProfileKind,
    Spacing,
    SpeedControl,
    Strict,
)
from satsim.scenario.methods import MethodRules, allowed_text, declare, described, where
from satsim.scenario.models import (  # noqa: F401 (the schema's public names)
    Core,
    Cube,
    CubeModel,
    ElasticEdges,
    Flywheel,
    Hexapod,
    IsolatorModel,
    Laminate,
    LumpedModel,
    Model,
    Payload,
    PayloadMounts,
    Plate,
    PlateDamping,
    PlateModel,
    Ply,
    Stage,
    WheelUnit,
    mount_of,
    wheel_count,
)
from satsim.scenario.ranges import Magnification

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
    magnify: Magnification | None = None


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
    #: Let dimensional values past their plausible ranges (satsim.scenario.ranges) on purpose.
    allow_implausible: Annotated[bool, Field(strict=True)] = False

    @model_validator(mode="after")
    def _fits_the_method(self) -> Scenario:
        problems = method_problems(self)
        if problems:  # one "@path: message" per line (scenario.load splits them)
            raise ValueError("\n".join(f"@{p}" for p in problems))
        return self


def time_steps(a: Analysis) -> tuple[float, str]:
    """Time steps of one run of ``a``'s method (per drive input and multisine run; 0 for the
    frequency domain) and how to shorten it (for messages)."""
    return a.rules.time_steps(a)


def _runup_steps(a: Analysis) -> tuple[float, str]:
    return (a.run_up.profile.duration_s / a.timestep_s,
            ("analysis.run_up.profile.duration_s / timestep_s; raise timestep_s or shorten "
             "duration_s"))


def _multisine_steps(a: Analysis) -> tuple[float, str]:
    ms = a.multisine
    per_period = max(2.0, round(1.0 / (ms.resolution_hz * a.timestep_s)))
    return ((ms.settle_periods + ms.periods) * per_period,
            ("(settle_periods + periods) / (resolution_hz * timestep_s) of "
             "analysis.multisine; raise timestep_s or resolution_hz, or take fewer periods"))


def _dwell_steps(a: Analysis) -> tuple[float, str]:
    f = a.frequencies()
    settle = np.maximum(a.settle.cycles / f, a.settle.min_time_s)
    window = np.ceil(np.maximum(a.dwell.cycles, a.dwell.min_time_s * f) - 1e-9) / f
    return (float(np.sum(settle + window) / a.timestep_s),
            ("every line's settling and dwell / timestep_s; raise timestep_s, shorten "
             "analysis.settle or analysis.dwell, or take fewer or higher frequencies"))


def step_problems(a: Analysis) -> list[str]:
    """The run's time steps beyond MAX_TIME_STEPS, as a problem of analysis.timestep_s."""
    steps, what = time_steps(a)
    if steps <= MAX_TIME_STEPS:
        return []
    why, fix = what.split("; ", 1)
    return [(f"analysis.timestep_s: {a.timestep_s:g} s makes the {a.method} run "
            f"{steps:.3g} time steps ({why}); allowed: at most {MAX_TIME_STEPS:.3g}; {fix}")]


def _phase_problems(sc: Scenario) -> list[str]:
    """The wheels' phase lists against the model's wheel count."""
    model, imb = sc.model, sc.excitation.imbalance
    problems = []
    n = wheel_count(model)
    if imb.phases_deg is not None and len(imb.phases_deg) != n:
        problems.append(
            f"excitation.imbalance.phases_deg: {len(imb.phases_deg)} angle(s) given for the "
            f"{n} wheel(s) of model.kind {model.kind!r}; allowed: a list of {n} "
            f"angle(s) in degrees, one per wheel in model order")
    dynamic = imb.dynamic_phase_deg
    if isinstance(dynamic, list) and len(dynamic) != n:
        problems.append(
            f"excitation.imbalance.dynamic_phase_deg: {len(dynamic)} angle(s) given for the "
            f"{n} wheel(s) of model.kind {model.kind!r}; allowed: one angle in degrees for "
            f"every wheel, or a list of {n}, one per wheel in model order")
    return problems


def _drive_problems(sc: Scenario) -> list[str]:
    """The excitation and model kind the method's drive needs (MethodRules.wheels)."""
    a, model, exc = sc.analysis, sc.model, sc.excitation
    rules = a.rules
    if not rules.wheels:
        if exc.kind is ExcitationKind.UNIT_FORCE:
            return []
        return [f"excitation.kind: {exc.kind.value!r} drives run-ups and speed maps only; "
                f"analysis.method {a.method!r} drives unit forces; allowed: "
                f"'unit_force' (or analysis.method: {allowed_text(where('wheels'))})"]
    problems = []
    if exc.kind is not ExcitationKind.IMBALANCE:
        problems.append(f"excitation.kind: {exc.kind.value!r} cannot drive "
                        f"{described(rules)}; allowed: 'imbalance'")
    if not isinstance(model, IsolatorModel | CubeModel):
        problems.append(f"model.kind: {a.method} needs a flywheel model; allowed: "
                        f"'isolator', 'cube'; got {model.kind!r}")
    return problems


def method_problems(sc: Scenario) -> list[str]:
    """Why the scenario's sections do not fit its ``analysis.method``, one "path: message"
    per problem (empty when they fit): the wheel phases, time steps, excitation and model
    kind that the method needs (its MethodRules), then the method's own rules."""
    rules = sc.analysis.rules
    problems = _phase_problems(sc) + step_problems(sc.analysis) + _drive_problems(sc)
    problems += rules.problems(sc)
    if sc.study is not None and not rules.own_study:
        problems.append(f"study: a scenario's own study section is not supported with "
                        f"analysis.method {sc.analysis.method!r} (one run per scenario); "
                        f"allowed with {allowed_text(where('own_study'))}")
    return problems


def runup_problems(sc: Scenario) -> list[str]:
    """What ``analysis.method: run_up`` needs beyond a flywheel model and imbalance."""
    a, model, exc = sc.analysis, sc.model, sc.excitation
    problems = []
    rpm = a.run_up.top_speed_rpm()
    if isinstance(model, CubeModel) and a.run_up.motor_reaction == MotorReaction.STRUCTURE:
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
    return problems


def speed_map_problems(sc: Scenario) -> list[str]:
    """What ``analysis.method: speed_map`` needs beyond a flywheel model and imbalance."""
    sm, model = sc.analysis.speed_map, sc.model
    problems = []
    n = wheel_count(model)
    ranges = sm.wheel_ranges_rpm
    if ranges is not None and len(ranges) != n:
        problems.append(
            f"analysis.speed_map.wheel_ranges_rpm: {len(ranges)} range(s) given for the {n} "
            f"wheel(s) of model.kind {model.kind!r}; allowed: a list of {n} [start_rpm, "
            f"stop_rpm] pairs, one per wheel in model order")
    if mount_of(model) == Mount.RIGID:
        problems.append("model.mount: 'rigid' has nothing to map (the mount force is the "
                        "wheel's load itself); allowed with analysis.method 'speed_map': "
                        "'isolator'")
    if n == 0:
        problems.append("model.wheels: a speed map needs at least one wheel unit")
    if not sc.excitation.imbalance.orders():
        problems.append("excitation.imbalance: static, dynamic and every harmonic are zero: a "
                        "speed map has no load to map; allowed: any of them > 0")
    return problems


# ------------------------------------------------------------------- the built-in methods
declare(MethodRules(Method.SINE_DWELL.value, frf=True, time_domain=True,
                    time_steps=_dwell_steps))
declare(MethodRules(Method.FREQUENCY_DOMAIN.value, frf=True))
declare(MethodRules(Method.MULTISINE.value, frf=True, time_domain=True,
                    time_steps=_multisine_steps))
declare(MethodRules(Method.RUN_UP.value, what="a run-up", wheels=True, own_study=False,
                    studies=False, problems=runup_problems, time_steps=_runup_steps))
declare(MethodRules(Method.SPEED_MAP.value, what="a speed map", wheels=True, own_study=False,
                    problems=speed_map_problems))
