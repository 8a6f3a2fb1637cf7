"""A shear-deformable (Mindlin) plate triangle as rank-one terms: the bending and the core's
transverse shear of a sandwich plate (issue 27, lead (b)). Pure numpy.

DOFs per vertex: the deflection w and two rotations phi_x, phi_z (the slopes of the section's
normal, so that the transverse shear strains are gamma = grad w - phi). Per triangle, all
linear:
- bending from grad phi: constant curvatures kappa = (d phi_x/dx, d phi_z/dz,
  d phi_x/dz + d phi_z/dx), energy 1/2 A kappa^T D kappa;
- transverse shear by the rotated Raviart-Thomas (MITC3) interpolation: the strain field
  a + c (-z, x) whose tangential component on each edge equals that edge's
  (w_j - w_i) / L - t . (phi_i + phi_j) / 2; energy 1/2 int gamma^T S gamma dA (edge-midpoint
  quadrature, exact for it);
- Lyly-Stenberg stabilisation of the shear: 1 / S_h = 1 / S + alpha h^2 / D, h the longest
  edge, which removes shear locking as S h^2 / D grows (thin or stiff-cored plates) and hardly
  touches soft cores (the paper plate at 24 cells: S_h / S = 0.99).
Checked against the MITC4 reference satsim.theory.mindlin_plate in
tests/validation/test_plate_shear.py and bench/mindlin_triangle.py.

Each element matrix is split into its eigenpairs (at most six nonzero per triangle, after
held DOFs are removed), each a BendingTerm 1/2 k (c . u)^2: a fixed tendon over the vertices'
slide and hinge joints (shell.add_bending_tendons), so the MJCF stays a plain MuJoCo model.
"""

from __future__ import annotations

import numpy as np

from satsim.modelgen.bending import BendingTerm

#: Term axes: the deflection is the vertex's y slide (axis 1); the rotations are hinge joints
#: "px" (phi_x, axis 3) and "pz" (phi_z, axis 4) (shell.add_bending_tendons' joint names).
W_AXIS, PHI_X_AXIS, PHI_Z_AXIS = 1, 3, 4
#: Lyly-Stenberg weight alpha (bench/mindlin_triangle.py: 0.05 leaves every first-six mode of
#: SS, clamped and free plates within 0.83 % of the reference at 24 cells, with the paper's
#: core and with S x 1e6; 0.1: 1.1 %; 0.3: 5.4 %; 0 locks, +100 % and more, as S grows).
STABILISATION = 0.05
#: Eigenvalues below this fraction of an element's largest are its rigid motions.
_NULL = 1e-10


def triangle_stiffness(p: np.ndarray, D: np.ndarray, shear_x: float, shear_z: float, *,
                       alpha: float = STABILISATION) -> np.ndarray:
    """(9, 9) stiffness on (w, phi_x, phi_z) per vertex of the triangle ``p`` (3 x 2, the
    plate's x, z; m). D: (3 x 3) bending matrix (N m, Voigt [k_xx, k_zz, 2 k_xz]); shear_x,
    shear_z: S (N/m)."""
    bending, shear = triangle_parts(p, D, shear_x, shear_z, alpha=alpha)
    return bending + shear


def triangle_parts(p: np.ndarray, D: np.ndarray, shear_x: float, shear_z: float, *,
                   alpha: float = STABILISATION) -> tuple[np.ndarray, np.ndarray]:
    """The (9, 9) bending (over the slopes only) and shear parts of :func:`triangle_stiffness`."""
    jac = np.array([p[1] - p[0], p[2] - p[0]])
    area = 0.5 * abs(np.linalg.det(jac))
    grads = np.linalg.solve(jac, np.array([[-1.0, 1.0, 0.0], [-1.0, 0.0, 1.0]]))
    B = np.zeros((3, 9))
    B[0, 1::3] = grads[0]
    B[1, 2::3] = grads[1]
    B[2, 1::3] = grads[1]
    B[2, 2::3] = grads[0]
    bending = area * B.T @ D @ B
    k = np.zeros((9, 9))
    centre = p.mean(axis=0)
    edges = ((0, 1), (1, 2), (2, 0))
    rows, lhs = [], []
    for i, j in edges:
        d = p[j] - p[i]
        length = float(np.hypot(*d))
        t = d / length
        g = np.zeros(9)
        g[3 * j] += 1.0 / length
        g[3 * i] -= 1.0 / length
        for n in (i, j):
            g[3 * n + 1] -= 0.5 * t[0]
            g[3 * n + 2] -= 0.5 * t[1]
        rows.append(g)
        m = 0.5 * (p[i] + p[j]) - centre
        lhs.append([t[0], t[1], t[1] * m[0] - t[0] * m[1]])
    coef = np.linalg.solve(np.array(lhs), np.array(rows))  # (a_x, a_z, c) per DOF
    h2 = max(float(np.sum((p[j] - p[i]) ** 2)) for i, j in edges)
    bend = float(min(D[0, 0], D[1, 1]))
    s_h = np.diag([1.0 / (1.0 / s + alpha * h2 / bend) for s in (shear_x, shear_z)])
    for i, j in edges:  # edge midpoints integrate the quadratic energy density exactly
        m = 0.5 * (p[i] + p[j]) - centre
        gamma = np.array([coef[0] - m[1] * coef[2], coef[1] + m[0] * coef[2]])
        k += area / 3.0 * gamma.T @ s_h @ gamma
    return bending, k


def triangle_terms(p: np.ndarray, D: np.ndarray, shear_x: float, shear_z: float,
                   vertices: np.ndarray, axes: np.ndarray, signs: np.ndarray | None = None,
                   keep: np.ndarray | None = None) -> list[BendingTerm]:
    """Rank-one terms of one triangle (:func:`triangle_parts`), bending and shear apart: the
    bending terms then span the six slopes only (fewer tendon entries to step than the
    whole element's eigenvectors, which span all nine DOFs). ``vertices``, ``axes``,
    ``signs`` per element DOF as :func:`rank_one_terms`; ``keep``: (9,) DOFs not held."""
    keep = np.ones(9, bool) if keep is None else np.asarray(keep, bool)
    signs = np.ones(9) if signs is None else np.asarray(signs, float)
    out = []
    for part in triangle_parts(p, D, shear_x, shear_z):
        used = keep & np.any(part != 0.0, axis=1)
        if used.any():
            out += rank_one_terms(part[np.ix_(used, used)], np.asarray(vertices)[used],
                                  np.asarray(axes)[used], signs[used])
    return out


def rank_one_terms(k: np.ndarray, vertices: np.ndarray, axes: np.ndarray,
                   signs: np.ndarray | None = None) -> list[BendingTerm]:
    """The eigenpairs of an element matrix ``k`` over DOFs (``vertices``, term ``axes``) as
    rank-one terms, rigid motions (eigenvalues below _NULL of the largest) left out; ``signs``
    (+-1 per DOF) turn element DOFs into the joints' senses."""
    lam, vec = np.linalg.eigh(k)
    if signs is not None:
        vec = vec * signs[:, None]
    return [BendingTerm(vertices=np.asarray(vertices, int), axes=np.asarray(axes), coef=v,
                        stiffness=float(value), kind="mindlin")
            for value, v in zip(lam, vec.T) if value > _NULL * lam[-1]]


def mindlin_terms(vertices: np.ndarray, triangles: np.ndarray, held: np.ndarray,
                  D: np.ndarray, shear_x: float, shear_z: float) -> list[BendingTerm]:
    """Rank-one terms of the plate's bending and shear energy.

    Args:
      vertices: (n x 2) x, z (m). triangles: (t x 3).
      held: (n x 3) bool, True where (w, phi_x, phi_z) of a vertex is held at zero.
      D, shear_x, shear_z: as :func:`triangle_stiffness`.
    """
    axes = np.array([W_AXIS, PHI_X_AXIS, PHI_Z_AXIS])
    out = []
    for tri in np.asarray(triangles):
        out += triangle_terms(vertices[tri], D, shear_x, shear_z, np.repeat(tri, 3),
                              np.tile(axes, 3), keep=~held[tri].ravel())
    return out
