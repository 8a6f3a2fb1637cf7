"""Cases from parameters: the full grid, or seeded random samples (pure functions)."""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np

from satsim.study.spec import Parameter, Range, SamplingKind, StudySpec


def parameter_values(p: Parameter) -> list[Any]:
    """The values a grid takes for one parameter (its list, or its range's grid)."""
    return list(p.values) if p.values is not None else p.range.grid()


def grid_cases(parameters: list[Parameter]) -> list[dict[str, Any]]:
    """Every combination, the first parameter varying slowest: [{name: value}]."""
    names = [p.name for p in parameters]
    return [dict(zip(names, combo))
            for combo in itertools.product(*[parameter_values(p) for p in parameters])]


def _draw(r: Range, u: np.ndarray) -> list[float]:
    """Uniform numbers in [0, 1) -> values: uniform, or log-uniform for spacing: log."""
    return [r.from_unit(x) for x in u]


def random_cases(parameters: list[Parameter], samples: int, seed: int) -> list[dict[str, Any]]:
    """``samples`` cases, each parameter drawn independently (uniform over a range, log-uniform
    for spacing: log, or uniformly among its values) from one generator seeded with ``seed``:
    the same seed gives the same cases."""
    rng = np.random.default_rng(seed)
    columns: dict[str, list[Any]] = {}
    for p in parameters:
        if p.values is not None:
            columns[p.name] = [p.values[int(i)] for i in rng.integers(len(p.values), size=samples)]
        else:
            columns[p.name] = _draw(p.range, rng.random(samples))
    return [{name: col[i] for name, col in columns.items()} for i in range(samples)]


def make_cases(spec: StudySpec) -> list[dict[str, Any]]:
    """The study's cases in case-index order."""
    if spec.sampling.kind == SamplingKind.RANDOM:
        return random_cases(spec.parameters, spec.sampling.samples, spec.sampling.seed)
    return grid_cases(spec.parameters)
