"""What the scenario schema knows of each ``analysis.method``: its name, its own settings
section, which common fields it needs, and the rules that join it to the other sections.

A method is declared here once (``declare``) and run by its module in ``satsim.methods``; the
schema asks ``rules_of(name)`` instead of branching on names, so a scenario validates without
anything being run. The built-in methods are declared in ``schema`` beside the rules they use;
a new method declares its own in its module (``satsim.methods.register`` does it).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from pydantic import BaseModel


def _no_problems(scenario: Any) -> list[str]:
    return []


def _no_steps(analysis: Any) -> tuple[float, str]:
    return 0.0, ""


@dataclass(frozen=True)
class MethodRules:
    """One method as the schema sees it.

    Attributes:
      name: the value of ``analysis.method``.
      what: what one run is, for messages (e.g. "a run-up"; default "analysis.method NAME").
      frf: it reports an FRF at ``analysis.frequencies_hz`` (the field is then required).
      time_domain: it steps MuJoCo through sines of ``analysis.frequencies_hz`` (each period
        must be resolved by ``analysis.timestep_s``).
      wheels: it is driven by the wheels' disturbance model (``excitation.kind: imbalance`` on
        a flywheel model, ``model.kind`` isolator or cube); otherwise by unit forces.
      own_study: it takes a scenario's own ``study`` section (one run per value).
      studies: it runs as a case of a study file (``satsim study`` / ``optimize``).
      settings: the record of its own section ``analysis.<name>`` (a method that is not built
        in; the built-in ones have their fields on ``Analysis``), or None.
      problems: scenario -> "key.path: message" per problem of its own (beyond the flags).
      time_steps: analysis -> (time steps of one run, how to shorten it) for the step limit.
    """

    name: str
    what: str = ""
    frf: bool = False
    time_domain: bool = False
    wheels: bool = False
    own_study: bool = True
    studies: bool = True
    settings: type[BaseModel] | None = None
    problems: Callable[[Any], list[str]] = field(default=_no_problems)
    time_steps: Callable[[Any], tuple[float, str]] = field(default=_no_steps)


_DECLARED: dict[str, MethodRules] = {}


def declare(rules: MethodRules) -> MethodRules:
    """Make ``rules.name`` a valid ``analysis.method`` (the same declaration again is a no-op).

    Raises:
      ValueError: the name is declared already with other rules, or its settings section
        would shadow a field of ``analysis``.
    """
    old = _DECLARED.get(rules.name)
    if old is not None and old != rules:
        raise ValueError(f"analysis.method {rules.name!r} is declared already")
    _DECLARED[rules.name] = rules
    return rules


def withdraw(name: str) -> None:
    """Forget a declared method (tests that declare a toy method clean up with this)."""
    _DECLARED.pop(name, None)


def declared() -> tuple[str, ...]:
    """Every valid ``analysis.method``, in declaration order."""
    return tuple(_DECLARED)


def rules_of(name: str) -> MethodRules:
    """The declaration of ``analysis.method: name`` (KeyError if it has none)."""
    return _DECLARED[name]


def allowed_text(names: tuple[str, ...] | list[str] | None = None) -> str:
    """``'a', 'b' or 'c'``: the methods (default every declared one) as an allowed list."""
    items = [repr(n) for n in (declared() if names is None else names)]
    if len(items) < 2:
        return items[0] if items else "(none)"
    return ", ".join(items[:-1]) + " or " + items[-1]


def with_settings() -> dict[str, MethodRules]:
    """The declared methods that have their own ``analysis.<name>`` section, by name."""
    return {n: r for n, r in _DECLARED.items() if r.settings is not None}


def described(rules: MethodRules) -> str:
    """``rules.what``, or "analysis.method 'NAME'" when it has none."""
    return rules.what or f"analysis.method {rules.name!r}"


def where(flag: str, value: bool = True) -> tuple[str, ...]:
    """The declared methods whose ``flag`` (a MethodRules attribute) is ``value``."""
    return tuple(n for n, r in _DECLARED.items() if getattr(r, flag) == value)
