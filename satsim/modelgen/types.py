"""Records a model generator hands to the simulation stage."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class SensorTerm:
    """``weight * sensordata[sensor][component]``."""

    sensor: str
    component: int = 0
    weight: float = 1.0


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
    terms: tuple[SensorTerm | SpringForceTerm, ...]
    description: str = ""


@dataclass(frozen=True)
class GeneratedModel:
    """An MJCF model plus the names of its drive inputs and measured outputs.

    Every input is a force actuator with unit gain (ctrl in N) and no bias.
    """

    name: str
    xml: str
    inputs: tuple[str, ...]
    outputs: tuple[OutputSpec, ...]
    notes: dict[str, str] = field(default_factory=dict)
