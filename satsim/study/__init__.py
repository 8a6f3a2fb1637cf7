"""Studies: many cases of one or more scenarios (grid or random), and constrained optimisation.

The names below load on first use, so a worker process that only runs cases
(``satsim.study.evaluate``) does not import the plotting and optimisation stages.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "Study": "satsim.study.load", "load_study": "satsim.study.load",
    "Optimum": "satsim.study.optimize", "optimize": "satsim.study.optimize",
    "prepare_cases": "satsim.study.run", "run_optimize": "satsim.study.run",
    "run_study": "satsim.study.run", "StudySpec": "satsim.study.spec",
}

__all__ = ["Optimum", "Study", "StudySpec", "load_study", "optimize", "prepare_cases",
           "run_optimize", "run_study"]


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'satsim.study' has no attribute {name!r}")
