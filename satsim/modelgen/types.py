"""Records a model generator hands to the simulation stage."""

from __future__ import annotations

import dataclasses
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


def triples(outputs: tuple[OutputSpec, ...]) -> dict[str, tuple[str, str, str]]:
    """The outputs that are the x, y, z components of one quantity in one unit, {base name:
    (x, y, z) names} in output order (``accel_top_x/y/z`` -> ``accel_top``)."""
    unit = {o.name: o.unit for o in outputs}
    out = {}
    for o in outputs:
        if o.name.endswith("_x"):
            names = tuple(f"{o.name[:-2]}_{a}" for a in "xyz")
            if all(n in unit for n in names) and len({unit[n] for n in names}) == 1:
                out[o.name[:-2]] = names
    return out


def wheel_quantities(outputs: tuple[OutputSpec, ...], base: tuple[Report, ...]
                     ) -> tuple[Report, ...]:
    """What a wheel-driven model (run-ups, speed maps) reports, driven by every wheel's loads
    (no one input), in output order: each x/y/z triple's resultant before its components
    (unless the base model reports that triple component by component only), every output,
    then the base model's other multi-component reports (a payload's line of sight). A
    quantity the base model reports keeps its report; a drive's FRF groups such as an
    isolator's ``transmissibility_y`` are not quantities of the wheels' loads (the triple
    ``leg_force`` is)."""
    unit = {o.name: o.unit for o in outputs}
    known = {r.name: r for r in base}
    singles = {r.components[0] for r in base if len(r.components) == 1}
    covered = {frozenset(r.components) for r in base if len(r.components) > 1}
    # A triple the base model reports component by component, and never as a whole, keeps
    # that choice (a payload's angular rate: its rotation is the reported resultant).
    groups = {b: names for b, names in triples(outputs).items()
              if not (set(names) <= singles and frozenset(names) not in covered)}
    first = {names[0]: b for b, names in groups.items()}

    def report(name: str, components: tuple[str, ...], description: str) -> Report:
        r = known.get(name)
        if r is not None and r.components == components:
            return dataclasses.replace(r, input="")
        return Report(name, "", components, unit[components[0]], description)

    out = []
    for o in outputs:
        if o.name in first:
            b = first[o.name]
            out.append(report(b, groups[b], f"resultant {b.replace('_', ' ')}"))
        out.append(report(o.name, (o.name,), o.description))
    listed = {frozenset(r.components) for r in out}
    out += [dataclasses.replace(r, input="") for r in base
            if len(r.components) > 1 and frozenset(r.components) not in listed
            and all(c in unit for c in r.components)]
    return tuple(out)
