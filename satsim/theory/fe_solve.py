"""Sparse solvers of linear structural models: modes, static response, direct and reduced FRFs.

SuperLU calls run with one BLAS thread: on a shared 2-core machine a multi-threaded BLAS makes
a complex factorisation 10-50 times slower (measured: 0.1 s vs up to 13 s at 1488 DOF).
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse import csgraph
from threadpoolctl import threadpool_limits

#: Largest normwise backward error |A x - b| / (|A| |x| + |b|) (infinity norms) accepted from a
#: factorisation without pivoting (symmetric mode); above it the matrix is refactored with
#: partial pivoting. A stable solve gives ~1e-16 n^(1/2).
PIVOT_FREE_RESIDUAL = 1e-8
#: Subgraphs this small end the nested dissection.
DISSECTION_LEAF = 64


def nested_dissection(matrix: sp.spmatrix, leaf: int = DISSECTION_LEAF) -> np.ndarray:
    """Fill-reducing order of a structurally symmetric matrix by graph nested dissection.

    Each connected subgraph is split by the middle level of a breadth-first search from a
    pseudo-peripheral vertex; the two halves are ordered first, the separator last.

    Returns:
      (n,) permutation of the row/column indices.
    """
    a = sp.csr_matrix(matrix)
    graph = sp.csr_matrix((np.ones(a.nnz), a.indices, a.indptr), shape=a.shape)
    order: list[np.ndarray] = []
    stack = [np.arange(a.shape[0])]
    pending: list[np.ndarray] = []  # separators, emitted after both halves (reversed later)
    while stack:
        idx = stack.pop()
        if len(idx) <= leaf:
            order.append(idx)
            continue
        sub = graph[idx][:, idx]
        ncomp, labels = csgraph.connected_components(sub, directed=False)
        if ncomp > 1:
            stack.extend(idx[labels == c] for c in range(ncomp))
            continue
        start = int(np.argmax(csgraph.shortest_path(sub, unweighted=True, indices=0)))
        level = csgraph.shortest_path(sub, unweighted=True, indices=start)
        mid = np.floor(np.median(level))
        sep = level == mid
        if sep.all() or not sep.any():
            order.append(idx)
            continue
        pending.append(idx[sep])
        stack.append(idx[level > mid])
        stack.append(idx[level < mid])
    # A separator must come after every vertex it separates; the halves of one split are
    # processed before the split's separator in this depth-first order only if separators are
    # appended at the very end, deepest first.
    return np.concatenate(order + pending[::-1])


def one_blas_thread(fn):
    """Run ``fn`` with BLAS limited to one thread (see the module note)."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        with threadpool_limits(limits=1):
            return fn(*args, **kwargs)
    return wrapper


def factor(matrix: sp.spmatrix, symmetric: bool = True, perm: np.ndarray | None = None):
    """Sparse LU of a square, symmetric (real or complex) matrix in nested-dissection order,
    without pivoting (symmetric mode); refactored with partial pivoting if a test solve's
    residual exceeds PIVOT_FREE_RESIDUAL. ``symmetric=False``: plain pivoting LU. ``perm``: a
    nested-dissection order to reuse (same sparsity pattern)."""
    a = sp.csc_matrix(matrix)
    if not symmetric:
        return spla.splu(a, permc_spec="MMD_ATA")
    perm = nested_dissection(a) if perm is None else perm
    ap = a[perm][:, perm].tocsc()
    lu = spla.splu(ap, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    b = np.ones(a.shape[0], dtype=ap.dtype)
    x = lu.solve(b)
    scale = spla.norm(ap, np.inf) * np.linalg.norm(x, np.inf) + np.linalg.norm(b, np.inf)
    if np.linalg.norm(ap @ x - b, np.inf) > PIVOT_FREE_RESIDUAL * scale:
        lu = spla.splu(ap, permc_spec="MMD_ATA")
    return _PermutedLU(lu, perm)


class _PermutedLU:
    """A SuperLU of P A P^T that solves A x = b."""

    def __init__(self, lu: spla.SuperLU, perm: np.ndarray):
        self._lu, self._perm = lu, perm
        self.shape = lu.shape

    def solve(self, b: np.ndarray) -> np.ndarray:
        y = self._lu.solve(np.asarray(b)[self._perm])
        x = np.empty_like(y)
        x[self._perm] = y
        return x


def restrict(matrix: sp.spmatrix, keep: np.ndarray) -> sp.csr_matrix:
    """Rows and columns ``keep`` (the free DOFs) of a sparse matrix."""
    m = sp.csr_matrix(matrix)
    return m[keep][:, keep].tocsr()


def mass_root(mass: sp.spmatrix) -> tuple[np.ndarray, sp.csr_matrix]:
    """Massive DOFs and a factor L with M_tt = L L^T (M_tt: M on the DOFs with mass).

    M must be block diagonal in small blocks (lumped nodes, rigid bodies); each connected block
    is Cholesky-factored densely.

    Returns:
      (idx (t,) massive DOF indices, L (t, t) sparse lower-triangular factor).
    """
    m = sp.csr_matrix(mass)
    idx = np.flatnonzero(m.diagonal() > 0)
    mtt = m[idx][:, idx].tocsr()
    ncomp, labels = csgraph.connected_components(mtt, directed=False)
    sizes = np.bincount(labels, minlength=ncomp)
    single = sizes[labels] == 1  # lumped DOFs: L = sqrt(m)
    rows = [np.flatnonzero(single)]
    cols = [rows[0]]
    vals = [np.sqrt(mtt.diagonal()[rows[0]])]
    for comp in np.flatnonzero(sizes > 1):  # rigid bodies: dense Cholesky of the block
        members = np.flatnonzero(labels == comp)
        low = np.linalg.cholesky(mtt[members][:, members].toarray())
        r, c = np.nonzero(low)
        rows.append(members[r])
        cols.append(members[c])
        vals.append(low[r, c])
    n = len(idx)
    low = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                        shape=(n, n))
    return idx, low


@one_blas_thread
def modes(stiffness: sp.spmatrix, mass: sp.spmatrix, count: int, shift_hz: float = -1.0
          ) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``count`` undamped modes by shift-invert Lanczos; M may be singular (massless DOFs).

    Massless DOFs carry no eigen-information: Lanczos runs on the standard symmetric operator
    T = L^T [(K - sigma M)^-1]_tt L on the massive DOFs only (M_tt = L L^T), whose eigenvalues
    are 1 / (lambda - sigma); a mode's massless components follow from
    phi = (K - sigma M)^-1 M phi / nu. (ARPACK's generalised mode with a singular M returns
    unconverged vectors beyond ~100 modes here; this form has no null space.)

    Args:
      stiffness: (n, n) K (N/m), symmetric positive semi-definite.
      mass: (n, n) M (kg), symmetric positive semi-definite; K - sigma M must be regular, which a
        negative shift guarantees for a free structure whose rigid motions carry mass.
      count: number of modes.
      shift_hz: sigma = sign(shift) (2 pi shift)^2.

    Returns:
      (frequencies (count,) Hz ascending, negative eigenvalues reported as -sqrt|lambda|;
       shapes (n, count), M-normalised).
    """
    sigma = _sigma(shift_hz)
    k, m = sp.csc_matrix(stiffness), sp.csc_matrix(mass)
    return _shift_invert_modes(k, m, count, sigma, factor(k - sigma * m))


def _sigma(shift_hz: float) -> float:
    return float(np.sign(shift_hz) * (2 * np.pi * shift_hz) ** 2)


def _shift_invert_modes(k, m, count, sigma, lu):
    """Core of :func:`modes` given the factorisation ``lu`` of K - sigma M."""
    n = k.shape[0]
    idx, low = mass_root(m)
    low_t = low.T.tocsr()

    def embed(y):
        full = np.zeros(n)
        full[idx] = y
        return full

    def apply(z):
        return low_t @ lu.solve(embed(low @ np.ravel(z)))[idx]

    t = len(idx)
    op = spla.LinearOperator((t, t), matvec=apply, dtype=float)
    nu, z = spla.eigsh(op, k=count, which="LA", ncv=min(t, max(2 * count + 1, count + 32)))
    order = np.argsort(-nu)
    nu, z = nu[order], z[:, order]
    lam = sigma + 1.0 / nu
    rhs = np.zeros((n, count))
    rhs[idx] = low @ z
    vec = lu.solve(rhs) / nu
    vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, m @ vec))
    freq = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    return freq, vec


@one_blas_thread
def static(stiffness: sp.spmatrix, load: np.ndarray) -> np.ndarray:
    """Static displacement K^-1 f (m, rad) of a supported structure; load (n,) or (n, m) in N."""
    return factor(stiffness).solve(np.asarray(load, float))


@one_blas_thread
def frf_direct(stiffness: sp.spmatrix, mass: sp.spmatrix, damping: sp.spmatrix,
               load: np.ndarray, outputs: sp.spmatrix, frequencies_hz: np.ndarray
               ) -> np.ndarray:
    """Acceleration FRF by one sparse LU of (K - w^2 M + i w C) per frequency.

    Args:
      stiffness, mass, damping: (n, n) K (N/m), M (kg), C (N s/m).
      load: (n,) force amplitude (N), real.
      outputs: (p, n) output map: accelerations are -w^2 outputs @ x.
      frequencies_hz: (f,) Hz.

    Returns:
      (f, p) complex accelerations (m/s^2 per unit load).
    """
    k, m, c = (sp.csc_matrix(a).astype(complex) for a in (stiffness, mass, damping))
    out = sp.csr_matrix(outputs)
    f = np.asarray(load, complex)
    result = np.empty((len(frequencies_hz), out.shape[0]), complex)
    perm = nested_dissection(k + m + c)
    for i, hz in enumerate(frequencies_hz):
        w = 2 * np.pi * hz
        x = factor(k - w**2 * m + 1j * w * c, perm=perm).solve(f)
        result[i] = -(w**2) * (out @ x)
    return result


@one_blas_thread
def ritz_basis(stiffness: sp.spmatrix, mass: sp.spmatrix, damping: sp.spmatrix,
               load: np.ndarray, cutoff_hz: float, first_count: int = 60,
               shift_hz: float = -1.0, couplings: tuple[sp.spmatrix, ...] = ()
               ) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal Ritz basis for FRFs below ~cutoff_hz / 2.5 of a non-proportionally damped model.

    Columns: every mode up to ``cutoff_hz`` (Phi), the load's static residual
    r = (K - sigma M)^-1 f (quasi-static response of the modes left out), and the damping
    residuals (K - sigma M)^-1 C [Phi, r]: the first-order response to the damping forces,
    which non-proportional damping (dashpots, bending-only plate damping) spreads onto the
    modes left out and onto the massless rotations. Measured on the cube (6 cells, 1-200 Hz):
    modes to 336 Hz alone leave 4e-4 of the peak; with the damping residuals 1.7e-5; to 560 Hz
    3.6e-6.

    Args:
      stiffness, mass, damping: (n, n) K, M, C. load: (n,) f, or (n, m) several loads (real;
        a complex load's real and imaginary parts). cutoff_hz: highest mode kept (Hz).
        first_count: modes tried first (grown by 1.5x until the cutoff is passed).
      couplings: further velocity couplings treated like the damping (e.g. gyroscopic
        matrices): their residuals (K - sigma M)^-1 G [Phi, r] join the basis.

    Returns:
      (basis (n, r) orthonormal, mode frequencies kept (Hz)).
    """
    sigma = _sigma(shift_hz)
    k, m, c = sp.csc_matrix(stiffness), sp.csc_matrix(mass), sp.csr_matrix(damping)
    lu = factor(k - sigma * m)
    most = len(mass_root(m)[0]) - 2
    count = min(first_count, most)
    while True:
        freq, phi = _shift_invert_modes(k, m, count, sigma, lu)
        if freq[-1] >= cutoff_hz or count >= most:
            break
        # mode counts grow about linearly with frequency (plates): aim 20 % past the cutoff
        count = min(max(int(1.2 * count * cutoff_hz / max(freq[-1], 1e-9)), count + 10), most)
    keep = freq <= cutoff_hz
    phi, freq = phi[:, keep], freq[keep]
    r = lu.solve(np.asarray(load, float))
    primary = np.column_stack([phi, r])
    residuals = [lu.solve(np.asarray(g @ primary)) for g in (c, *couplings)]
    q, _ = np.linalg.qr(np.column_stack([primary, *residuals]))
    return q, freq


@one_blas_thread
def frf_reduced(stiffness: sp.spmatrix, mass: sp.spmatrix, damping: sp.spmatrix,
                load: np.ndarray, outputs: sp.spmatrix, frequencies_hz: np.ndarray,
                basis: np.ndarray) -> np.ndarray:
    """Acceleration FRF of the Galerkin projection on ``basis`` (damping coupling kept in full).

    Same arguments and return as :func:`frf_direct`, plus basis (n, r) from :func:`ritz_basis`.
    """
    v = basis
    kr, mr, cr = (v.T @ (a @ v) for a in (stiffness, mass, damping))
    fr = v.T @ np.asarray(load, float)
    outr = sp.csr_matrix(outputs) @ v
    result = np.empty((len(frequencies_hz), outr.shape[0]), complex)
    for i, hz in enumerate(frequencies_hz):
        w = 2 * np.pi * hz
        y = scipy.linalg.solve(kr - w**2 * mr + 1j * w * cr, fr.astype(complex),
                               assume_a="sym")
        result[i] = -(w**2) * (outr @ y)
    return result
