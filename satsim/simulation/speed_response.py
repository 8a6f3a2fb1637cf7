"""Steady-state response to wheel disturbances at many wheel speeds (a speed map's solve).

The model linearised about wheels spinning at speeds Omega_g (one speed per *speed group* of
wheels that share a speed range) is affine in those speeds: the spin enters through Coriolis
terms, quadratic in qvel, whose velocity Jacobian (the gyroscopic matrix) is linear in the
spin, and for axisymmetric rotors the rest does not depend on it
(``simulation.spinning.SpinningLinearization`` is the one-group case). So

    K(Omega) = K0 + sum_g Omega_g dK_g,  C(Omega) likewise,  S(Omega) (sensor maps) likewise,

with the increments from one linearisation per group (its wheels at ``speed_ref``, the others
at rest), and ``linearity_error`` the largest relative difference, with every group at
speed_ref / 2, between that sum and a direct linearisation.

A disturbance column is a load phasor per (rad/s)^2 on the plant's inputs (a wheel's loads
are C Omega^2 at order h: ``excitation.imbalance``), of one wheel (its group) and order h: at
speed point k it drives the model at w = h Omega_{g,k} with Omega_{g,k}^2 times the column.
Every column of one (group, order) at one speed point shares one sparse factorisation of
K(Omega_k) - w^2 M + i w C(Omega_k).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from satsim import numerical
from satsim.simulation import krylov, spinning
from satsim.simulation.linear import lanczos_start
from satsim.simulation.plant import Plant
from satsim.simulation.threads import single_threaded

_MATRICES = ("K", "C")
_SENSOR_MAPS = ("Sq", "Sv", "Sa")


@dataclass(frozen=True)
class SpeedModel:
    """The linear model as an affine function of the speed groups' speeds (rad/s).

    Attributes:
      K0, M, C0: (nv x nv) sparse, at rest.
      dK, dC: per group, (nv x nv) sparse increment per rad/s of that group's speed.
      B: (nv x n_inputs) generalised force per unit input.
      S0: (Sq, Sv, Sa) at rest; dS: per group, their increments per rad/s.
      W0, W1, Wu: output maps (as ``linear.LinearModel``).
      groups: the wheel indices (model order) of each speed group.
      speed_ref: the speed (rad/s) the increments were differenced over.
      linearity_error: see the module docstring.
    """

    K0: scipy.sparse.csc_matrix
    M: scipy.sparse.csc_matrix
    C0: scipy.sparse.csc_matrix
    dK: tuple[scipy.sparse.csc_matrix, ...]
    dC: tuple[scipy.sparse.csc_matrix, ...]
    B: np.ndarray
    S0: tuple[np.ndarray, np.ndarray, np.ndarray]
    dS: tuple[tuple[np.ndarray, np.ndarray, np.ndarray], ...]
    W0: np.ndarray
    W1: np.ndarray
    Wu: np.ndarray
    groups: tuple[tuple[int, ...], ...]
    speed_ref: float
    linearity_error: float

    def matrices(self, speeds: np.ndarray) -> tuple:
        """(K, C) sparse at the groups' ``speeds`` (rad/s)."""
        K, C = self.K0, self.C0
        for s, dK, dC in zip(speeds, self.dK, self.dC):
            K, C = K + s * dK, C + s * dC
        return K.tocsc(), C.tocsc()

    def sensor_maps(self, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return tuple(self.S0[i] + sum(s * d[i] for s, d in zip(speeds, self.dS))
                     for i in range(3))


def _sparse(lin, name: str) -> scipy.sparse.csc_matrix:
    k, _, c = lin.sparse
    return {"K": k, "C": c}[name]


@numerical.stage("speed-map model")
def speed_model(plant: Plant, groups: tuple[tuple[int, ...], ...], speed_ref: float,
                *, n_wheels: int) -> SpeedModel:
    """Linearise at rest, once per group (its wheels at ``speed_ref`` rad/s, > 0), and once
    with every wheel at speed_ref / 2 (the linearity check)."""
    if speed_ref <= 0:
        raise ValueError(f"speed_ref must be > 0, got {speed_ref:g}")
    rest = spinning.linearize_spinning(plant, 0.0)
    _, M, _ = rest.sparse
    spun = []
    for g in groups:
        speeds = np.zeros(n_wheels)
        speeds[list(g)] = speed_ref
        spun.append(spinning.linearize_spinning(plant, speeds))
    dK, dC, dS = [], [], []
    for lin in spun:
        dK.append(((_sparse(lin, "K") - _sparse(rest, "K")) / speed_ref).tocsc())
        dC.append(((_sparse(lin, "C") - _sparse(rest, "C")) / speed_ref).tocsc())
        dS.append(tuple((getattr(lin, f) - getattr(rest, f)) / speed_ref for f in _SENSOR_MAPS))
    for A in (*dK, *dC):
        A.eliminate_zeros()
    model = SpeedModel(K0=_sparse(rest, "K"), M=M.tocsc(), C0=_sparse(rest, "C"),
                       dK=tuple(dK), dC=tuple(dC), B=rest.B,
                       S0=tuple(getattr(rest, f) for f in _SENSOR_MAPS), dS=tuple(dS),
                       W0=rest.W0, W1=rest.W1, Wu=rest.Wu, groups=tuple(groups),
                       speed_ref=float(speed_ref), linearity_error=0.0)
    mid = spinning.linearize_spinning(plant, 0.5 * speed_ref)
    half = np.full(len(groups), 0.5 * speed_ref)
    K, C = model.matrices(half)
    err = 0.0
    for name, got in (("K", K), ("C", C)):
        want = _sparse(mid, name)
        scale = max(abs(want).max(), 1e-300)
        err = max(err, float(abs(got - want).max() / scale))
    for want, got in zip((getattr(mid, f) for f in _SENSOR_MAPS), model.sensor_maps(half)):
        scale = max(float(np.max(np.abs(want), initial=0.0)), 1e-300)
        err = max(err, float(np.max(np.abs(got - want), initial=0.0) / scale))
    return dataclasses.replace(model, linearity_error=err)


@dataclass(frozen=True)
class Column:
    """One disturbance: ``load`` (n_inputs,) complex phasor per (rad/s)^2 of the speed of
    group ``group``, at ``order`` times that speed."""

    load: np.ndarray
    group: int
    order: float


#: Column indices per (group, order).
_Families = dict[tuple[int, float], list[int]]


def _families(columns: list[Column]) -> _Families:
    """Columns sharing a group and an order (one frequency per speed point), in order."""
    families: _Families = {}
    for j, c in enumerate(columns):
        families.setdefault((c.group, float(c.order)), []).append(j)
    return families


def _outputs(model: SpeedModel, speeds: np.ndarray, w: float, X: np.ndarray,
             u: np.ndarray) -> np.ndarray:
    """(n_cols x n_outputs) outputs of states X (nv x n_cols) driven by inputs u."""
    Sq, Sv, Sa = model.sensor_maps(speeds)
    s = (Sq + 1j * w * Sv - w**2 * Sa) @ X
    return ((model.W0 + 1j * w * model.W1) @ s + model.Wu @ u).T


def _direct(model: SpeedModel, speeds: np.ndarray, w: float, u: np.ndarray) -> np.ndarray:
    """States (nv x n_cols) at one speed point by one sparse factorisation."""
    K, C = model.matrices(speeds)
    return krylov.factorise(K, model.M, C, w).solve(model.B @ u)


#: Relative residual ||Z x - b|| / ||b|| at which a reduced solution is accepted. Kept at
#: 1e-4 when the FRF's projection went to 1e-6 (``krylov.RTOL``): the speed maps' figures
#: were measured so and were not re-measured at 1e-6; a line's error relative to the map's
#: peak is about this residual.
RTOL = 1e-4
#: The reduced basis starts from every mode at rest below this factor times the highest
#: drive frequency of the map (plus each disturbance column's quasi-static shape).
MODE_CUT_FACTOR = 2.0
#: At most this many exact solves are added to the basis before the rest are solved directly.
MAX_ADDED_SOLVES = 48
#: Below this many DOFs every speed point is solved directly (cheaper than any reduction).
DIRECT_MAX_NV = 600


def _rest_modes(model: SpeedModel, f_cut_hz: float) -> np.ndarray:
    """(nv x n) mass-normalised modes at rest up to ``f_cut_hz`` (shift-invert Lanczos near
    zero, more modes asked until the last one is above the cut)."""
    K = (0.5 * (model.K0 + model.K0.T)).tocsc()
    M = (0.5 * (model.M + model.M.T)).tocsc()
    nv = K.shape[0]
    k = min(60, nv - 2)
    while True:
        lam, phi = scipy.sparse.linalg.eigsh(K, k=k, M=M, sigma=-(2 * np.pi * 0.1) ** 2,
                                             which="LM", v0=lanczos_start(nv))
        f = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
        if f.max() >= f_cut_hz or k >= nv - 2:
            return phi[:, f <= f_cut_hz]
        k = min(2 * k, nv - 2)


#: Rows of the random sketch that estimates residual norms between basis extensions
#: (Johnson-Lindenstrauss: ||Psi r|| / ||r|| within a few % for 48 rows x 12 columns); the
#: final check of every point is exact.
SKETCH_ROWS = 48


@dataclass
class _Reduced:
    """The basis V, the model's matrices times V (dK V and dC V on their non-zero rows),
    their projections, and (``sketch``) the same times a fixed random sketch Psi."""

    model: SpeedModel
    V: np.ndarray
    sketch: np.ndarray | None = None

    def __post_init__(self) -> None:
        m, V, P = self.model, self.V, self.sketch
        full = [A @ V for A in (m.K0, m.M, m.C0)]
        self.Kr, self.Mr, self.Cr = (V.T @ A for A in full)
        self.KV, self.MV, self.CV = full if P is None else (P @ A for A in full)
        self.dK = [self._rows(A) for A in m.dK]
        self.dC = [self._rows(A) for A in m.dC]

    def _rows(self, A) -> tuple[np.ndarray, np.ndarray]:
        """(rows of A V, V^T A V) of a sparse increment: its non-zero rows (all rows of the
        sketch, which mixes them)."""
        coo = A.tocoo()
        rows = np.unique(coo.row)
        AV = (A @ self.V)[rows]
        Ar = self.V[rows].T @ AV
        return (AV if self.sketch is None else self.sketch[:, rows] @ AV, rows, Ar)

    def project(self, b: np.ndarray) -> np.ndarray:
        return b if self.sketch is None else self.sketch @ b

    def solve(self, speeds: np.ndarray, w: np.ndarray, b: np.ndarray) -> np.ndarray:
        """q (n_k x r x n_cols) at speed points ``speeds`` (n_k x n_groups), frequencies w
        (n_k,), right-hand sides b (nv x n_cols)."""
        br = (self.V.T @ b).astype(complex)
        q = np.empty((len(w), self.V.shape[1], b.shape[1]), dtype=complex)
        for k in range(len(w)):
            Z = self.Kr - w[k] ** 2 * self.Mr + 1j * w[k] * self.Cr
            for g, ((_, _, dKr), (_, _, dCr)) in enumerate(zip(self.dK, self.dC)):
                Z = Z + speeds[k, g] * (dKr + 1j * w[k] * dCr)
            q[k] = np.linalg.solve(Z, br)
        return q

    def residuals(self, speeds: np.ndarray, w: np.ndarray, b: np.ndarray,
                  q: np.ndarray) -> np.ndarray:
        """||Z V q - b||_F / ||b||_F per speed point (of Psi (Z V q - b) with a sketch)."""
        b = self.project(b)
        R = (krylov.apply_basis(self.KV, q) - (w**2)[:, None, None] * krylov.apply_basis(self.MV, q)
             + 1j * w[:, None, None] * krylov.apply_basis(self.CV, q) - b[None])
        full = self.sketch is None
        for g, ((dKV, rk, _), (dCV, rc, _)) in enumerate(zip(self.dK, self.dC)):
            tk = speeds[:, g, None, None] * krylov.apply_basis(dKV, q)
            tc = (1j * w * speeds[:, g])[:, None, None] * krylov.apply_basis(dCV, q)
            if full:
                R[:, rk] += tk
                R[:, rc] += tc
            else:
                R += tk + tc
        return np.linalg.norm(R, axis=(1, 2)) / np.linalg.norm(b)


@dataclass(frozen=True)
class Responses:
    """values: (n_speeds x n_columns x n_outputs) complex output amplitudes
    y = Im(Y e^{i w t}); how they were solved, and (reduced) the basis size, the exact solves
    it holds and the largest relative residual of any point."""

    values: np.ndarray
    method: str
    basis_size: int = 0
    exact_solves: int = 0
    max_residual: float = 0.0
    #: The reduced basis (n x basis_size), to start a later call at more speeds from.
    basis: np.ndarray | None = None


@numerical.stage("speed-map solve")
@single_threaded
def speed_responses(model: SpeedModel, speeds: np.ndarray, columns: list[Column], *,
                    rtol: float = RTOL, direct: bool | None = None,
                    progress: Callable[[int], None] | None = None,
                    basis: np.ndarray | None = None) -> Responses:
    """The responses to every column at every speed point (see Responses).

    Large models are solved in a reduced basis: the modes at rest below MODE_CUT_FACTOR
    times the highest drive frequency and every column's quasi-static shape, extended by
    exact solves where the true residual ||Z V q - b|| / ||b|| of a speed point is largest,
    until it is below ``rtol`` at every point (each answer carries its own check, as the
    frequency-domain FRF's Krylov projection). Small models, or ``direct``: one sparse
    factorisation per speed point and (group, order).

    Args:
      speeds: (n_speeds x n_groups) each group's speed (rad/s) at every speed point.
      columns: the disturbances (see Column).
      progress: hears 1 per speed point.
      basis: a reduced basis of an earlier call on this model (``Responses.basis``) to start
        from instead of the modes at rest and quasi-static shapes; every point's residual is
        checked and the basis extended as always.
    """
    speeds = np.asarray(speeds, dtype=float)
    U = np.column_stack([c.load for c in columns]).astype(complex)
    families = _families(columns)
    direct = model.K0.shape[0] <= DIRECT_MAX_NV if direct is None else direct
    if direct:
        return Responses(_direct_responses(model, speeds, U, families, progress),
                         "one sparse factorisation per speed point and (group, order)")
    b_all = model.B @ U
    V = basis if basis is not None else _start_basis(model, speeds, families, b_all)
    solved = _converge(model, speeds, U, families, b_all, V, rtol)
    if solved is None:
        return speed_responses(model, speeds, columns, direct=True, progress=progress)
    V, q_all, exact_solves, top = solved
    out = _reduced_responses(model, speeds, U, families, V, q_all)
    if progress:
        progress(speeds.shape[0])
    return Responses(out, "reduced basis: modes at rest, quasi-static shapes, exact solves; "
                          f"every point's residual <= {rtol:g}", V.shape[1], exact_solves, top, V)


def _direct_responses(model: SpeedModel, speeds: np.ndarray, U: np.ndarray, families: _Families,
                      progress: Callable[[int], None] | None) -> np.ndarray:
    """Responses (n_speeds x n_columns x n_outputs) by one sparse factorisation per speed
    point and (group, order)."""
    n_k = speeds.shape[0]
    out = np.zeros((n_k, U.shape[1], model.W0.shape[0]), dtype=complex)
    for k in range(n_k):
        for (g, h), cols in families.items():
            w = h * speeds[k, g]
            u = U[:, cols] * speeds[k, g] ** 2
            out[k, cols] = _outputs(model, speeds[k], w, _direct(model, speeds[k], w, u), u)
        if progress:
            progress(1)
    return out


def _start_basis(model: SpeedModel, speeds: np.ndarray, families: _Families,
                 b_all: np.ndarray) -> np.ndarray:
    """The first reduced basis: modes at rest below MODE_CUT_FACTOR times the highest drive
    frequency and every column's quasi-static shape."""
    f_top = max(h * speeds[:, g].max() for g, h in families) / (2 * np.pi)
    lu = scipy.sparse.linalg.splu((model.K0 + (2 * np.pi * 0.1) ** 2 * model.M).tocsc())
    static = lu.solve(b_all.real) + 1j * lu.solve(b_all.imag)
    return krylov.extend_basis(np.zeros((b_all.shape[0], 0)),
                               np.hstack([_rest_modes(model, MODE_CUT_FACTOR * f_top),
                                          static.real, static.imag]))


def _converge(model: SpeedModel, speeds: np.ndarray, U: np.ndarray, families: _Families,
              b_all: np.ndarray, V: np.ndarray, rtol: float
              ) -> tuple[np.ndarray, dict, int, float] | None:
    """Extend V by exact solves until every point's residual is below ``rtol``: (V, reduced
    solutions per family, exact solves added, largest residual), or None after
    MAX_ADDED_SOLVES."""
    n_k = speeds.shape[0]
    exact: set[tuple[tuple[int, float], int]] = set()
    psi = np.random.default_rng(0).standard_normal((SKETCH_ROWS, V.shape[0])) / np.sqrt(SKETCH_ROWS)
    final = False  # the pass that checks every point exactly
    open_: dict[tuple[int, float], np.ndarray] = {}
    while True:
        red = _Reduced(model, V, None if final else psi)
        q_all, worst, top = {}, [], 0.0
        for fam, cols in families.items():
            g, h = fam
            # Between extensions only what was open is re-solved; a first or final pass
            # solves every point.
            sel = (np.arange(n_k) if final or fam not in open_
                   else np.flatnonzero(open_[fam]))
            b = b_all[:, cols]
            w = h * speeds[sel, g]
            q = red.solve(speeds[sel], w, b)
            res = np.zeros(n_k)
            res[sel] = red.residuals(speeds[sel], w, b, q)
            q_all[fam] = q
            top = max(top, float(res.max(initial=0.0)))
            done = np.array([(fam, k) in exact for k in range(n_k)])
            # a sketched estimate must clear half the tolerance
            open_[fam] = (res > (rtol if final else 0.5 * rtol)) & ~done
            worst += [(res[k], fam, k) for k in
                      krylov._next_shifts(np.where(open_[fam], res, 0.0), rtol, set())]
        if not worst:
            if final:
                return V, q_all, len(exact), top
            final = True
            continue
        final = False
        if len(exact) >= MAX_ADDED_SOLVES:
            return None
        new = []
        for _, fam, k in sorted(worst, reverse=True)[:4]:
            g, h = fam
            new.append(_direct(model, speeds[k], h * speeds[k, g], U[:, families[fam]]))
            exact.add((fam, k))
        X = np.hstack(new)
        V = krylov.extend_basis(V, np.hstack([X.real, X.imag]))


def _reduced_responses(model: SpeedModel, speeds: np.ndarray, U: np.ndarray,
                       families: _Families, V: np.ndarray, q_all: dict) -> np.ndarray:
    """Responses (n_speeds x n_columns x n_outputs) of the reduced solutions q_all in V."""
    n_k = speeds.shape[0]
    out = np.zeros((n_k, U.shape[1], model.W0.shape[0]), dtype=complex)
    SV = [(A @ V) for A in model.S0]
    dSV = [[A @ V for A in d] for d in model.dS]
    for fam, cols in families.items():
        g, h = fam
        q = q_all[fam]
        for k in range(n_k):
            w = h * speeds[k, g]
            scale = speeds[k, g] ** 2
            Sq, Sv, Sa = (SV[i] + sum(speeds[k, j] * dSV[j][i] for j in range(len(dSV)))
                          for i in range(3))
            s_k = (Sq + 1j * w * Sv - w**2 * Sa) @ (q[k] * scale)
            out[k, cols] = ((model.W0 + 1j * w * model.W1) @ s_k
                            + model.Wu @ (U[:, cols] * scale)).T
    return out
