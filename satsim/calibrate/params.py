"""The parameters a calibration fits: ``--param KEY=LO:HI`` -> key path, bounds, scale, the
scenario's own value; and the map between values and the fit's unit box."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from satsim.errors import ScenarioError
from satsim.scenario.load import format_path, set_path, split_path, validate

#: A range spanning at least this ratio (hi / lo) is fitted in log10 of the value.
LOG_SPAN = 10.0


@dataclass(frozen=True)
class Param:
    """One fitted scenario value.

    Attributes:
      path: its key path (as ``--set`` takes it), e.g. model.plate.elastic.normal_stiffness.
      lo, hi: the bounds of the search.
      log: fitted in log10 (the range spans LOG_SPAN or more), else linearly.
      initial: the scenario's own value (where the fit starts from, and "before").
    """

    path: str
    lo: float
    hi: float
    log: bool
    initial: float

    def transform(self, x: np.ndarray | float) -> np.ndarray | float:
        """Value -> the coordinate the statistics are taken in: log10(x) or x."""
        return np.log10(x) if self.log else x

    def to_unit(self, x: float) -> float:
        """Value -> [0, 1] across the bounds (in the fitted coordinate)."""
        a, b = self.transform(self.lo), self.transform(self.hi)
        return float((self.transform(x) - a) / (b - a))

    def from_unit(self, u: float) -> float:
        a, b = self.transform(self.lo), self.transform(self.hi)
        t = a + float(u) * (b - a)
        return float(10.0 ** t) if self.log else float(t)

    @property
    def span(self) -> float:
        """Width of the bounds in the fitted coordinate."""
        return float(self.transform(self.hi) - self.transform(self.lo))


def _value_at(raw: Any, parts: list) -> Any:
    node = raw
    for p in parts:
        if isinstance(node, dict) and p in node:
            node = node[p]
        elif isinstance(node, list) and isinstance(p, int) and 0 <= p < len(node):
            node = node[p]
        else:
            return None
    return node


def _scenario_value(raw: dict, validated: Any, parts: list) -> Any:
    """The value at ``parts`` as the scenario has it: written in the file, else its default."""
    given = _value_at(raw, parts)
    if given is not None:
        return given
    node = validated
    for p in parts:
        node = node[p] if isinstance(p, int) else getattr(node, str(p), None)
        if node is None:
            return None
    return node


def _refusal(raw: dict, key: str, target: str, value: float) -> tuple[bool, str] | None:
    """None if the scenario validates with ``key`` = ``value``; else (whether the key is
    unknown, the first problem)."""
    try:
        validate(set_path(raw, key, value))
    except ScenarioError as err:
        unknown = [p for p in err.problems if ": unknown key" in p
                   and target.startswith(p.split(": ", 1)[0])]
        return (True, unknown[0]) if unknown else (False, err.problems[0])
    return None


def parse_param(text: str, raw: dict) -> Param:
    """``KEY=LO:HI`` against the scenario mapping ``raw`` (overrides applied).

    Raises:
      ScenarioError: one line naming ``--param`` and what is wrong: the form, the bounds, a
        key path that is not a field of the scenario, a value that is not a number or lies
        outside its bounds, or bounds the scenario refuses.
    """
    key, sep, rng = text.partition("=")
    lo_text, sep2, hi_text = rng.partition(":")
    where = f"--param {text}"
    if not sep or not sep2 or not key.strip():
        raise ScenarioError(f"{where}: expected KEY=LO:HI, e.g. "
                            "model.plate.elastic.normal_stiffness=1e5:1e6")
    key = key.strip()
    try:
        lo, hi = float(lo_text), float(hi_text)
    except ValueError:
        raise ScenarioError(f"{where}: LO and HI must be numbers") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        raise ScenarioError(f"{where}: allowed: finite LO < HI, got {lo:g}:{hi:g}")
    try:
        parts = split_path(key)
        set_path(raw, key, lo)
    except ScenarioError as err:
        why = "; ".join(p.split(": ", 1)[-1] for p in err.problems)
        raise ScenarioError(f"{where}: {key!r} is not a field of the scenario: {why}") from None
    target = format_path(parts)
    refusals = [_refusal(raw, key, target, bound) for bound in (lo, hi)]
    unknown = [r for r in refusals if r and r[0]]
    if unknown:
        raise ScenarioError(f"{where}: {key!r} is not a field of the scenario: "
                            f"{unknown[0][1]}")
    value = _scenario_value(raw, validate(raw), parts)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ScenarioError(f"{where}: {target} is not a number in the scenario "
                            f"(got {value!r}); allowed: numeric fields")
    value = float(value)
    if not lo <= value <= hi:
        raise ScenarioError(f"{where}: the scenario's {target} = {value:g} lies "
                            f"outside {lo:g}:{hi:g}; allowed: bounds around the start value")
    for bound, refusal in zip((lo, hi), refusals):
        if refusal:
            raise ScenarioError(f"{where}: the scenario refuses {target} = {bound:g}: "
                                f"{refusal[1]}")
    log = lo > 0 and hi / lo >= LOG_SPAN
    return Param(path=key, lo=lo, hi=hi, log=log, initial=value)


def parse_band(text: str | None) -> tuple[float, float] | None:
    """``--band LO:HI`` (Hz) -> (lo, hi), or None."""
    if text is None:
        return None
    lo_text, sep, hi_text = text.partition(":")
    try:
        lo, hi = float(lo_text), float(hi_text)
    except ValueError:
        raise ScenarioError(f"--band {text}: expected LO:HI in Hz, e.g. 5:150") from None
    if not sep or not (math.isfinite(lo) and math.isfinite(hi) and 0 <= lo < hi):
        raise ScenarioError(f"--band {text}: allowed: 0 <= LO < HI (Hz)")
    return lo, hi


def with_values(raw: dict, params: list[Param], values: list[float] | np.ndarray) -> dict:
    """``raw`` with each parameter's value set at its key path."""
    for p, x in zip(params, values):
        raw = set_path(raw, p.path, float(x))
    return raw
