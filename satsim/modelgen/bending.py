"""Rotation-free Kirchhoff bending of flat-faced triangle meshes, as sums of rank-one forms.

Pure numpy. MuJoCo's flex bending got the twisting (Gaussian-curvature) term of a Kirchhoff
plate wrong up to 4.1 (it acted as nu = -1/3 whatever ``poisson`` says), which is invisible on
pinned edges and up to 33 % too stiff on free ones; 4.2's CR1 element has it right but is 1.6-5x
less accurate at satsim's meshes, holds no clamp and costs 1.8x per simulated second
(docs/flex_bending.md). satsim therefore
switches the flex's bending off (``elastic2d="stretch"``) and builds the plate's bending
energy itself, from the vertices' displacements normal to their face:

* **Curvature per triangle** (the "basic plate triangle" of Onate & Zarate 2000): the constant
  curvature of triangle t is the boundary integral over its three edges,
  kappa_t = (1 / A_t) sum_e l_e sym(g_e (x) n_e), n_e the outward edge normal in the face plane
  and g_e the displacement gradient on edge e: its tangential part from the two edge vertices,
  its normal slope the average of the linear gradients of t and of the triangle across e,
  weighted by the opposite vertices' distances to e (exact for quadratic w on a parallelogram
  pair and for w quadratic across the edge on any pair). Energy 1/2 A_t kappa^T D kappa with the
  full Kirchhoff D(nu): the twisting term is right.
* **Edges.** Across a fold (an edge shared by two faces at an angle, a rigid joint), the
  neighbour's slope is mapped through the joint's common rotation about the edge, so the fold
  carries moment like the flat plate does across an interior edge. On an edge with one triangle
  the normal slope is a free variable of that triangle alone, condensed out exactly (a massless
  DOF of one element): the element then carries no normal bending moment there, the natural
  condition of a free or simply supported edge. Clamped edges fix the slope at zero.
* **Dispersion correction.** On the near-equilateral lattice the element's energy for a plane
  wave of wavenumber k is D k^4 (1 - c (k h)^2 + ...), with an isotropic part c = (3 + nu) / 24
  (h the triangle side; derived from the element's plane-wave symbol, tests recompute it).
  Lumped masses are exact for plane waves on a uniform lattice, so this is the leading
  frequency error (-1.9 % on the (1,3) mode of a plate at 20 cells). A positive term
  c D h^2 |grad(lap w)|^2, built from differences of cotangent vertex Laplacians along interior
  edges, cancels it; near boundaries and folds it is left out (an O(h^3) remainder).

The energy is sum_r 1/2 k_r (c_r . u)^2 over rank-one terms r, each a fixed tendon over vertex
slide joints in the MJCF (stiffness k_r, coefficients c_r, unit norm): valid for the small
motions of micro-vibration (the normals stay those of the reference shape).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

#: Rank-one terms with stiffness below this fraction of their triangle's largest are dropped
#: (the condensed boundary triangles have rank 2; round-off leaves ~1e-16).
_RANK_TOL = 1e-10
#: Coefficients below this fraction of a term's largest are dropped (zero by construction:
#: a world-axis face normal has two zero components).
_COEF_TOL = 1e-12


@dataclass(frozen=True)
class BendingTerm:
    """One rank-one term 1/2 k (c . u)^2 of the bending energy.

    Attributes:
      vertices: (m,) vertex index of each coefficient.
      axes: (m,) world axis (0, 1, 2 = x, y, z) of each coefficient.
      coef: (m,) coefficients, unit 2-norm (dimensionless: c . u is a displacement, m).
      stiffness: k (N/m).
      kind: "curvature" (a triangle's bending energy) or "dispersion" (the correction).
    """

    vertices: np.ndarray
    axes: np.ndarray
    coef: np.ndarray
    stiffness: float
    kind: str


def dispersion_coefficient(poisson: float) -> float:
    """Isotropic k^6 coefficient c of the element on the equilateral lattice, (3 + nu) / 24:
    the energy of a plane wave is D k^4 (1 - c (k h)^2) to leading order."""
    return (3.0 + poisson) / 24.0


def plate_d_matrix(bending: float, poisson: float) -> np.ndarray:
    """(3 x 3) isotropic Kirchhoff D (N m) in Voigt form [k11, k22, 2 k12]."""
    return bending * np.array([[1.0, poisson, 0.0], [poisson, 1.0, 0.0],
                               [0.0, 0.0, 0.5 * (1.0 - poisson)]])


def triangle_normals(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(t x 3) unit normals (p1 - p0) x (p2 - p0) / |.|; points (n x 3), triangles (t x 3)."""
    p = points[triangles]
    nrm = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    return nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def _neighbours(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(t x 3) triangle across local edge a = (tri[a], tri[a+1]) (-1 on the boundary) and
    (t x 3) that edge's local index in the neighbour."""
    t = len(triangles)
    i = triangles
    j = np.roll(triangles, -1, axis=1)
    key = np.minimum(i, j) * (int(triangles.max()) + 1) + np.maximum(i, j)
    flat = key.ravel()
    order = np.argsort(flat, kind="stable")
    sk = flat[order]
    nb = np.full(3 * t, -1)
    same = np.flatnonzero(sk[1:] == sk[:-1])
    if np.any(np.diff(same) == 1):
        raise ValueError("an edge is shared by more than two triangles")
    a_idx, b_idx = order[same], order[same + 1]
    nb[a_idx], nb[b_idx] = b_idx, a_idx
    nb = nb.reshape(t, 3)
    tri_nb = np.where(nb >= 0, nb // 3, -1)
    edge_nb = np.where(nb >= 0, nb % 3, -1)
    return tri_nb, edge_nb


def _geometry(points: np.ndarray, triangles: np.ndarray, normals: np.ndarray):
    """Per triangle: in-plane basis e (t x 2 x 3), area (t,), barycentric gradients G
    (t x 3 x 3, row a = grad of vertex a's hat function), and per local edge a: tangent,
    outward normal (t x 3 x 3), length and the opposite vertex's distance (t x 3)."""
    p = points[triangles]  # t x 3 x 3
    e1 = p[:, 1] - p[:, 0]
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    e2 = np.cross(normals, e1)
    basis = np.stack([e1, e2], axis=1)
    q = np.einsum("tvk,tck->tvc", p - p[:, :1], basis)  # t x 3 x 2
    two_a = ((q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1])
             - (q[:, 1, 1] - q[:, 0, 1]) * (q[:, 2, 0] - q[:, 0, 0]))
    area = 0.5 * np.abs(two_a)
    b = np.roll(q, -1, axis=1)
    c = np.roll(q, -2, axis=1)
    g2 = np.stack([b[:, :, 1] - c[:, :, 1], c[:, :, 0] - b[:, :, 0]], axis=2) / two_a[:, None, None]
    grads = np.einsum("tac,tck->tak", g2, basis)
    pi, pj, pk = p, np.roll(p, -1, axis=1), np.roll(p, -2, axis=1)
    length = np.linalg.norm(pj - pi, axis=2)
    tangent = (pj - pi) / length[:, :, None]
    n = np.cross(tangent, normals[:, None, :])
    sign = np.where(np.einsum("tak,tak->ta", pk - pi, n) > 0, -1.0, 1.0)
    n *= sign[:, :, None]
    height = np.abs(np.einsum("tak,tak->ta", pk - pi, n))
    return basis, area, grads, tangent, n, length, height


def _term_rows(rows: sp.csr_matrix, scale: np.ndarray, kind: str, pinned: np.ndarray
               ) -> list[BendingTerm]:
    """Sparse rows over DOF 3 v + axis -> unit-norm terms with stiffness scale |row|^2,
    pinned vertices' DOFs removed."""
    rows = sp.csr_matrix(rows)
    if pinned.any():
        keep = np.repeat(~pinned, 3)
        rows = rows @ sp.diags(keep.astype(float))
    rows.eliminate_zeros()
    terms = []
    for r in range(rows.shape[0]):
        lo, hi = rows.indptr[r], rows.indptr[r + 1]
        vals = rows.data[lo:hi]
        if not len(vals):
            continue
        big = np.max(np.abs(vals))
        keep_r = np.abs(vals) > _COEF_TOL * big
        vals, dof = vals[keep_r], rows.indices[lo:hi][keep_r]
        norm = float(np.linalg.norm(vals))
        if scale[r] <= 0.0 or norm == 0.0:
            continue
        terms.append(BendingTerm(vertices=dof // 3, axes=dof % 3, coef=vals / norm,
                                 stiffness=float(scale[r] * norm**2), kind=kind))
    return terms


def _slope_rows(grads: np.ndarray, tangent: np.ndarray, nrm: np.ndarray, height: np.ndarray,
                normals: np.ndarray, tri_nb: np.ndarray, edge_nb: np.ndarray) -> np.ndarray:
    """(t x 3 x 12) normal slope rows of each edge, weighted between t and its neighbour."""
    nt = len(grads)
    has_nb = tri_nb >= 0
    tn = np.where(has_nb, tri_nb, 0)
    en = np.where(has_nb, edge_nb, 0)
    # Slope rows: on t's own vertices (cols 0-2) and the neighbour's (cols 3 + 3 a + k).
    s_me = np.einsum("tak,tbk->tab", nrm, grads)  # t x edge a x vertex b: n_a . G_b
    n_nb = nrm[tn, en]  # neighbour's outward normal on the shared edge
    s_nb = np.einsum("tak,tabk->tab", n_nb, grads[tn])
    h_nb = height[tn, en]
    w_me = np.where(has_nb, h_nb / (height + h_nb), 0.0)
    w_nb = np.where(has_nb, height / (height + h_nb), 0.0)
    flip = (np.einsum("tak,tak->ta", np.cross(n_nb, normals[tn]), tangent)
            / np.einsum("tak,tak->ta", np.cross(nrm, normals[:, None, :]), tangent))
    S = np.zeros((nt, 3, 12))
    S[:, :, :3] = w_me[:, :, None] * s_me
    for a in range(3):
        S[:, a, 3 + 3 * a:6 + 3 * a] = (w_nb[:, a] * flip[:, a])[:, None] * s_nb[:, a]
    return S


def _tangential_rows(length: np.ndarray) -> np.ndarray:
    """(t x 3 x 12) tangential slope rows (w_j - w_i) / l on edge a = (a, a + 1)."""
    Tr = np.zeros((len(length), 3, 12))
    for a in range(3):
        Tr[:, a, (a + 1) % 3] = 1.0 / length[:, a]
        Tr[:, a, a] = -1.0 / length[:, a]
    return Tr


def _curvature_rows(S: np.ndarray, Tr: np.ndarray, t2: np.ndarray, n2: np.ndarray,
                    length: np.ndarray, area: np.ndarray) -> np.ndarray:
    """(t x 3 (Voigt) x 12) constant curvature of each triangle from its edges' slope rows."""
    s = (length / area[:, None])[:, :, None]
    return np.stack([
        np.sum(s * (t2[:, :, :1] * n2[:, :, :1] * Tr + n2[:, :, :1] ** 2 * S), axis=1),
        np.sum(s * (t2[:, :, 1:] * n2[:, :, 1:] * Tr + n2[:, :, 1:] ** 2 * S), axis=1),
        np.sum(s * ((t2[:, :, :1] * n2[:, :, 1:] + t2[:, :, 1:] * n2[:, :, :1]) * Tr
                    + 2 * n2[:, :, :1] * n2[:, :, 1:] * S), axis=1),
    ], axis=1)  # t x 3 (Voigt) x 12


def _clamped_mask(tris: np.ndarray, clamped: frozenset[tuple[int, int]]) -> np.ndarray:
    """(t x 3) bool: whether edge a = (a, a + 1) of triangle t is in ``clamped``."""
    nt = len(tris)
    edge_i, edge_j = tris, np.roll(tris, -1, axis=1)
    is_clamped = np.zeros((nt, 3), bool)
    if clamped:
        ck = {(min(i, j), max(i, j)) for i, j in clamped}
        lo, hi = np.minimum(edge_i, edge_j), np.maximum(edge_i, edge_j)
        is_clamped = np.array([[(int(lo[t, a]), int(hi[t, a])) in ck for a in range(3)]
                               for t in range(nt)])
    return is_clamped


def _condensed_stiffness(n2: np.ndarray, length: np.ndarray, area: np.ndarray,
                         free: np.ndarray, bending: float, poisson: float) -> np.ndarray:
    """(t x 3 x 3) A_t D of each triangle with its free boundary slopes condensed out."""
    bt = np.stack([n2[:, :, 0] ** 2, n2[:, :, 1] ** 2, 2 * n2[:, :, 0] * n2[:, :, 1]], axis=1)
    bt = bt * (length / area[:, None])[:, None, :] * free[:, None, :]  # t x 3 x 3 (cols: edges)
    dl = area[:, None, None] * plate_d_matrix(bending, poisson)[None]
    schur = np.einsum("tva,tvw,twb->tab", bt, dl, bt) + np.eye(3)[None] * (~free)[:, :, None]
    x = np.linalg.solve(schur, np.einsum("tva,tvw->taw", bt, dl))
    return dl - np.einsum("tvw,twa,tab->tvb", dl, bt, x)


def _column_dofs(tris: np.ndarray, normals: np.ndarray, tn: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """(t x 12) vertex and (t x 12 x 3) normal of each element column (own, then neighbours)."""
    col_vertex = np.concatenate([tris] + [tris[tn[:, a]] for a in range(3)], axis=1)
    col_normal = np.concatenate([np.repeat(normals[:, None, :], 3, axis=1)]
                                + [np.repeat(normals[tn[:, a]][:, None, :], 3, axis=1)
                                   for a in range(3)], axis=1)  # t x 12 x 3
    return col_vertex, col_normal


def curvature_terms(points: np.ndarray, triangles: np.ndarray, normals: np.ndarray, *,
                    bending: float, poisson: float,
                    clamped: frozenset[tuple[int, int]] = frozenset(),
                    pinned: np.ndarray | None = None,
                    only: np.ndarray | None = None) -> list[BendingTerm]:
    """Rank-one terms of every triangle's Kirchhoff bending energy.

    Args:
      points: (n x 3) reference positions (m).
      triangles: (t x 3) vertex indices; any orientation.
      normals: (t x 3) unit normal of each triangle's face: w = normal . u.
      bending, poisson: D (N m) and nu of the isotropic shell.
      clamped: boundary edges (i, j), i < j, whose normal slope is held at zero; every other
        edge with one triangle has a free slope (free or simply supported edge).
      pinned: (n,) vertices held by the ground (their DOFs are left out of the terms).
      only: indices of the triangles whose terms to return (default all).
    Returns:
      terms with ``kind`` "curvature"; an element's terms sum to its energy exactly.
    """
    tris = np.asarray(triangles, int)
    nt, n_pts = len(tris), len(points)
    pin = np.zeros(n_pts, bool) if pinned is None else np.asarray(pinned, bool)
    basis, area, grads, tangent, nrm, length, height = _geometry(points, tris, normals)
    tri_nb, edge_nb = _neighbours(tris)
    has_nb = tri_nb >= 0
    tn = np.where(has_nb, tri_nb, 0)
    S = _slope_rows(grads, tangent, nrm, height, normals, tri_nb, edge_nb)
    Tr = _tangential_rows(length)
    t2 = np.einsum("tak,tck->tac", tangent, basis)  # frame components
    n2 = np.einsum("tak,tck->tac", nrm, basis)
    kappa = _curvature_rows(S, Tr, t2, n2, length, area)
    # Free boundary slopes (condensed); clamped ones are zero.
    free = ~has_nb & ~_clamped_mask(tris, clamped)
    dl = _condensed_stiffness(n2, length, area, free, bending, poisson)
    lam, vec = np.linalg.eigh(0.5 * (dl + np.swapaxes(dl, 1, 2)))
    coef12 = np.einsum("tvq,tvc->tqc", vec, kappa)  # t x 3 terms x 12 columns
    # Columns -> DOFs: column c is (vertex, normal); DOF 3 v + axis carries normal[axis].
    col_vertex, col_normal = _column_dofs(tris, normals, tn)
    vals = coef12[:, :, :, None] * col_normal[:, None, :, :]  # t x q x 12 x 3
    dof = 3 * col_vertex[:, None, :, None] + np.arange(3)[None, None, None, :]
    dof = np.broadcast_to(dof, vals.shape)
    keep = lam > _RANK_TOL * lam[:, -1:]
    row_id = np.broadcast_to(np.arange(nt * 3).reshape(nt, 3)[:, :, None, None], vals.shape)
    rows = sp.csr_matrix((vals.ravel(), (row_id.ravel(), dof.ravel())),
                         shape=(3 * nt, 3 * n_pts))
    scale = np.where(keep, lam, 0.0).ravel()
    if only is not None:
        sel = (3 * np.asarray(only, int)[:, None] + np.arange(3)).ravel()
        rows, scale = rows[sel], scale[sel]
    return _term_rows(rows, scale, "curvature", pin)


def vertex_laplacians(points: np.ndarray, triangles: np.ndarray, normals: np.ndarray, *,
                      image_zero: np.ndarray) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """Cotangent Laplacians of w at the vertices where one is defined.

    Defined at a vertex whose ring of triangles is closed and lies in one face (all its
    triangles share one normal); at ``image_zero`` vertices (pinned, on a simply supported
    edge: the antisymmetric image of the plate across the edge has lap w = 0 there) it is 0.

    Returns:
      L (n x 3 n) sparse: row v = lap w at v over DOFs 3 u + axis (1/m^2); defined (n,) mask;
      lumped vertex areas (n,) m^2.
    """
    tris = np.asarray(triangles, int)
    n = len(points)
    p = points[tris]
    area_t = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    area = np.zeros(n)
    for k in range(3):
        np.add.at(area, tris[:, k], area_t / 3.0)
    rows, cols, vals = [], [], []
    for a in range(3):
        i, j, k = tris[:, a], tris[:, (a + 1) % 3], tris[:, (a + 2) % 3]
        u, v = points[i] - points[k], points[j] - points[k]
        cot = np.einsum("tk,tk->t", u, v) / np.linalg.norm(np.cross(u, v), axis=1)
        rows += [i, j]
        cols += [j, i]
        vals += [0.5 * cot, 0.5 * cot]
    W = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(n, n))  # duplicates summed: w_ij = (cot a + cot b) / 2
    tri_nb, _ = _neighbours(tris)
    boundary = np.zeros(n, bool)
    bt, ba = np.nonzero(tri_nb < 0)
    boundary[tris[bt, ba]] = True
    boundary[tris[bt, (ba + 1) % 3]] = True
    # One normal per vertex ring: the component-wise max and min over its triangles agree.
    hi_n = np.full((n, 3), -np.inf)
    lo_n = np.full((n, 3), np.inf)
    for k in range(3):
        np.maximum.at(hi_n, tris[:, k], normals)
        np.minimum.at(lo_n, tris[:, k], normals)
    used = np.isfinite(hi_n[:, 0])
    mixed = used & np.any(hi_n - lo_n > 1e-9, axis=1)
    first = np.where(used[:, None], hi_n, np.nan)
    defined = (~boundary & ~mixed & ~np.isnan(first[:, 0])) | image_zero
    lap = (W - sp.diags(np.asarray(W.sum(axis=1)).ravel())).tocsr()
    lap = sp.diags(np.where(defined & ~image_zero, 1.0 / np.where(area > 0, area, 1.0), 0.0)) @ lap
    # w_u = normal(v) . u_u with v's own ring normal: DOF 3 u + axis gets normal_v[axis].
    nv = np.nan_to_num(first)
    lap = lap.tocoo()
    L = sp.csr_matrix((np.concatenate([lap.data * nv[lap.row, ax] for ax in range(3)]),
                       (np.tile(lap.row, 3), np.concatenate([3 * lap.col + ax for ax in range(3)]))),
                      shape=(n, 3 * n))
    return L, defined, area


def dispersion_terms(points: np.ndarray, triangles: np.ndarray, normals: np.ndarray, *,
                     bending: float, poisson: float, image_zero: np.ndarray,
                     pinned: np.ndarray | None = None) -> list[BendingTerm]:
    """Rank-one terms c D (A_i + A_j) / 3 (L_j - L_i)^2 / 2 of the dispersion correction, one
    per mesh edge whose two vertices both have a Laplacian (see :func:`vertex_laplacians`),
    c = :func:`dispersion_coefficient`."""
    tris = np.asarray(triangles, int)
    L, defined, area = vertex_laplacians(points, tris, normals, image_zero=image_zero)
    i = np.concatenate([tris[:, a] for a in range(3)])
    j = np.concatenate([tris[:, (a + 1) % 3] for a in range(3)])
    lo, hi = np.unique(np.column_stack([np.minimum(i, j), np.maximum(i, j)]), axis=0).T
    ok = defined[lo] & defined[hi] & ~(image_zero[lo] & image_zero[hi])
    lo, hi = lo[ok], hi[ok]
    m = len(lo)
    E = sp.csr_matrix((np.r_[np.ones(m), -np.ones(m)], (np.r_[np.arange(m), np.arange(m)],
                                                         np.r_[hi, lo])), shape=(m, len(points)))
    scale = dispersion_coefficient(poisson) * bending * (area[lo] + area[hi]) / 3.0
    pin = np.zeros(len(points), bool) if pinned is None else np.asarray(pinned, bool)
    return _term_rows(E @ L, scale, "dispersion", pin)


def bending_terms(points: np.ndarray, triangles: np.ndarray, *, bending: float, poisson: float,
                  normals: np.ndarray | None = None, pinned: np.ndarray | None = None,
                  clamped: frozenset[tuple[int, int]] = frozenset()) -> list[BendingTerm]:
    """All rank-one terms of the bending energy of a mesh of flat faces, pinned vertices removed.

    Args:
      points: (n x 3) reference positions (m); triangles: (t x 3) vertex indices.
      bending, poisson: D (N m) and nu.
      normals: (t x 3) face normal per triangle (default: each triangle's own).
      pinned: (n,) vertices held by the ground (their coefficients are dropped; pinned
        vertices on edges that are not clamped are simply supported).
      clamped: boundary edges (i, j), i < j, with zero normal slope.
    """
    pts = np.asarray(points, float)
    tris = np.asarray(triangles, int)
    nrm = triangle_normals(pts, tris) if normals is None else np.asarray(normals, float)
    pin = np.zeros(len(pts), bool) if pinned is None else np.asarray(pinned, bool)
    on_clamped = np.zeros(len(pts), bool)
    for i, j in clamped:
        on_clamped[[i, j]] = True
    return (curvature_terms(pts, tris, nrm, bending=bending, poisson=poisson, clamped=clamped,
                            pinned=pin)
            + dispersion_terms(pts, tris, nrm, bending=bending, poisson=poisson,
                               image_zero=pin & ~on_clamped, pinned=pin))


def stiffness_matrix(terms: list[BendingTerm], n_vertices: int) -> sp.csr_matrix:
    """(3 n x 3 n) sum_r k_r c_r c_r^T over DOF 3 v + axis (N/m)."""
    rows, cols, vals = [], [], []
    for term in terms:
        dof = 3 * term.vertices + term.axes
        rows.append(np.repeat(dof, len(dof)))
        cols.append(np.tile(dof, len(dof)))
        vals.append(term.stiffness * np.outer(term.coef, term.coef).ravel())
    if not rows:
        return sp.csr_matrix((3 * n_vertices, 3 * n_vertices))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(3 * n_vertices, 3 * n_vertices))
