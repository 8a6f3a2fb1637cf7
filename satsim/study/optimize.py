"""Constrained optimisation of a study's objective: differential evolution, then a COBYLA polish.

The search runs on u in [0, 1]^D, u_i the position of parameter i in its range (in log10 for
``spacing: log``). Differential evolution (scipy, seeded, a whole generation per backend call)
minimises  sign * objective + penalty * sum of relative constraint violations; COBYLA then
polishes from the best point on the objective with the constraints as true inequalities. The
answer is the best feasible case of every case run (the least violating one if none is).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.optimize

from satsim.study.evaluate import Evaluator, Outcome
from satsim.study.load import Study
from satsim.study.spec import Constraint, Sense, StudySpec

#: Penalised value of a case whose outputs are not finite (a failed case).
FAILED = 1e12
#: COBYLA's final trust-region radius (in [0, 1] units of each range).
POLISH_TOL = 1e-6
#: A case is feasible when its summed relative violation is at most this: the polish ends on
#: the active constraints to rounding (violations ~1e-14), which must count as met.
FEASIBILITY_TOL = 1e-9


@dataclass(frozen=True)
class Optimum:
    """The optimiser's answer.

    Attributes:
      values: parameter values at the optimum.
      outputs: every output there.
      objective: the objective output's value there.
      feasible: whether every constraint holds there.
      history: every case run, in evaluation order (``index`` = evaluation number).
      best_index: which of them is the optimum.
      generations, de_message, polish_message: what the two stages reported.
    """

    values: dict[str, float]
    outputs: dict[str, float]
    objective: float
    feasible: bool
    history: tuple[Outcome, ...]
    best_index: int
    generations: int
    de_message: str
    polish_message: str


def violation(constraints: list[Constraint], outputs: dict[str, float]) -> float:
    """Sum of the relative violations of every constraint (0 when all hold)."""
    return float(sum(c.violation(outputs[c.output]) for c in constraints))


def feasible(constraints: list[Constraint], outcome: Outcome) -> bool:
    """Whether the case ran and meets every constraint (within FEASIBILITY_TOL)."""
    return not outcome.error and violation(constraints, outcome.outputs) <= FEASIBILITY_TOL


def penalised(spec: StudySpec, outputs: dict[str, float]) -> float:
    """sign * objective + penalty * violation; FAILED where anything is not finite."""
    sign = 1.0 if spec.objective.sense == Sense.MINIMIZE else -1.0
    value = sign * outputs[spec.objective.output]
    v = violation(spec.constraints, outputs)
    total = value + spec.optimizer.penalty * v
    return float(total) if np.isfinite(total) else FAILED


def best_outcome(spec: StudySpec, outcomes: list[Outcome] | tuple[Outcome, ...]) -> Outcome:
    """The best feasible outcome by objective, else the one of least penalised value."""
    sign = 1.0 if spec.objective.sense == Sense.MINIMIZE else -1.0
    ok = [o for o in outcomes if feasible(spec.constraints, o)
          and np.isfinite(o.outputs[spec.objective.output])]
    if ok:
        return min(ok, key=lambda o: (sign * o.outputs[spec.objective.output], o.index))
    return min(outcomes, key=lambda o: (penalised(spec, o.outputs), o.index))


class _Search:
    """Maps u-vectors onto cases, runs new ones on the backend, remembers every one."""

    def __init__(self, study: Study, backend, progress: Callable[[int], None] | None):
        self.spec = study.spec
        self.ranges = [p.range for p in self.spec.parameters]
        self.names = [p.name for p in self.spec.parameters]
        self.ev = Evaluator(scenarios={k: v.raw for k, v in study.scenarios.items()},
                            paths=study.paths(), outputs=tuple(self.spec.outputs))
        self.backend = backend
        self.progress = progress
        self.cache: dict[tuple[float, ...], Outcome] = {}
        self.history: list[Outcome] = []

    def values(self, u: np.ndarray) -> dict[str, float]:
        return {n: r.from_unit(x) for n, r, x in zip(self.names, self.ranges, u)}

    def outcomes(self, U: np.ndarray) -> list[Outcome]:
        """Outcomes of the rows of U (S x D); only cases not run before go to the backend."""
        cases = [self.values(u) for u in U]
        keys = [tuple(c.values()) for c in cases]
        new: dict[tuple[float, ...], dict[str, float]] = {}
        for k, c in zip(keys, cases):
            if k not in self.cache and k not in new:
                new[k] = c
        if new:
            start = len(self.history)
            items = [(start + i, c) for i, c in enumerate(new.values())]
            for o in self.backend.run(self.ev, items, self.progress):
                self.cache[tuple(o.values.values())] = o
                self.history.append(o)
        return [self.cache[k] for k in keys]

    def one(self, u: np.ndarray) -> dict[str, float]:
        return self.outcomes(np.asarray(u, dtype=float)[None, :])[0].outputs


def _polish(search: _Search, u0: np.ndarray) -> str:
    spec = search.spec
    sign = 1.0 if spec.objective.sense == Sense.MINIMIZE else -1.0

    def objective(u):
        v = sign * search.one(u)[spec.objective.output]
        return v if np.isfinite(v) else FAILED

    def bound(c: Constraint, side: str):
        scale = max(abs(getattr(c, side)), 1.0)

        def g(u):
            v = search.one(u)[c.output]
            if not np.isfinite(v):
                return -FAILED
            return (v - c.min) / scale if side == "min" else (c.max - v) / scale
        return g

    cons = [{"type": "ineq", "fun": bound(c, side)} for c in spec.constraints
            for side in ("min", "max") if getattr(c, side) is not None]
    res = scipy.optimize.minimize(
        objective, u0, method="COBYLA", constraints=cons, bounds=[(0.0, 1.0)] * len(u0),
        options={"rhobeg": spec.optimizer.polish_step, "maxiter": spec.optimizer.polish_maxiter,
                 "tol": POLISH_TOL})
    return str(res.message)


def optimize(study: Study, backend, progress: Callable[[int], None] | None = None) -> Optimum:
    """Search the study's parameter ranges for its constrained optimum."""
    spec = study.spec
    opt = spec.optimizer
    search = _Search(study, backend, progress)

    def batch(X: np.ndarray) -> np.ndarray:  # X: (D x S), a whole generation
        return np.array([penalised(spec, o.outputs) for o in search.outcomes(np.atleast_2d(X.T))])

    de = scipy.optimize.differential_evolution(
        batch, bounds=[(0.0, 1.0)] * len(search.names), rng=np.random.default_rng(opt.seed),
        popsize=opt.popsize, maxiter=opt.maxiter, tol=opt.tol, atol=opt.atol, polish=False,
        vectorized=True, updating="deferred")
    polish_message = "not run (optimizer.polish: false)"
    if opt.polish:
        start = best_outcome(spec, search.history)
        u0 = np.array([r.to_unit(start.values[n]) for n, r in zip(search.names, search.ranges)])
        polish_message = _polish(search, u0)
    best = best_outcome(spec, search.history)
    return Optimum(values=dict(best.values), outputs=dict(best.outputs),
                   objective=best.outputs[spec.objective.output],
                   feasible=feasible(spec.constraints, best),
                   history=tuple(search.history), best_index=best.index,
                   generations=int(de.nit), de_message=str(de.message),
                   polish_message=polish_message)


def evaluate_at(study: Study, backend, values_list: list[dict[str, Any]],
                progress: Callable[[int], None] | None = None) -> list[Outcome]:
    """The study's outputs at given parameter values (e.g. the reference)."""
    ev = Evaluator(scenarios={k: v.raw for k, v in study.scenarios.items()},
                   paths=study.paths(), outputs=tuple(study.spec.outputs), keep_frf=True)
    return backend.run(ev, list(enumerate(values_list)), progress)
