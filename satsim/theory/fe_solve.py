"""Sparse solvers of linear structural models: modes, static response, direct and reduced FRFs."""

from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse import csgraph

#: Largest relative residual |A x - b| / |b| accepted from a factorisation without pivoting
#: (symmetric mode); above it the matrix is refactored with partial pivoting.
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


def factor(matrix: sp.spmatrix, symmetric: bool = True):
    """Sparse LU of a square, symmetric (real or complex) matrix in nested-dissection order,
    without pivoting (symmetric mode); refactored with partial pivoting if a test solve's
    residual exceeds PIVOT_FREE_RESIDUAL. ``symmetric=False``: plain pivoting LU."""
    a = sp.csc_matrix(matrix)
    if not symmetric:
        return spla.splu(a, permc_spec="MMD_ATA")
    perm = nested_dissection(a)
    ap = a[perm][:, perm].tocsc()
    lu = spla.splu(ap, permc_spec="NATURAL", diag_pivot_thresh=0.0,
                   options={"SymmetricMode": True})
    b = np.ones(a.shape[0], dtype=ap.dtype)
    if np.linalg.norm(ap @ lu.solve(b) - b) > PIVOT_FREE_RESIDUAL * np.linalg.norm(b):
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


def modes(stiffness: sp.spmatrix, mass: sp.spmatrix, count: int, shift_hz: float = -1.0
          ) -> tuple[np.ndarray, np.ndarray]:
    """Lowest ``count`` undamped modes by shift-invert Lanczos (M may be singular: massless DOFs).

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
    sigma = np.sign(shift_hz) * (2 * np.pi * shift_hz) ** 2
    k = sp.csc_matrix(stiffness)
    m = sp.csc_matrix(mass)
    lu = factor(k - sigma * m)
    op = spla.LinearOperator(k.shape, matvec=lu.solve, dtype=float)
    lam, vec = spla.eigsh(k, k=count, M=m, sigma=sigma, which="LM", OPinv=op,
                          ncv=min(k.shape[0], max(2 * count + 1, count + 32)))
    order = np.argsort(lam)
    lam, vec = lam[order], vec[:, order]
    vec = vec / np.sqrt(np.einsum("ij,ij->j", vec, m @ vec))
    freq = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    return freq, vec


def static(stiffness: sp.spmatrix, load: np.ndarray) -> np.ndarray:
    """Static displacement K^-1 f (m, rad) of a supported structure; load (n,) or (n, m) in N."""
    return factor(stiffness).solve(np.asarray(load, float))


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
    for i, hz in enumerate(frequencies_hz):
        w = 2 * np.pi * hz
        x = factor(k - w**2 * m + 1j * w * c).solve(f)
        result[i] = -(w**2) * (out @ x)
    return result


def ritz_basis(stiffness: sp.spmatrix, mass: sp.spmatrix, load: np.ndarray, count: int,
               shift_hz: float = -1.0) -> np.ndarray:
    """(n, count + 1) basis: ``count`` lowest modes plus the static residual of the load.

    The residual (K - sigma M)^-1 f, M-orthogonalised against the modes, carries the quasi-static
    response of the modes left out (mode-acceleration / static correction).
    """
    _, phi = modes(stiffness, mass, count, shift_hz)
    sigma = np.sign(shift_hz) * (2 * np.pi * shift_hz) ** 2
    k, m = sp.csc_matrix(stiffness), sp.csc_matrix(mass)
    r = factor(k - sigma * m).solve(np.asarray(load, float))
    r = r - phi @ (phi.T @ (m @ r))
    q, _ = np.linalg.qr(np.column_stack([phi, r / np.linalg.norm(r)]))
    return q


def frf_reduced(stiffness: sp.spmatrix, mass: sp.spmatrix, damping: sp.spmatrix,
                load: np.ndarray, outputs: sp.spmatrix, frequencies_hz: np.ndarray,
                basis: np.ndarray) -> np.ndarray:
    """Acceleration FRF of the Galerkin projection on ``basis`` (damping coupling kept in full).

    Same arguments and return as :func:`frf_direct`, plus basis (n, r).
    """
    v = basis
    kr, mr, cr = (v.T @ (a @ v) for a in (stiffness, mass, damping))
    fr = v.T @ np.asarray(load, float)
    outr = sp.csr_matrix(outputs) @ v
    result = np.empty((len(frequencies_hz), outr.shape[0]), complex)
    for i, hz in enumerate(frequencies_hz):
        w = 2 * np.pi * hz
        y = scipy.linalg.solve(kr - w**2 * mr + 1j * w * cr, fr.astype(complex))
        result[i] = -(w**2) * (outr @ y)
    return result
