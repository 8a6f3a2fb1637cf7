"""Explicit time-step limit of the linearised model, and the check a time-domain run makes.

The limit is the model's own, not an estimate from the scenario: for MuJoCo's Euler the
largest h with h^2 K + 2 h C <= 4 M (every vector, so every mode and every mix of stiffness and
damping the model has); for RK4 a bound from the largest undamped natural angular frequency
w_max of (K, M) and the largest damping rate c_max of (C, M). Only stepping needs it: modes,
``generate`` and the frequency-domain method do not.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse.linalg

from satsim import numerical
from satsim.errors import ScenarioError
from satsim.scenario.schema import Analysis, Integrator
from satsim.simulation.linear import LinearModel, lanczos_start

#: Fraction of the computed limit a run may use: the limit holds for the linear model; the
#: margin covers MuJoCo's explicit tendon damping and round-off near the boundary.
STABILITY_MARGIN = 0.9
#: |R(i y)| <= 1 for RK4 up to |y| = 2 sqrt(2).
_RK4_IMAG_LIMIT = 2.8284271247461903
#: Dense eigen-solvers below this many DOFs.
_DENSE_NV = 400


@dataclass(frozen=True)
class StepLimit:
    """Stability of explicit stepping for a linearised model.

    Attributes:
      omega_max: largest undamped natural angular frequency (rad/s).
      damping_rate_max: largest eigenvalue c_max of (C, M) (1/s).
      limit_s: largest stable timestep (s) before the margin; None for integrators implicit in
        the elastic forces (``discrete``, ``implicit``, ``implicitfast``).
    """

    omega_max: float
    damping_rate_max: float
    limit_s: float | None

    @property
    def allowed_s(self) -> float | None:
        """The timestep a run may use: ``STABILITY_MARGIN`` x the limit."""
        return None if self.limit_s is None else STABILITY_MARGIN * self.limit_s


def _rk4_gain(z: complex) -> float:
    return abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)


def explicit_step_limit(omega: float, zeta: float, integrator: Integrator) -> float | None:
    """Largest stable timestep (s) for a mode of angular frequency ``omega`` (rad/s) and
    damping ratio ``zeta``; None for integrators that are not explicit in the elastic forces.

    Euler (MuJoCo's semi-implicit Euler, damping explicit): 2 (sqrt(1 + zeta^2) - zeta) / omega,
    exact. RK4: the largest h with |R(h s)| <= 1 for both poles s of the mode, by bisection
    (2.785 / omega undamped).
    """
    if integrator is Integrator.EULER:
        return 2.0 * (np.sqrt(1.0 + zeta**2) - zeta) / omega
    if integrator is not Integrator.RK4:
        return None
    if zeta < 1:
        poles = [omega * complex(-zeta, np.sqrt(1 - zeta**2))]
    else:
        r = np.sqrt(zeta**2 - 1)
        poles = [complex(-omega * (zeta - r)), complex(-omega * (zeta + r))]
    lo, hi = 0.0, 2 * _RK4_IMAG_LIMIT / omega
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if all(_rk4_gain(mid * p) <= 1 + 1e-12 for p in poles):
            lo = mid
        else:
            hi = mid
    return lo


def _largest(A, M, nv: int) -> float:
    """Largest eigenvalue of the symmetric pencil (A, M), M positive definite."""
    if nv <= _DENSE_NV:
        A = np.asarray(A.todense() if hasattr(A, "todense") else A)
        Md = np.asarray(M.todense() if hasattr(M, "todense") else M)
        A, Md = 0.5 * (A + A.T), 0.5 * (Md + Md.T)
        return float(scipy.linalg.eigh(A, Md, eigvals_only=True,
                                       subset_by_index=[nv - 1, nv - 1])[0])
    A = 0.5 * (A + A.T)
    M = 0.5 * (M + M.T)
    val = scipy.sparse.linalg.eigsh(A, k=1, M=M, which="LA", tol=1e-6,
                                    return_eigenvectors=False, v0=lanczos_start(A.shape[0]))
    return float(val[0]) * (1 + 1e-5)  # Lanczos tolerance, rounded up


def _top_vector(A, M, nv: int) -> tuple[float, np.ndarray]:
    """Largest eigenvalue of the pencil (A, M) and its eigenvector."""
    A = 0.5 * (A + A.T)
    M = 0.5 * (M + M.T)
    if nv <= _DENSE_NV:
        Ad = np.asarray(A.todense() if hasattr(A, "todense") else A)
        Md = np.asarray(M.todense() if hasattr(M, "todense") else M)
        val, vec = scipy.linalg.eigh(Ad, Md, subset_by_index=[nv - 1, nv - 1])
        return float(val[0]), vec[:, 0]
    val, vec = scipy.sparse.linalg.eigsh(A, k=1, M=M, which="LA", tol=1e-8,
                                         v0=lanczos_start(A.shape[0]))
    return float(val[0]), vec[:, 0]


def euler_limit(K, M, C, nv: int, *, start: float) -> float:
    """Largest h with h^2 K + 2 h C <= 4 M (in the sense of quadratic forms).

    MuJoCo's Euler (velocity first, then position, damping explicit) is stable for a mode of
    (w, c = 2 zeta w) iff h^2 w^2 + 2 h c <= 4 (the Jury conditions of its 2 x 2 amplification
    matrix), i.e. h <= (sqrt(4 w^2 + c^2) - c) / w^2. Asked of every vector at once, that is
    the largest eigenvalue of (h^2 K + 2 h C, M) <= 4: the worst combination of stiffness and
    damping the model really has, not the largest of each paired (the cube's stiffest modes
    are undamped membrane modes, its most damped ones bending modes). Solved by fixed-point
    iteration on the top eigenvector (h from its Rayleigh quotients), from ``start``.
    """
    h = start
    for _ in range(20):
        _, phi = _top_vector(h * h * K + 2 * h * C, M, nv)
        m = float(phi @ (M @ phi))
        a, b = float(phi @ (K @ phi)) / m, float(phi @ (C @ phi)) / m
        new = (np.sqrt(b * b + 4 * a) - b) / a if a > 0 else 2.0 / b
        if abs(new - h) <= 1e-6 * h:
            return float(min(new, h))
        h = new
    lam, _ = _top_vector(h * h * K + 2 * h * C, M, nv)
    return float(h * min(1.0, 2.0 / np.sqrt(lam)))  # unconverged: scaled into the safe side


@numerical.stage("time step limit")
def step_limit(lin: LinearModel, integrator: Integrator) -> StepLimit:
    """The explicit step limit of the linearised model under ``integrator``.

    Euler: :func:`euler_limit` (exact for classically damped modes). RK4: worst case over the
    modes the bounds w <= w_max and 2 zeta w <= c_max allow, the minimum over w in
    [w_max / 20, w_max] with zeta = c_max / (2 w).
    """
    K, M, C = lin.sparse
    lam_k = max(_largest(K, M, lin.nv), 0.0)
    damped = C.nnz and np.any(C.data)  # stored zeros (undamped tendons) are no damping
    c_max = max(_largest(C, M, lin.nv), 0.0) if damped else 0.0
    w_max = float(np.sqrt(lam_k))
    if w_max == 0.0:
        return StepLimit(0.0, c_max, None)
    if integrator is Integrator.EULER:
        bound = explicit_step_limit(w_max, c_max / (2 * w_max), integrator)
        limit = euler_limit(K, M, C, lin.nv, start=2.0 / w_max) if c_max > 0 else bound
        limit = max(limit, bound)  # the paired worst case is a lower bound of the limit
    elif integrator is Integrator.RK4:
        limit = min(explicit_step_limit(w, c_max / (2 * w), integrator)
                    for w in np.linspace(w_max / 20, w_max, 40))
    else:
        limit = None
    return StepLimit(omega_max=w_max, damping_rate_max=c_max, limit_s=limit)


@numerical.stage("time step limit")
def check_timestep(lin: LinearModel, analysis: Analysis, model=None) -> StepLimit:
    """Refuse a time step above the model's stability limit (before any stepping).

    ``model`` (the scenario's model section) adds what to change in it to the message.

    Raises:
      ScenarioError: naming analysis.timestep_s, the limit and what to change.
    """
    lim = step_limit(lin, analysis.integrator)
    allowed = lim.allowed_s
    if allowed is not None and analysis.timestep_s > allowed:
        raise ScenarioError(
            f"analysis.timestep_s: {analysis.timestep_s:g} s exceeds the "
            f"{analysis.integrator.value} stability limit of this model, {allowed:.3g} s "
            f"(highest natural frequency {lim.omega_max / (2 * np.pi):.4g} Hz, largest damping "
            f"rate {lim.damping_rate_max:.3g} 1/s, margin {STABILITY_MARGIN:g}); lower the "
            f"timestep or coarsen the mesh{shear_hint(model)}")
    return lim


def shear_hint(model) -> str:
    """What raises the step limit of a plate or cube with the core's shear (for messages)."""
    for key in ("cube", "plate"):
        owner = getattr(model, key, None)
        if getattr(owner, "shear", None) == "first_order":
            return (f", or raise model.{key}.rotary_inertia_scale (now "
                    f"{owner.rotary_inertia_scale:g}; the limit grows about in proportion, the "
                    f"band's modes fall slightly), or set model.{key}.shear: kirchhoff")
    return ""
