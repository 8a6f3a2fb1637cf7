"""Shear-deformable (Mindlin) rectangular plate by MITC4 finite elements: an independent
reference for sandwich plates with a soft core (issue 27).

No satsim.modelgen import: the plate's properties come in as numbers (bending matrix D,
transverse shear stiffnesses S_x, S_z, mass and rotary inertia per area).

Kinematics: deflection w and the section rotations phi_x, phi_z (the slopes the faces' normal
takes), transverse shear strains gamma_x = dw/dx - phi_x, gamma_z = dw/dz - phi_z, curvatures
kappa = (d phi_x/dx, d phi_z/dz, d phi_x/dz + d phi_z/dx). Energy
1/2 int kappa^T D kappa + S_x gamma_x^2 + S_z gamma_z^2 dA; kinetic energy
1/2 int rho_h w'^2 + I (phi_x'^2 + phi_z'^2) dA. S -> infinity is the Kirchhoff plate.

Elements: bilinear quadrilaterals on a regular a x b grid, bending by 2 x 2 Gauss points,
transverse shear by MITC4's assumed strains (Bathe and Dvorkin: gamma_x sampled at the
midpoints of the element's x-edges and interpolated linearly in z, gamma_z likewise), which
is free of shear locking; lumped masses (rotations massless where I = 0). Converges at order 2 in the element size.

Boundaries, per edge:
- "ss_hard": w = 0 and the rotation about the edge's normal held (phi_t = 0): the classic
  Navier simple support, which the exact SS series solves;
- "ss_soft": w = 0 only (the rotations free): the softer simple support of a plate resting on
  a knife edge;
- "clamped": w = phi_x = phi_z = 0;
- "free": nothing held.
Point springs (plate-normal stiffness at points) model the paper's elastic edge springs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from satsim.theory import fe_solve

EDGE_KINDS = ("ss_hard", "ss_soft", "clamped", "free")
#: Gauss points and weights on [0, 1].
_G = (0.5 - 0.5 / np.sqrt(3.0), 0.5 + 0.5 / np.sqrt(3.0))


@dataclass(frozen=True)
class MindlinPlate:
    """Plate properties (SI): D (3 x 3 bending matrix, N m), S_x, S_z (N/m), rho_h (kg/m^2),
    rotary inertia per area I (kg)."""

    a: float
    b: float
    D: np.ndarray
    shear_x: float
    shear_z: float
    rho_h: float
    rotary: float = 0.0


def isotropic_d(bending: float, nu: float) -> np.ndarray:
    """D matrix of an isotropic plate of bending stiffness ``bending`` and Poisson ratio ``nu``."""
    return bending * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1 - nu)]])


def _bilinear(xi: float, eta: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shape functions of nodes (0,0), (1,0), (1,1), (0,1) and their xi, eta derivatives."""
    n = np.array([(1 - xi) * (1 - eta), xi * (1 - eta), xi * eta, (1 - xi) * eta])
    dxi = np.array([-(1 - eta), 1 - eta, eta, -eta])
    deta = np.array([-(1 - xi), -xi, xi, 1 - xi])
    return n, dxi, deta


def element_matrices(p: MindlinPlate, hx: float, hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(12 x 12 stiffness, 12 x 12 lumped mass) of one hx x hz element; DOFs per node (w,
    phi_x, phi_z), nodes counter-clockwise from (0, 0)."""
    K = np.zeros((12, 12))
    M = np.zeros((12, 12))
    W, PX, PZ = 0, 1, 2
    area = hx * hz
    for xi in _G:
        for eta in _G:
            _, dxi, deta = _bilinear(xi, eta)
            dx, dz = dxi / hx, deta / hz
            B = np.zeros((3, 12))
            B[0, PX::3] = dx
            B[1, PZ::3] = dz
            B[2, PX::3] = dz
            B[2, PZ::3] = dx
            K += 0.25 * area * B.T @ p.D @ B
    # Lumped masses: a quarter of the element's mass and rotary inertia on each node.
    M[np.diag_indices(12)] = 0.25 * area * np.tile([p.rho_h, p.rotary, p.rotary], 4)
    # MITC4 shear: gamma_x at the x-edge midpoints (z = 0: nodes 0-1, z = hz: nodes 3-2),
    # linear in z between them; int ((1-t) g0 + t g1)^2 dt = (g0^2 + g0 g1 + g1^2) / 3.
    def gamma(i: int, j: int, h: float, rot: int) -> np.ndarray:
        g = np.zeros(12)
        g[3 * j + W] += 1.0 / h
        g[3 * i + W] -= 1.0 / h
        g[3 * i + rot] -= 0.5
        g[3 * j + rot] -= 0.5
        return g

    for g0, g1, s in ((gamma(0, 1, hx, PX), gamma(3, 2, hx, PX), p.shear_x),
                      (gamma(0, 3, hz, PZ), gamma(1, 2, hz, PZ), p.shear_z)):
        K += s * area / 3.0 * (np.outer(g0, g0) + 0.5 * (np.outer(g0, g1) + np.outer(g1, g0))
                               + np.outer(g1, g1))
    return K, M


@dataclass(frozen=True)
class MindlinSystem:
    """Assembled K, M over the kept DOFs; ``nodes`` (n x 2) positions, ``keep`` the kept
    global DOF indices (node * 3 + component)."""

    K: sp.csr_matrix
    M: sp.csr_matrix
    nodes: np.ndarray
    keep: np.ndarray


def assemble(p: MindlinPlate, nx: int, nz: int, edges: tuple[str, str, str, str],
             springs: list[tuple[float, float, float]] = ()) -> MindlinSystem:
    """K, M of the plate on an nx x nz grid.

    ``edges``: the kinds (EDGE_KINDS) of the edges x = 0, x = a, z = 0, z = b.
    ``springs``: (x, z, k) plate-normal point springs (N/m), each shared by the nodes of the
    element edge holding it with linear weights (points on the boundary).
    """
    for e in edges:
        if e not in EDGE_KINDS:
            raise ValueError(f"edge kind {e!r}: allowed are {', '.join(EDGE_KINDS)}")
    hx, hz = p.a / nx, p.b / nz
    ke, me = element_matrices(p, hx, hz)
    node = np.arange((nx + 1) * (nz + 1)).reshape(nz + 1, nx + 1)  # node[j, i] at (i hx, j hz)
    rows, cols, kv, mv = [], [], [], []
    for j in range(nz):
        for i in range(nx):
            ids = [node[j, i], node[j, i + 1], node[j + 1, i + 1], node[j + 1, i]]
            dofs = np.array([3 * n + c for n in ids for c in range(3)])
            r, c = np.meshgrid(dofs, dofs, indexing="ij")
            rows.append(r.ravel())
            cols.append(c.ravel())
            kv.append(ke.ravel())
            mv.append(me.ravel())
    ndof = 3 * node.size
    r, c = np.concatenate(rows), np.concatenate(cols)
    K = sp.csr_matrix((np.concatenate(kv), (r, c)), shape=(ndof, ndof))
    M = sp.csr_matrix((np.concatenate(mv), (r, c)), shape=(ndof, ndof))
    if springs:
        K = K + _springs(springs, node, hx, hz, ndof)
    held = set()
    sides = (node[:, 0], node[:, -1], node[0, :], node[-1, :])
    # tangential rotation of an x = const edge is phi_z; of a z = const edge phi_x
    tangential = (2, 2, 1, 1)
    for kind, ids, t in zip(edges, sides, tangential):
        for n in ids:
            if kind in ("ss_hard", "ss_soft", "clamped"):
                held.add(3 * int(n))
            if kind == "ss_hard":
                held.add(3 * int(n) + t)
            if kind == "clamped":
                held.update((3 * int(n) + 1, 3 * int(n) + 2))
    keep = np.array(sorted(set(range(ndof)) - held))
    x, z = np.meshgrid(np.arange(nx + 1) * hx, np.arange(nz + 1) * hz)
    return MindlinSystem(K=fe_solve.restrict(K, keep), M=fe_solve.restrict(M, keep),
                         nodes=np.column_stack([x.ravel(), z.ravel()]), keep=keep)


def _springs(springs, node: np.ndarray, hx: float, hz: float, ndof: int) -> sp.csr_matrix:
    nz1, nx1 = node.shape
    out = sp.lil_matrix((ndof, ndof))
    for x, z, k in springs:
        fi, fj = x / hx, z / hz
        i0, j0 = min(int(np.floor(fi)), nx1 - 2), min(int(np.floor(fj)), nz1 - 2)
        s, t = fi - i0, fj - j0
        weights = {node[j0, i0]: (1 - s) * (1 - t), node[j0, i0 + 1]: s * (1 - t),
                   node[j0 + 1, i0 + 1]: s * t, node[j0 + 1, i0]: (1 - s) * t}
        dofs = [3 * int(n) for n, w in weights.items() if w > 0]
        w = np.array([weights[n] for n in weights if weights[n] > 0])
        for a_, wa in zip(dofs, w):
            for b_, wb in zip(dofs, w):
                out[a_, b_] += k * wa * wb
    return out.tocsr()


def frequencies(p: MindlinPlate, nx: int, nz: int, edges: tuple[str, str, str, str],
                count: int = 6, springs=(), skip_below_hz: float | None = None) -> np.ndarray:
    """The lowest ``count`` natural frequencies (Hz), those below ``skip_below_hz`` (rigid-body
    modes of a free plate) left out."""
    extra = 4 if skip_below_hz is not None else 0
    system = assemble(p, nx, nz, edges, springs)
    f = fe_solve.modes(system.K, system.M, count + extra)[0]
    if skip_below_hz is not None:
        f = f[f >= skip_below_hz]
    return f[:count]


def converged_frequencies(p: MindlinPlate, edges, meshes=(24, 32, 48), count: int = 6,
                          springs=(), skip_below_hz: float | None = None) -> np.ndarray:
    """Richardson value (order 2 assumed, checked in the tests) of the two finest of ``meshes``
    elements across the longer side, the other side scaled to near-square elements. The mesh
    size is the element's geometric mean side sqrt(a b / (n_x n_z)), so a rounded count on the
    shorter side enters the extrapolation as it is."""
    vals = []
    hs = []
    for n in meshes:
        nx = n if p.a >= p.b else max(2, round(n * p.a / p.b))
        nz = n if p.b >= p.a else max(2, round(n * p.b / p.a))
        vals.append(frequencies(p, nx, nz, edges, count, springs, skip_below_hz))
        hs.append(float(np.sqrt(p.a * p.b / (nx * nz))))
    f1, f2 = vals[-2], vals[-1]
    r = (hs[-2] / hs[-1]) ** 2
    return f2 + (f2 - f1) / (r - 1)
