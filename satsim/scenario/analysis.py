"""Scenario schema, ``analysis`` and ``excitation``: the method and its settings (frequency
grid, settling, dwell, multisine, run-up speed profile) and what drives the model (unit
forces or wheel imbalance with harmonics)."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from pydantic import ConfigDict, Discriminator, Field, Tag, ValidationError, model_validator

from satsim.scenario import methods
from satsim.scenario.base import (
    MIN_STEPS_PER_PERIOD,
    ExcitationKind,
    ImbalanceMethod,
    InitialState,
    Integrator,
    Method,
    MotorReaction,
    MultisinePhases,
    ProfileKind,
    Spacing,
    SpeedControl,
    Strict,
)
from satsim.scenario.ranges import (
    Cycles,
    DynamicImbalance,
    Force,
    ForceCoefficient,
    Frequency,
    PositiveCycles,
    Resolution,
    Speed,
    StaticImbalance,
    TorqueCoefficient,
    Wait,
)
from satsim.scenario.ranges import Duration as DurationS
from satsim.scenario.ranges import Harmonic as HarmonicNumber


class FrequencyGrid(Strict):
    """A linear or logarithmic grid of drive frequencies (Hz), both ends included."""

    spacing: Spacing
    start_hz: Frequency
    stop_hz: Frequency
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
    Annotated[Annotated[list[Frequency], Field(min_length=1, max_length=100_000)], Tag("list")] | Annotated[FrequencyGrid, Tag("grid")],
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
    cycles: Cycles = 4.0
    min_time_s: Wait = 0.02


class Dwell(Strict):
    """Measured window: the larger of ``cycles`` periods and ``min_time_s``."""

    cycles: PositiveCycles = 8.0
    min_time_s: Wait = 0.02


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

    resolution_hz: Resolution = 1.0
    periods: Annotated[int, Field(strict=True, ge=1, le=100)] = 2
    settle_periods: Annotated[int, Field(strict=True, ge=0, le=100)] = 0
    runs: Annotated[int, Field(strict=True, ge=0, le=64)] = 1
    phases: MultisinePhases = MultisinePhases.SCHROEDER
    seed: Annotated[int, Field(strict=True, ge=0)] = 0


#: An angle in degrees, one turn either way.
Angle = Annotated[float, Field(strict=True, ge=-360, le=360)]


def _angles_tag(value: Any) -> str | None:
    if isinstance(value, (list, tuple)):
        return "list"
    return "number" if isinstance(value, (int, float)) else None


#: One angle for every wheel, or a list with one per wheel (its length is checked against the
#: model by ``schema.method_problems``).
Angles = Annotated[
    Annotated[Angle, Tag("number")] | Annotated[list[Angle], Tag("list")],
    Discriminator(_angles_tag, custom_error_type="angles_type",
                  custom_error_message="expected an angle in degrees (every wheel) or a list "
                  "of angles, one per wheel in model order"),
]


class Harmonic(Strict):
    """One Masterson-Miller harmonic: amplitude C * Omega^2 at h times the wheel speed."""

    harmonic: HarmonicNumber  # h_i (1 = imbalance)
    radial_force: ForceCoefficient = 0.0  # C_i, N / (rad/s)^2
    axial_force: ForceCoefficient = 0.0  # N / (rad/s)^2
    radial_torque: TorqueCoefficient = 0.0  # N m / (rad/s)^2


class Imbalance(Strict):
    """Wheel disturbance model (the same for every wheel of the model). Defaults: Honeywell
    HR12 (12 N m s) as tabulated in Basilisk's reaction-wheel library: U_s = 1.5e-6 kg m
    (static), U_d = 2.2e-7 kg m^2 (dynamic).

    ``phases_deg``: each wheel's angle at t = 0 (where its imbalance starts), one per wheel
    in model order (model.wheels for a cube, one for an isolator). Default: wheel 0 at 0,
    the others drawn uniformly in [0, 360) from ``seed`` (satsim.excitation.imbalance.wheel_phases).

    ``dynamic_phase_deg``: the angle (deg, about the spin axis, right-handed) by which each
    wheel's dynamic imbalance is turned relative to its static one: 0 puts the couple in the
    static imbalance's axial plane (its +axis-side mass on the offset mass's side; torque
    U_d Omega^2 along phi + 90 deg), delta turns it, and the torque, by delta. One number
    for every wheel, or a list with one per wheel in model order (like ``phases_deg``). A
    real wheel's value is unknown: run-up summaries report the spread over it.
    """

    static: StaticImbalance = 1.5e-6  # U_s, kg m: radial force U_s Omega^2
    dynamic: DynamicImbalance = 2.2e-7  # U_d, kg m^2: radial torque U_d Omega^2
    harmonics: list[Harmonic] = []  # noqa: RUF012 (pydantic copies defaults)
    seed: Annotated[int, Field(strict=True, ge=0)] = 0  # phases of the harmonics and wheels
    phases_deg: list[Angle] | None = None
    dynamic_phase_deg: Angles = 0.0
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
    start_rpm: Speed = 1000.0
    stop_rpm: Speed = 8000.0
    duration_s: DurationS = 20.0
    steps: Annotated[int, Field(strict=True, ge=1, le=100_000)] = 8  # plateaus, for kind: stepped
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
    orders: Annotated[list[HarmonicNumber], Field(min_length=1, max_length=100)] = [1.0]  # noqa: RUF012 (pydantic)
    motor_reaction: MotorReaction = MotorReaction.STRUCTURE

    def top_speed_rpm(self) -> float:
        return max(self.profile.start_rpm, self.profile.stop_rpm)


class SpeedMap(Strict):
    """Wheel speeds of a speed map: ``count`` speeds from ``start_rpm`` to ``stop_rpm``
    (both included), every wheel at the same speed; or ``wheel_ranges_rpm``, one
    [start, stop] per wheel in model order, speed k of wheel w then the k-th of ``count``
    evenly spaced speeds of its own range (the wheels move together along the map).
    ``orders``: the disturbance orders mapped (default: every order of the disturbance
    model, ``excitation.imbalance``)."""

    start_rpm: Speed = 1000.0
    stop_rpm: Speed = 8000.0
    count: Annotated[int, Field(strict=True, ge=2, le=100_000)] = 200
    spacing: Spacing = Spacing.LINEAR
    wheel_ranges_rpm: list[Annotated[list[Speed], Field(min_length=2, max_length=2)]] \
        | None = None
    orders: Annotated[list[HarmonicNumber], Field(min_length=1, max_length=100)] | None = None
    #: The ``refine_peaks`` highest interior peaks of every quantity's worst case are bisected
    #: between their neighbours until each bracket spans 2e-5 of the map, so that a resonance
    #: narrower than the grid is not missed (the points join the map); 0: the grid only.
    refine_peaks: Annotated[int, Field(strict=True, ge=0, le=20)] = 3

    def speeds_rpm(self, n_wheels: int) -> np.ndarray:
        """(count x n_wheels) each wheel's speed (rpm) at every point of the map."""
        ranges = (self.wheel_ranges_rpm if self.wheel_ranges_rpm is not None
                  else [[self.start_rpm, self.stop_rpm]] * n_wheels)
        space = np.linspace if self.spacing == Spacing.LINEAR else np.geomspace
        return np.column_stack([space(a, b, self.count) for a, b in ranges]) if ranges \
            else np.zeros((self.count, 0))

    def top_speed_rpm(self) -> float:
        ranges = self.wheel_ranges_rpm or [[self.start_rpm, self.stop_rpm]]
        return float(max(max(r) for r in ranges))


class Analysis(Strict):
    """How the response is computed. ``frequencies_hz`` belongs to the FRF methods (required
    there); a run-up takes its frequencies from ``run_up`` (wheel speed times order).

    ``method`` is any declared method (``satsim.scenario.methods``); a method that is not
    built in may have its own section ``analysis.<method name>`` (``settings()``)."""

    # extra keys are allowed only as a declared method's own section (checked below)
    model_config = ConfigDict(extra="allow", frozen=True, allow_inf_nan=False)

    method: Annotated[str, Field(strict=True)] = Method.SINE_DWELL.value
    frequencies_hz: Frequencies | None = None
    timestep_s: Annotated[float, Field(strict=True, ge=1e-9, le=0.01)] = 1e-4
    integrator: Integrator = Integrator.RK4
    force_amplitude_n: Force = 1.0
    settle: Settle = Settle()
    dwell: Dwell = Dwell()
    multisine: Multisine = Multisine()  # used when method is multisine
    run_up: RunUp = RunUp()  # used when method is run_up
    speed_map: SpeedMap = SpeedMap()  # used when method is speed_map
    threads: Annotated[int, Field(strict=True, ge=0, le=256)] = 0  # 0 = all available cores

    def frequencies(self) -> np.ndarray:
        """Drive frequencies in Hz, sorted, duplicates removed (empty for a run-up without
        ``frequencies_hz``)."""
        f = self.frequencies_hz
        if f is None:
            return np.zeros(0)
        values = f.values() if isinstance(f, FrequencyGrid) else np.asarray(f, dtype=float)
        return np.unique(values)

    @property
    def rules(self) -> methods.MethodRules:
        """The declaration of this analysis's method (satsim.scenario.methods)."""
        return methods.rules_of(self.method)

    def settings(self) -> Any:
        """The method's own section ``analysis.<method>`` (validated), or None."""
        return (self.model_extra or {}).get(self.method)

    @model_validator(mode="after")
    def _resolvable(self) -> Analysis:
        if self.method not in methods.declared():
            raise ValueError(f"@method: {self.method!r} is not allowed; allowed: "
                             f"{methods.allowed_text()}")
        self._own_sections()
        if self.rules.frf and self.frequencies_hz is None:
            raise ValueError(
                f"@frequencies_hz: required field is missing for analysis.method "
                f"{self.method!r}; allowed: a list of frequencies in Hz or a grid "
                f"{{spacing: linear|log, start_hz, stop_hz, count}}")
        if not self.rules.time_domain:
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

    def _own_sections(self) -> None:
        """Each extra key must be a declared method's own section: validated in place."""
        extra = self.model_extra or {}
        own = methods.with_settings()
        problems = []
        for key, value in extra.items():
            if key not in own:
                allowed = ", ".join([*type(self).model_fields, *own])
                problems.append(f"@{key}: unknown key; allowed keys here: {allowed}")
                continue
            try:
                extra[key] = own[key].settings.model_validate(value)
            except ValidationError as err:
                problems += [f"@{'.'.join([key, *map(str, e['loc'])])}: {e['msg']}"
                             for e in err.errors(include_url=False)]
        if problems:
            raise ValueError("\n".join(problems))
