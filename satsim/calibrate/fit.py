"""The search: a Latin-hypercube start over the parameter box on all cores, then a
trust-region Gauss-Newton refinement (scipy's least_squares, the Jacobian by forward
differences evaluated side by side); and the statistics at the optimum: confidence
intervals from the local Jacobian and the residual variance, correlations, and the
combinations the data cannot tell apart."""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np
import scipy.optimize
import scipy.stats
from scipy.stats import qmc

from satsim.calibrate.model import Problem
from satsim.errors import SatsimError

#: Forward-difference step of the Jacobian, in the unit box (a decade-wide log range: 0.23 %
#: of the value); far above the linearisation's own differencing noise (~1e-8).
FD_STEP = 1e-3
#: Parameters whose estimates correlate beyond this are reported as not identifiable apart.
MAX_CORRELATION = 0.95
#: A singular value of the column-normalised Jacobian below this fraction of the largest
#: marks a combination of parameters the data do not determine (two parameters at
#: |correlation| 0.995 give 0.05).
NEAR_ZERO_SINGULAR = 0.05
#: A right singular vector's entries above this name the parameters of that combination.
COMBINATION_ENTRY = 0.3
#: The refinement stops when a step moves the unit box by less than this (relative; 1e-4 of
#: a decade-wide log range is 0.02 % of the value, well inside any interval it reports) or
#: lowers the sum of squares by less than FTOL of it; at most MAX_REFINEMENTS evaluations.
XTOL = 1e-4
FTOL = 1e-6
MAX_REFINEMENTS = 40

_PROBLEM: Problem | None = None


def _init(problem: Problem) -> None:
    global _PROBLEM
    _PROBLEM = problem


def _cost(values: np.ndarray) -> tuple[np.ndarray | None, str]:
    """(residuals, "") or (None, why) at ``values`` in a worker."""
    try:
        return _PROBLEM.residuals(values), ""
    except SatsimError as err:
        return None, str(err).splitlines()[0]


@dataclass
class Evaluations:
    """Every evaluation made, in order: stage, values, sum of squares (inf: failed)."""

    rows: list[tuple[str, tuple[float, ...], float]] = field(default_factory=list)

    def add(self, stage: str, values: np.ndarray, r: np.ndarray | None) -> None:
        self.rows.append((stage, tuple(float(v) for v in values),
                          float(r @ r) if r is not None else float("inf")))


class Evaluator:
    """Evaluates the problem at many points on ``workers`` processes (1: in this one)."""

    def __init__(self, problem: Problem, workers: int, progress: Callable[[int], None]):
        self.problem, self.progress = problem, progress
        self.log = Evaluations()
        self._pool = (ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                          initializer=_init, initargs=(problem,))
                      if workers > 1 else None)
        if self._pool is None:
            _init(problem)

    def many(self, stage: str, points: list[np.ndarray]) -> list[np.ndarray | None]:
        results = (self._pool.map(_cost, points) if self._pool is not None
                   else map(_cost, points))
        out = []
        for x, (r, _) in zip(points, results):
            self.log.add(stage, x, r)
            self.progress(1)
            out.append(r)
        return out

    def one(self, stage: str, values: np.ndarray) -> np.ndarray:
        r = self.problem.residuals(values)
        self.log.add(stage, values, r)
        self.progress(1)
        return r

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)


def latin_hypercube(count: int, dims: int, seed: int) -> np.ndarray:
    """``count`` points of a Latin hypercube in the unit box (count x dims)."""
    return qmc.LatinHypercube(d=dims, seed=seed).random(count)


@dataclass(frozen=True)
class Search:
    """The search's result: the optimum in the unit box and as values, its residuals and
    Jacobian (d r / d unit-box coordinate), the start it came from."""

    unit: np.ndarray
    values: np.ndarray
    residuals: np.ndarray
    jacobian: np.ndarray
    start: np.ndarray
    iterations: int
    message: str


def search(ev: Evaluator, starts: int, seed: int) -> Search:
    """The start (the scenario's values and ``starts`` Latin-hypercube points; the best
    sum of squares wins), then the refinement from it.

    Raises:
      SatsimError: every start failed (the first one's reason).
    """
    params = ev.problem.params
    to_values = lambda u: np.array([p.from_unit(x) for p, x in zip(params, u)])  # noqa: E731
    u0 = np.array([p.to_unit(p.initial) for p in params])
    points = [u0, *latin_hypercube(starts, len(params), seed)]
    results = ev.many("start", [to_values(u) for u in points])
    costs = [r @ r if r is not None else np.inf for r in results]
    best = int(np.argmin(costs))
    if not np.isfinite(costs[best]):
        raise SatsimError(f"calibrate: every start failed; at the scenario's values: "
                          f"{_cost(to_values(u0))[1]}")
    cache: dict[bytes, np.ndarray] = {}

    def fun(u: np.ndarray) -> np.ndarray:
        key = np.asarray(u, float).tobytes()
        if key not in cache:
            cache[key] = ev.one("refine", to_values(u))
        return cache[key]

    jacobians: dict[bytes, np.ndarray] = {}

    def jac(u: np.ndarray) -> np.ndarray:
        key = np.asarray(u, float).tobytes()
        if key in jacobians:  # the statistics ask again at the optimum
            return jacobians[key]
        f0 = fun(u)
        steps = [FD_STEP if u[j] + FD_STEP <= 1.0 else -FD_STEP for j in range(len(u))]
        shifted = [u + s * np.eye(len(u))[j] for j, s in enumerate(steps)]
        cols = ev.many("jacobian", [to_values(x) for x in shifted])
        if any(c is None for c in cols):
            raise SatsimError("calibrate: the model failed next to the refinement's point "
                              f"{to_values(u).tolist()}")
        jacobians[key] = np.column_stack([(c - f0) / s for c, s in zip(cols, steps)])
        return jacobians[key]

    res = scipy.optimize.least_squares(fun, points[best], jac=jac, bounds=(0.0, 1.0),
                                       method="trf", x_scale=1.0, xtol=XTOL, ftol=FTOL,
                                       gtol=1e-10, max_nfev=MAX_REFINEMENTS)
    return Search(unit=res.x, values=to_values(res.x), residuals=fun(res.x), jacobian=jac(res.x),
                  start=to_values(points[best]), iterations=int(res.nfev),
                  message=str(res.message))


@dataclass(frozen=True)
class Statistics:
    """Local statistics at the optimum (fitted coordinates: log10 or linear per parameter).

    Attributes:
      dof: residuals minus parameters; sigma2: residual variance (sum of squares / dof).
      covariance: (p x p), or None without enough residuals.
      std_error, ci95: per parameter in its value (ci95: (lo, hi), None without dof).
      correlation: (p x p) or None; singular: the column-normalised Jacobian's singular
        values over the largest; combinations: [(singular value, {parameter: entry})] of the
        near-zero ones; non_identifiable: parameters in a near-zero combination or a pair
        correlated beyond MAX_CORRELATION; at_bound: parameters on a search bound.
    """

    dof: int
    sigma2: float
    covariance: np.ndarray | None
    ci95: list[tuple[float, float] | None]
    correlation: np.ndarray | None
    singular: np.ndarray
    combinations: list[tuple[float, dict[str, float]]]
    pairs: list[tuple[str, str, float]]
    non_identifiable: list[str]
    at_bound: list[str]


def statistics(found: Search, params: tuple) -> Statistics:
    """Confidence intervals from the Jacobian and the residual variance, correlations and
    the combinations the data do not determine (see the module constants). The covariance
    is solved in the unit box (columns of one scale) and mapped to the fitted coordinates
    (log10 or the value) by each parameter's span."""
    J, r = found.jacobian, found.residuals
    m, p = J.shape
    names = [q.path for q in params]
    span = np.array([q.span for q in params])
    norms = np.linalg.norm(J, axis=0)
    _, s, vt = np.linalg.svd(J / np.where(norms > 0, norms, 1.0), full_matrices=False)
    rel = s / s[0] if s[0] > 0 else np.zeros_like(s)
    combos = [(float(rel[i]), {names[j]: float(vt[i, j]) for j in range(p)
                               if abs(vt[i, j]) > COMBINATION_ENTRY})
              for i in range(len(rel)) if rel[i] < NEAR_ZERO_SINGULAR]
    dof = m - p
    cov = corr = None
    ci: list[tuple[float, float] | None] = [None] * p
    sigma2 = float(r @ r / dof) if dof > 0 else float("nan")
    pairs: list[tuple[str, str, float]] = []
    if dof > 0 and np.all(norms > 0):
        Jn = J / norms  # unit columns: the inverse is taken on a well-scaled matrix
        cov = sigma2 * np.linalg.pinv(Jn.T @ Jn) / np.outer(norms, norms) * np.outer(span, span)
        se = np.sqrt(np.maximum(np.diag(cov), 0.0))
        corr = cov / np.outer(se, se)
        tq = scipy.stats.t.ppf(0.975, dof)
        for j, q in enumerate(params):
            t = q.transform(found.values[j])
            lo, hi = t - tq * se[j], t + tq * se[j]
            ci[j] = (float(10**lo), float(10**hi)) if q.log else (float(lo), float(hi))
        pairs = [(names[i], names[j], float(corr[i, j])) for i in range(p)
                 for j in range(i + 1, p) if abs(corr[i, j]) > MAX_CORRELATION]
    bad = {n for _, c in combos for n in c} | {n for a, b, _ in pairs for n in (a, b)}
    bad |= {names[j] for j in range(p) if norms[j] == 0}
    at_bound = [names[j] for j in range(p) if min(found.unit[j], 1 - found.unit[j]) < 1e-6]
    return Statistics(dof=dof, sigma2=sigma2, covariance=cov, ci95=ci, correlation=corr,
                      singular=rel, combinations=combos, pairs=pairs,
                      non_identifiable=[n for n in names if n in bad], at_bound=at_bound)
