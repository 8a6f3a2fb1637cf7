"""The analysis methods and their registry: ``analysis.method`` -> the module that runs it.

``satsim validate``, ``run``, ``generate``, ``study`` and ``optimize`` ask ``method_of``
instead of branching on names. A new method is one module that declares its rules
(``satsim.scenario.methods.MethodRules``) and implements ``AnalysisMethod``, plus its line
``register(MyMethod())`` (docs/architecture.md, "Adding a method").
"""

from __future__ import annotations

from satsim.methods.base import AnalysisMethod, Case, Checked, Prepared, Reports
from satsim.methods.frf import FREQUENCY_DOMAIN, MULTISINE, SINE_DWELL
from satsim.methods.run_up import RUN_UP
from satsim.methods.speed_map import SPEED_MAP
from satsim.scenario import methods as declarations
from satsim.scenario.schema import Scenario

_REGISTRY: dict[str, AnalysisMethod] = {}


def register(method: AnalysisMethod) -> AnalysisMethod:
    """Make ``method`` the runner of ``analysis.method: method.name``, declaring its rules
    to the schema (registering the same instance again is a no-op)."""
    old = _REGISTRY.get(method.name)
    if old is not None and old is not method:
        raise ValueError(f"analysis.method {method.name!r} is registered already")
    declarations.declare(method.rules)
    _REGISTRY[method.name] = method
    return method


def unregister(name: str) -> None:
    """Forget a registered method and its declaration (tests of toy methods clean up)."""
    _REGISTRY.pop(name, None)
    declarations.withdraw(name)


def method_of(scenario: Scenario | str) -> AnalysisMethod:
    """The runner of a scenario's ``analysis.method`` (or of a method name)."""
    name = scenario if isinstance(scenario, str) else scenario.analysis.method
    return _REGISTRY[name]


def registered() -> tuple[str, ...]:
    return tuple(_REGISTRY)


for _method in (SINE_DWELL, FREQUENCY_DOMAIN, MULTISINE, RUN_UP, SPEED_MAP):
    register(_method)

__all__ = ["AnalysisMethod", "Case", "Checked", "Prepared", "Reports", "method_of", "register",
           "registered", "unregister"]
