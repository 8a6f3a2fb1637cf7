"""Plausible ranges of the scenario's dimensional fields (SI), and the number types that hold them.

A finite number can still be absurd (1e30 kg, a 1e300 m plate): the schema would accept it
and the linear algebra downstream would fail on it. Every dimensional field therefore carries
a range wide enough for any real micro-vibration model (from a milligram sensor to a space
station, a millimetre bracket to tens of metres of structure) and refuses a value outside it
with the field path, the value, the range and why. ``allow_implausible: true`` at the top of a
scenario lets a value past a range on purpose (``validate`` passes it as pydantic's validation
context); the hard limits (a mass > 0, a ratio below 1) still hold.

The ranges, checked against every shipped scenario, NAFEMS FV12 and the paper
(tests/scenario/test_ranges.py), are listed by ``table()`` and in docs/scenarios.md.
"""

from __future__ import annotations

import typing
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import AfterValidator, BaseModel, Field, ValidationInfo
from pydantic_core import PydanticCustomError

#: The top-level scenario key (and validation-context key) that lets values past the ranges.
ALLOW_KEY = "allow_implausible"


@dataclass(frozen=True)
class Plausible:
    """A plausible range [low, high] in ``unit`` for one kind of quantity; ``zero``: exactly 0
    is also plausible (e.g. no damping)."""

    kind: str
    low: float
    high: float
    unit: str
    reason: str
    zero: bool = False
    signed: bool = False  # a coordinate: |value| in the range (or 0)

    def contains(self, value: float) -> bool:
        """Whether ``value`` is plausible (0 where allowed; a coordinate's magnitude)."""
        size = abs(value) if self.signed else value
        return (value == 0.0 and (self.zero or self.signed)) or self.low <= size <= self.high

    def __call__(self, value: float, info: ValidationInfo) -> float:
        if self.contains(value):
            return value
        if info.context and info.context.get(ALLOW_KEY):
            return value
        raise PydanticCustomError(
            "implausible",
            "{value} is outside the plausible range of {reason}",
            {"value": self.show(value), "low": self.show(self.low), "high": self.show(self.high),
             "reason": self.reason, "zero": self.zero})

    def show(self, value: float) -> str:
        """``value`` with its unit, e.g. '1e+30 kg'."""
        return f"{value:g} {self.unit}" if self.unit else f"{value:g}"


def _number(p: Plausible, *, positive: bool | None = None) -> Any:
    """A strict finite float within ``p``'s range: > 0, or >= 0 where zero is plausible (or
    ``positive`` says otherwise), any sign for a coordinate."""
    positive = not p.zero if positive is None else positive
    bound = (Field(strict=True) if p.signed else
             Field(strict=True, gt=0) if positive else Field(strict=True, ge=0))
    return Annotated[float, bound, p, AfterValidator(p)]


#: Every range, by kind of quantity.
RANGES = {p.kind: p for p in (
    Plausible("mass", 1e-6, 1e6, "kg", "a mass of a spacecraft part (a milligram to 1000 t)"),
    Plausible("stiffness", 1e-3, 1e12, "N/m",
              "a spring of a structure (a soft suspension to a stiff bolted joint)"),
    Plausible("damping", 1e-6, 1e8, "N s/m", "a dashpot of a structure", zero=True),
    Plausible("length", 1e-3, 100.0, "m", "a size in a spacecraft (a millimetre to 100 m)"),
    Plausible("coordinate", 1e-9, 100.0, "m", "a position on a structure", signed=True),
    Plausible("clearance", 1e-6, 100.0, "m", "a gap between parts", zero=True),
    Plausible("thickness", 1e-6, 1.0, "m", "a layer or disk thickness (a micrometre to 1 m)"),
    Plausible("core_thickness", 1e-12, 1.0, "m",
              "a sandwich core's thickness (a vanishing core, e.g. 1e-9 m, makes a solid plate)"),
    Plausible("core_density", 1e-9, 3e4, "kg/m^3",
              "a sandwich core's density (a vanishing core's may be ~0)"),
    Plausible("modulus", 1e2, 2e12, "Pa",
              "an elastic modulus (a honeycomb core's in-plane 10 kPa to diamond's 1.2 TPa)"),
    Plausible("density", 1.0, 3e4, "kg/m^3",
              "a material density (a foam or honeycomb to tungsten, 19,300 kg/m^3)"),
    Plausible("damping_ratio", 1e-9, 0.999, "", "a damping ratio (below critical)", zero=True),
    Plausible("inertia", 1e-12, 1e7, "kg m^2", "a body's moment of inertia"),
    Plausible("frequency", 1e-3, 1e5, "Hz", "a structural frequency (a mHz to 100 kHz)"),
    Plausible("resolution", 1e-3, 1e3, "Hz", "a frequency resolution"),
    Plausible("speed", 1.0, 2e5, "rpm", "a wheel speed (1 rpm to 200,000 rpm)"),
    Plausible("duration", 1e-4, 1e5, "s", "a simulated time (0.1 ms to a day)"),
    Plausible("wait", 1e-6, 1e5, "s", "a simulated wait", zero=True),
    Plausible("cycles", 1e-3, 1e5, "cycles", "a count of periods", zero=True),
    Plausible("force", 1e-12, 1e6, "N", "a drive force (a pN to a MN)"),
    Plausible("static_imbalance", 1e-12, 1e-1, "kg m",
              "a wheel's static imbalance (HR12: 1.5e-6 kg m)", zero=True),
    Plausible("dynamic_imbalance", 1e-14, 1e-1, "kg m^2",
              "a wheel's dynamic imbalance (HR12: 2.2e-7 kg m^2)", zero=True),
    Plausible("force_coefficient", 1e-15, 1e-1, "N/(rad/s)^2",
              "a wheel harmonic's force coefficient", zero=True),
    Plausible("torque_coefficient", 1e-15, 1e-1, "N m/(rad/s)^2",
              "a wheel harmonic's torque coefficient", zero=True),
    Plausible("harmonic", 1e-3, 1e3, "x speed", "a harmonic or order of the wheel speed"),
    Plausible("magnification", 1e-6, 1e12, "x", "a display magnification"),
)}

Mass = _number(RANGES["mass"])
Stiffness = _number(RANGES["stiffness"])
Damping = _number(RANGES["damping"])
Length = _number(RANGES["length"])
Coordinate = _number(RANGES["coordinate"])
Clearance = _number(RANGES["clearance"])
Thickness = _number(RANGES["thickness"])
CoreThickness = _number(RANGES["core_thickness"])
CoreDensity = _number(RANGES["core_density"])
Modulus = _number(RANGES["modulus"])
Density = _number(RANGES["density"])
DampingRatio = _number(RANGES["damping_ratio"])
Inertia = _number(RANGES["inertia"])
Frequency = _number(RANGES["frequency"])
Resolution = _number(RANGES["resolution"])
Speed = _number(RANGES["speed"])
Duration = _number(RANGES["duration"])
Wait = _number(RANGES["wait"])
Cycles = _number(RANGES["cycles"])
PositiveCycles = _number(RANGES["cycles"], positive=True)
Force = _number(RANGES["force"])
StaticImbalance = _number(RANGES["static_imbalance"])
DynamicImbalance = _number(RANGES["dynamic_imbalance"])
ForceCoefficient = _number(RANGES["force_coefficient"])
TorqueCoefficient = _number(RANGES["torque_coefficient"])
Harmonic = _number(RANGES["harmonic"])
Magnification = _number(RANGES["magnification"])


def table() -> list[Plausible]:
    """Every range, for docs and tests."""
    return list(RANGES.values())


def _plausible_of(annotation: Any) -> Plausible | None:
    """The Plausible in a (possibly Annotated, Optional or list) field annotation."""
    for meta in getattr(annotation, "__metadata__", ()):
        if isinstance(meta, Plausible):
            return meta
    for arg in typing.get_args(annotation):
        found = _plausible_of(arg)
        if found is not None:
            return found
    return None


def ranged_values(record: BaseModel, prefix: str = "") -> list[tuple[str, float, Plausible]]:
    """(key path, value, range) of every dimensional number set in a validated record."""
    out: list[tuple[str, float, Plausible]] = []
    for name, info in type(record).model_fields.items():
        value, path = getattr(record, name), f"{prefix}{name}"
        items = list(enumerate(value)) if isinstance(value, list | tuple) else [(None, value)]
        for i, item in items:
            where = path if i is None else f"{path}[{i}]"
            if isinstance(item, BaseModel):
                out += ranged_values(item, where + ".")
            elif isinstance(item, int | float) and not isinstance(item, bool):
                p = next((m for m in info.metadata if isinstance(m, Plausible)), None)
                p = p or _plausible_of(info.annotation)
                if p is not None:
                    out.append((where, float(item), p))
    return out


#: Orders of magnitude between a value and the median of its kind that make it the suspect.
OUTLIER_ORDERS = 4.0


def likely_cause(record: BaseModel) -> str | None:
    """The value most orders of magnitude away from the others of its unit (at least
    OUTLIER_ORDERS), or one past its plausible range: what a numerical failure most likely
    comes from, named by key path; None when nothing stands out."""
    values = [(path, v, p) for path, v, p in ranged_values(record) if v != 0.0]
    outside = [(path, v, p) for path, v, p in values if not p.contains(v)]
    if outside:
        path, v, p = outside[0]
        return (f"{path} = {p.show(v)} is outside the plausible range {p.show(p.low)} to "
                f"{p.show(p.high)} ({ALLOW_KEY} is set)")
    best, best_gap = None, OUTLIER_ORDERS
    by_unit: dict[str, list[tuple[str, float, Plausible]]] = {}
    for item in values:
        by_unit.setdefault(item[2].unit, []).append(item)
    for group in by_unit.values():
        logs = np.log10(np.abs([v for _, v, _ in group]))
        for i, (path, v, p) in enumerate(group):
            others = np.delete(logs, i)
            if len(others) == 0:
                continue
            gap = logs[i] - float(np.median(others))
            if abs(gap) >= best_gap:
                best_gap = abs(gap)
                side = "above" if gap > 0 else "below"
                best = (f"{path} = {p.show(v)} is {abs(gap):.0f} orders of magnitude {side} "
                        f"the other {p.unit} values of the scenario (median "
                        f"{p.show(10 ** float(np.median(others)))})")
    return best
