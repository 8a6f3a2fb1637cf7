"""Frequency response of a large sparse second-order system by rational Krylov projection.

(K - w^2 M + i w C) X(w) = B at many frequencies w: instead of one sparse factorisation per
frequency, a few factorisations at shift frequencies w_k give the Taylor moments of X about each
shift (second-order Krylov: X_0 = Z^-1 B, X_j = -Z^-1 ((C + 2 i w_k M) X_{j-1} + M X_{j-2})).
Their real and imaginary parts span a real basis V; the Galerkin projection V^T (K, M, C) V is a
small real second-order system (symmetric K, M stay symmetric, so passivity is kept) solved
densely at every frequency. Shifts are added where the true residual
||(K - w^2 M + i w C) V q - B|| / ||B|| is largest until it is below ``rtol`` at every
frequency: the answer carries its own a-posteriori check, and is exact at the shifts.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from satsim import numerical
from satsim.simulation.threads import single_threaded

#: Relative residual at which a frequency is converged. An output then errs relative to its
#: channel's peak by about the residual, not relative to itself: on the 12-cell cube's six
#: outputs over 200 lines (1-200 Hz) against direct sparse solves, at 1e-4 (7 shifts) lines
#: 60-70 dB below a peak erred by up to 4 % (0.4 dB; 9e-5 of the peak), at 1e-6 (13 shifts,
#: twice the time) by 8e-6 of themselves at most (2026-12-24). 1e-6 since then: a fit to
#: a measurement weighs every line's dB alike (``satsim calibrate``), and a notch's level
#: is a result too. tests/simulation/test_sparse_linear.py holds states and lines to it.
RTOL = 1e-6
#: Taylor moments taken at each shift.
MOMENTS = 12
#: Most shifts before the projection gives up (the caller then solves directly).
MAX_SHIFTS = 60


@dataclass(frozen=True)
class Projection:
    """The converged reduced model and how it was reached.

    Attributes:
      states: (n_freqs x nv x n_inputs) complex X(w) = V q(w).
      residual: (n_freqs,) relative residual ||Z V q - B||_F / ||B||_F at each frequency (at
        the shifts, where X is in the basis, only round-off).
      shifts_hz: frequencies where a sparse factorisation was made.
      basis: (nv x r) the real orthonormal basis V (its span holds every X(w) within
        ``rtol``; systems near this one can be solved in it too).
    """

    states: np.ndarray
    residual: np.ndarray
    shifts_hz: np.ndarray
    basis: np.ndarray

    @property
    def basis_size(self) -> int:
        """Columns of V."""
        return self.basis.shape[1]


#: Largest relative residual of a test solve accepted from a factorisation with diagonal
#: pivots (SuperLU's symmetric mode); above it the matrix is refactored with partial pivoting.
PIVOT_FREE_RESIDUAL = 1e-9


@single_threaded
def factorise(K, M, C, w: float):
    """Sparse LU of K - w^2 M + i w C.

    K, M, C are structurally symmetric: a minimum-degree ordering on A^T + A fills far less
    than SuperLU's default COLAMD on closed plate assemblies (measured 3-30x faster), and
    SuperLU's symmetric mode (diagonal pivots, kept only if a test solve is accurate) another
    3-10x on the cube (0.14-0.47 s instead of 1.3-1.8 s at nv 4032; fill 9.8 instead of 11.7).
    """
    return factor(K - w**2 * M + 1j * w * C)


@single_threaded
def factor(Z):
    """Sparse LU of a structurally symmetric matrix Z (``factorise``'s ordering and pivoting:
    diagonal pivots kept only if a test solve is accurate, else partial pivoting)."""
    Z = scipy.sparse.csc_matrix(Z)
    lu = scipy.sparse.linalg.splu(Z, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                  options={"SymmetricMode": True})
    b = np.cos(np.arange(Z.shape[0], dtype=float))  # a deterministic test right-hand side
    x = lu.solve(b.astype(complex))
    if np.linalg.norm(Z @ x - b) <= PIVOT_FREE_RESIDUAL * np.linalg.norm(b):
        return lu
    return scipy.sparse.linalg.splu(Z, permc_spec="MMD_AT_PLUS_A")


def moments(lu, M, C, B: np.ndarray, w: float, count: int) -> np.ndarray:
    """(nv x count*n_inputs) complex Taylor moments of X(s) about s = i w, each block scaled
    to unit norm (the span is what matters)."""
    s0 = 1j * w
    prev2 = np.zeros(B.shape, dtype=complex)
    prev = lu.solve(B.astype(complex))
    out = [prev]
    Z1 = C + 2 * s0 * M
    for _ in range(count - 1):
        nxt = -lu.solve(Z1 @ prev + M @ prev2)
        scale = np.linalg.norm(nxt)
        if scale == 0 or not np.isfinite(scale):
            break
        prev2, prev = prev / scale, nxt / scale
        out.append(prev)
    return np.hstack(out)


def extend_basis(V: np.ndarray, W: np.ndarray, drop: float = 1e-10) -> np.ndarray:
    """V (orthonormal columns) extended by the directions of W (real) not already in it."""
    W = W / np.maximum(np.linalg.norm(W, axis=0), 1e-300)
    for _ in range(2):  # classical Gram-Schmidt twice is as good as modified once
        if V.shape[1]:
            W = W - V @ (V.T @ W)
    U, S, _ = scipy.linalg.svd(W, full_matrices=False)
    U = U[:, S > drop]
    if V.shape[1]:
        U = U - V @ (V.T @ U)
        U, _ = np.linalg.qr(U)
    return np.hstack([V, U])


def reduced_solve(Kr, Mr, Cr, Br, w: np.ndarray) -> np.ndarray:
    """q (n_freqs x r x n_inputs) of the projected system at angular frequencies w."""
    return pencil_solve(Kr, Mr, Cr, Br, -(w**2), 1j * w)


def pencil_solve(Kr, Mr, Cr, Br, mass_coef: np.ndarray, damping_coef: np.ndarray) -> np.ndarray:
    """q (n x r x n_inputs) solving (Kr + mass_coef Mr + damping_coef Cr) q = Br for each of
    the n coefficient pairs (continuous steady state: -w^2 and i w)."""
    Z = (Kr[None] + np.asarray(mass_coef)[:, None, None] * Mr[None]
         + np.asarray(damping_coef)[:, None, None] * Cr[None])
    return np.linalg.solve(Z, np.broadcast_to(Br.astype(complex), (len(Z),) + Br.shape))


def apply_basis(AV: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(f x n x i) A V q for real AV (n x r) and complex q (f x r x i): two real matrix
    products over all frequencies at once (a batched complex product is ~10x slower)."""
    f, r, i = q.shape
    Q = np.moveaxis(q, 1, 0).reshape(r, f * i)
    out = AV @ Q.real + 1j * (AV @ Q.imag)
    return np.moveaxis(out.reshape(AV.shape[0], f, i), 0, 1)


def residuals(KV, MV, CV, B: np.ndarray, q: np.ndarray, w: np.ndarray) -> np.ndarray:
    """||(K - w^2 M + i w C) V q - B||_F / ||B||_F per frequency."""
    return pencil_residuals(KV, MV, CV, B, q, -(w**2), 1j * w)


def pencil_residuals(KV, MV, CV, B: np.ndarray, q: np.ndarray, mass_coef: np.ndarray,
                     damping_coef: np.ndarray) -> np.ndarray:
    """||(K + mass_coef M + damping_coef C) V q - B||_F / ||B||_F per coefficient pair."""
    R = (apply_basis(KV, q) + np.asarray(mass_coef)[:, None, None] * apply_basis(MV, q)
         + np.asarray(damping_coef)[:, None, None] * apply_basis(CV, q) - B[None])
    return np.linalg.norm(R, axis=(1, 2)) / np.linalg.norm(B)


@numerical.stage("Krylov reduction")
@single_threaded
def project(K, M, C, B: np.ndarray, freqs_hz: np.ndarray, *, rtol: float = RTOL,
            n_moments: int = MOMENTS, max_shifts: int = MAX_SHIFTS,
            basis: np.ndarray | None = None) -> Projection | None:
    """X(w) at every frequency within ``rtol`` relative residual, or None if ``max_shifts``
    factorisations do not get there. ``basis``: orthonormal columns to start from (a nearby
    system's ``Projection.basis``): shifts are then added only where its residual is above
    ``rtol``, and none where it already holds."""
    K, M, C = (scipy.sparse.csr_matrix(A) for A in (K, M, C))
    B = np.asarray(B, dtype=float)
    freqs = np.asarray(freqs_hz, dtype=float)
    w = 2 * np.pi * freqs
    V = np.zeros((K.shape[0], 0)) if basis is None else np.array(basis, dtype=float)
    KV, MV, CV = (A @ V for A in (K, M, C))
    shifts: list[int] = []
    # Start at the two ends and the (log) middle of the band; from a basis, where it fails.
    start = sorted({0, len(freqs) - 1, int(np.argmin(np.abs(np.log(freqs / np.sqrt(freqs[0] * freqs[-1])))))})
    queue = start if basis is None else []
    open_: np.ndarray | None = None
    res = np.zeros(len(w))
    while True:
        for k in queue:
            lu = factorise(K, M, C, w[k])
            X = moments(lu, M, C, B, w[k], n_moments)
            new = extend_basis(V, np.hstack([X.real, X.imag]))
            added = new[:, V.shape[1]:]
            V = new
            KV, MV, CV = (np.hstack([P, A @ added]) for P, A in ((KV, K), (MV, M), (CV, C)))
            shifts.append(k)
        Kr, Mr, Cr = V.T @ KV, V.T @ MV, V.T @ CV
        Kr, Mr, Br = 0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T), V.T @ B
        # Re-solve only what was open; when nothing is, every frequency once more (a grown
        # basis changes every q), which ends the loop if all of them hold.
        sel = np.flatnonzero(open_) if open_ is not None and open_.any() else np.arange(len(w))
        q_sel = reduced_solve(Kr, Mr, Cr, Br, w[sel])
        res_sel = residuals(KV, MV, CV, B, q_sel, w[sel])
        res = np.zeros(len(w)) if open_ is None or len(sel) == len(w) else res
        res[sel] = res_sel
        if len(sel) == len(w):
            q = q_sel
        # At a shift X is in the basis: what residual is left there is round-off.
        open_ = (res > rtol) & ~np.isin(np.arange(len(w)), shifts)
        if not open_.any():
            if len(sel) == len(w):
                break
            queue = []  # no new shift: check every frequency at the next pass
            continue
        if len(shifts) >= max_shifts:
            return None
        queue = _next_shifts(np.where(open_, res, 0.0), rtol, set(shifts))
        if not queue:  # every open frequency is a shift already: round-off bound
            return None
    states = apply_basis(V, q)
    return Projection(states=states, residual=res, shifts_hz=freqs[sorted(shifts)], basis=V)


def _next_shifts(res: np.ndarray, rtol: float, used: set[int], most: int = 4) -> list[int]:
    """The worst frequency of each run of unconverged frequencies, worst runs first."""
    bad = res > rtol
    runs, k = [], 0
    while k < len(res):
        if bad[k]:
            j = k
            while j < len(res) and bad[j]:
                j += 1
            worst = k + int(np.argmax(res[k:j]))
            runs.append((res[worst], worst))
            k = j
        else:
            k += 1
    picks = [i for _, i in sorted(runs, reverse=True) if i not in used]
    return picks[:most]
