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
from satsim.calibrate.targets import LinearFrf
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
#: The refinement also stops where the Gauss-Newton step is below this fraction of every
#: parameter's standard error (``stationary``): the estimate then errs by far less than its
#: interval (a step of 0.1 standard error widens the spread by 0.5 %).
STEP_OF_ERROR = 0.1
#: ... and, where the residual is (nearly) zero and the standard errors with it, below this
#: in the unit box: a noise-free fit goes on to the truth (XTOL here stopped a noise-free
#: plate fit 5e-5 short of it, outside its own interval).
STEP_FLOOR = 1e-9

_PROBLEM: Problem | None = None


def _init(problem: Problem) -> None:
    global _PROBLEM
    _PROBLEM = problem


def _evaluate(problem: Problem, values: np.ndarray, basis: np.ndarray | None = None
              ) -> tuple[np.ndarray | None, str]:
    """(residuals, "") or (None, why) at ``values`` (``basis``: Problem.case)."""
    try:
        return problem.residuals(values, basis), ""
    except SatsimError as err:
        return None, str(err).splitlines()[0]


def _cost(values: np.ndarray, basis: np.ndarray | None = None
          ) -> tuple[np.ndarray | None, str]:
    """``_evaluate`` in a worker, on the problem its initializer was given."""
    return _evaluate(_PROBLEM, values, basis)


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
        self.failures: dict[bytes, str] = {}
        self._pool = (ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                          initializer=_init, initargs=(problem,))
                      if workers > 1 else None)
        if self._pool is None:
            _init(problem)

    def many(self, stage: str, points: list[np.ndarray], basis: np.ndarray | None = None
             ) -> list[np.ndarray | None]:
        """The residuals at every point (None: the model failed there), side by side
        (``basis``: a nearby evaluation's, ``Problem.case``)."""
        bases = [basis] * len(points)
        results = (self._pool.map(_cost, points, bases) if self._pool is not None
                   else map(_cost, points, bases))
        return [self.known(stage, x, r, why) for x, (r, why) in zip(points, results)]

    def one(self, stage: str, values: np.ndarray) -> np.ndarray | None:
        """The residuals at ``values``, evaluated in this process (whose last evaluations
        ``Problem.case`` keeps: the refinement's point and its basis)."""
        return self.known(stage, values, *_evaluate(self.problem, values))

    def why(self, values: np.ndarray) -> str:
        """Why the evaluation at ``values`` failed (its error's first line)."""
        return self.failures.get(_key(values), "not evaluated")

    def known(self, stage: str, values: np.ndarray, r: np.ndarray | None, why: str = ""
              ) -> np.ndarray | None:
        """Log and count an evaluation (``why``: its failure); returns ``r``."""
        self.log.add(stage, values, r)
        if r is None:
            self.failures[_key(values)] = why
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
    Jacobian (d r / d unit-box coordinate, by forward differences at the optimum), the start
    it came from, the refinement's evaluations, why it stopped, and the model's FRF there."""

    unit: np.ndarray
    values: np.ndarray
    residuals: np.ndarray
    jacobian: np.ndarray
    start: np.ndarray
    iterations: int
    message: str
    case: LinearFrf


def _key(u: np.ndarray) -> bytes:
    return np.asarray(u, float).tobytes()


def _fd_steps(u: np.ndarray) -> np.ndarray:
    """Forward-difference steps in the unit box (backward at the upper bound)."""
    return np.where(u + FD_STEP <= 1.0, FD_STEP, -FD_STEP)


class _Refinement:
    """``fun`` and ``jac`` for least_squares: the residuals at a point (in this process), the
    forward-difference Jacobian there (its columns side by side), each evaluated once."""

    def __init__(self, ev: Evaluator, to_values: Callable[[np.ndarray], np.ndarray]):
        self.ev, self.to_values = ev, to_values
        self.f: dict[bytes, np.ndarray] = {}
        self.J: dict[bytes, np.ndarray] = {}
        #: (key, LinearFrf) of the last point a Jacobian was made at (least_squares asks
        #: only at accepted points; its result is the last of them).
        self.accepted: tuple[bytes, LinearFrf] | None = None

    def _failed(self, u: np.ndarray) -> SatsimError:
        return SatsimError("calibrate: the model failed at or next to the refinement's point "
                           f"{self.to_values(u).tolist()}: {self.ev.why(self.to_values(u))}")

    def fun(self, u: np.ndarray) -> np.ndarray:
        key = _key(u)
        if key not in self.f:
            r = self.ev.one("refine", self.to_values(u))
            if r is None:
                raise self._failed(u)
            self.f[key] = r
        return self.f[key]

    def jac(self, u: np.ndarray) -> np.ndarray:
        key = _key(u)
        if key not in self.J:
            f0, steps = self.fun(u), _fd_steps(u)
            shifted = [u + s * np.eye(len(u))[j] for j, s in enumerate(steps)]
            # Each column is projected from the point's own Krylov basis: the shifted models
            # are near it, so most of their lines hold in it and few factorisations remain.
            self.accepted = (key, self.ev.problem.case(self.to_values(u)))
            cols = self.ev.many("jacobian", [self.to_values(x) for x in shifted],
                                self.accepted[1].basis)
            if any(c is None for c in cols):
                raise self._failed(shifted[[c is None for c in cols].index(True)])
            self.J[key] = np.column_stack([(c - f0) / s for c, s in zip(cols, steps)])
        return self.J[key]

    def stop(self, intermediate_result: scipy.optimize.OptimizeResult) -> None:
        """least_squares' callback (scipy passes the result by this parameter's name):
        StopIteration once the accepted point is ``stationary``."""
        x = intermediate_result.x
        if stationary(self.jac(x), self.fun(x), x):
            raise StopIteration


def stationary(J: np.ndarray, r: np.ndarray, u: np.ndarray) -> bool:
    """True where the Gauss-Newton step with Jacobian ``J`` moves no parameter by more than
    STEP_OF_ERROR of its standard error (nor by more than STEP_FLOOR of the unit box where
    the residual is zero), parameters pressed against a bound left out: a further step would
    change the result by less than the data can tell."""
    m, p = J.shape
    step = np.linalg.lstsq(J, -r, rcond=None)[0]
    free = ~(((u <= 1e-9) & (step < 0)) | ((u >= 1 - 1e-9) & (step > 0)))
    if not free.any():
        return True
    Jf = J[:, free]  # the step of the others with those held at their bound
    step = np.linalg.lstsq(Jf, -r, rcond=None)[0]
    sigma2 = r @ r / max(m - p, 1)
    se = np.sqrt(np.maximum(np.diag(np.linalg.pinv(Jf.T @ Jf)) * sigma2, 0.0))
    return bool(np.all(np.abs(step) <= np.maximum(STEP_OF_ERROR * se, STEP_FLOOR)))


def search(ev: Evaluator, starts: int, seed: int,
           initial: np.ndarray | None = None) -> Search:
    """The start (the scenario's values and ``starts`` Latin-hypercube points; the best
    sum of squares wins), then the refinement from it, which ends where the point is
    ``stationary`` (or by least_squares' own XTOL, FTOL, MAX_REFINEMENTS). ``initial``: the
    residuals at the scenario's values, when already evaluated.

    Raises:
      SatsimError: every start failed (the first one's reason), or the model failed during
        the refinement.
    """
    params = ev.problem.params
    u0 = np.array([p.to_unit(p.initial) for p in params])

    def to_values(u: np.ndarray) -> np.ndarray:
        # The scenario's own values at its point: the unit-box round trip moves them by an
        # ulp, which would be another evaluation.
        if np.array_equal(u, u0):
            return np.array([p.initial for p in params], dtype=float)
        return np.array([p.from_unit(x) for p, x in zip(params, u)])

    lhs = list(latin_hypercube(starts, len(params), seed))
    if initial is None:
        results = ev.many("start", [to_values(u) for u in [u0, *lhs]])
    else:
        ev.known("start", to_values(u0), initial)
        results = [initial, *ev.many("start", [to_values(u) for u in lhs])]
    points = [u0, *lhs]
    costs = [r @ r if r is not None else np.inf for r in results]
    best = int(np.argmin(costs))
    if not np.isfinite(costs[best]):
        raise SatsimError(f"calibrate: every start failed; at the scenario's values: "
                          f"{ev.why(to_values(u0))}")
    ref = _Refinement(ev, to_values)
    if best == 0:  # evaluated in this process already (else again here, for its basis)
        ref.f[_key(u0)] = results[0]
    res = scipy.optimize.least_squares(ref.fun, points[best], jac=ref.jac, bounds=(0.0, 1.0),
                                       method="trf", x_scale=1.0, xtol=XTOL, ftol=FTOL,
                                       gtol=1e-10, max_nfev=MAX_REFINEMENTS, callback=ref.stop)
    message = (f"stationary: the next Gauss-Newton step is under {STEP_OF_ERROR:g} of every "
               "parameter's standard error" if res.status == -2 else str(res.message))
    J = ref.jac(res.x)
    return Search(unit=res.x, values=to_values(res.x), residuals=ref.fun(res.x), jacobian=J,
                  start=to_values(points[best]), iterations=int(res.nfev), message=message,
                  case=ref.accepted[1])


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
