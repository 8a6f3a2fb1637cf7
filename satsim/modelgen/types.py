"""Records a model generator hands to the simulation stage."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class SensorTerm:
    """``weight * sensordata[sensor][component]``, or its time derivative if ``rate``."""

    sensor: str
    component: int = 0
    weight: float = 1.0
    rate: bool = False


@dataclass(frozen=True)
class GroundReactionTerm:
    """Component ``axis`` (0, 1, 2 = x, y, z) of the total force into the ground, times ``weight``.

    By Newton's law for everything that moves: drive force - d/dt(total momentum). The drive
    directions and the total mass are read from the compiled model; the momentum comes from a
    ``subtreelinvel`` sensor on the world body that the generator must add, named
    ``momentum_sensor``. Works for any support (pins, springs, legs) without knowing it.
    """

    axis: int
    weight: float = 1.0
    momentum_sensor: str = "world_com_vel"


@dataclass(frozen=True)
class SpringForceTerm:
    """Force of a joint or tendon spring-dashpot, ``weight * (k (x - x_ref) + c xdot)``.

    ``k``, ``c`` and ``x_ref`` are read from the compiled MjModel, not from the scenario;
    the generator must add ``jointpos``/``jointvel`` (or ``tendonpos``/``tendonvel``) sensors
    named ``<element>_pos`` and ``<element>_vel``. With ``weight`` = a direction cosine this is
    the element's force component on the body, i.e. the reaction it puts into the ground.
    """

    element_type: str  # "joint" or "tendon"
    element: str
    weight: float = 1.0


@dataclass(frozen=True)
class OutputSpec:
    """A scalar output: a linear combination of sensor readings, normalised by the drive."""

    name: str
    unit: str  # unit of the FRF, e.g. "N/N" or "m/s^2/N"
    terms: tuple[SensorTerm | SpringForceTerm | GroundReactionTerm, ...]
    description: str = ""


@dataclass(frozen=True)
class Report:
    """An FRF column group of the run: output(s) under one drive input.

    ``components`` has one output name (a scalar FRF) or several (their resultant magnitude
    sqrt(sum |H_c|^2), phase of the first component).
    """

    name: str
    input: str
    components: tuple[str, ...]
    unit: str
    description: str = ""


@dataclass(frozen=True)
class GeneratedModel:
    """An MJCF model plus the names of its drive inputs and measured outputs.

    Actuators are force actuators with unit gain (ctrl in N) and no bias. An input is one
    actuator of that name, or a pattern in ``input_patterns``: {actuator: weight}, driven
    together by one signal (e.g. 1 N in X, Y and Z at every wheel at once).
    """

    name: str
    xml: str
    inputs: tuple[str, ...]
    outputs: tuple[OutputSpec, ...]
    input_patterns: dict[str, dict[str, float]] = field(default_factory=dict)
    groups: dict[str, tuple[str, ...]] = field(default_factory=dict)  # part -> body names
    reports: tuple[Report, ...] = ()  # default: every output under the first input
    notes: dict[str, str] = field(default_factory=dict)

    def report_list(self) -> tuple[Report, ...]:
        if self.reports:
            return self.reports
        return tuple(Report(o.name, self.inputs[0], (o.name,), o.unit, o.description)
                     for o in self.outputs)
