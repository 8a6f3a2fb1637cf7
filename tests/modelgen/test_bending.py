"""satsim.modelgen.bending: the rotation-free Kirchhoff operator checked without MuJoCo.

References are closed forms: the Kirchhoff energy 1/2 kappa^T D kappa of quadratic fields
(patch test), of plane waves (the element's dispersion, against the coefficient the module
states), and zero energy for rigid motions of a folded mesh.
"""

from __future__ import annotations

import numpy as np
import pytest

from satsim.modelgen.bending import (
    bending_terms,
    curvature_terms,
    dispersion_coefficient,
    dispersion_terms,
    plate_d_matrix,
    stiffness_matrix,
)
from satsim.modelgen.box_mesh import box_mesh
from satsim.modelgen.cube import face_normal
from satsim.modelgen.plate_mesh import staggered_rows

D0 = 2.0e4
#: Round-off of sums of ~1e3 rank-one terms.
ROUNDOFF = 1e-9
#: Plane-wave fits: the next term of the expansion, O((k h)^4), at k h <= 0.1.
SYMBOL_ABS = 2e-3


def lattice(n: int, size: float = 1.0):
    """Equilateral staggered lattice on [0, size] x [0, ~size] in the x-z plane (normal y)."""
    rows = round(n / (np.sqrt(3) / 2))
    rows += rows % 2
    V, T, _ = staggered_rows(0.0, size, n, size / n * np.sqrt(3) / 2 * np.arange(rows + 1),
                             first_shifted=False, ends="half")
    P = np.column_stack([V[:, 0], np.zeros(len(V)), V[:, 1]])
    return P, T, np.tile([0.0, 1.0, 0.0], (len(T), 1))


def interior_triangles(P: np.ndarray, T: np.ndarray, margin: float) -> np.ndarray:
    """Triangles whose vertices all lie ``margin`` inside the mesh's bounding box."""
    lo, hi = P.min(axis=0), P.max(axis=0)
    inside = np.all((P[:, [0, 2]] > lo[[0, 2]] + margin) & (P[:, [0, 2]] < hi[[0, 2]] - margin),
                    axis=1)
    return np.flatnonzero(inside[T].all(axis=1))


def areas(P: np.ndarray, T: np.ndarray) -> np.ndarray:
    return 0.5 * np.linalg.norm(np.cross(P[T[:, 1]] - P[T[:, 0]], P[T[:, 2]] - P[T[:, 0]]),
                                axis=1)


def energy(terms, u: np.ndarray) -> float:
    """sum 1/2 k (c . u)^2 for displacements u (n x 3)."""
    return sum(0.5 * t.stiffness * float(t.coef @ u[t.vertices, t.axes]) ** 2 for t in terms)


def normal_field(P: np.ndarray, w: np.ndarray) -> np.ndarray:
    u = np.zeros_like(P)
    u[:, 1] = w
    return u


@pytest.mark.parametrize("nu", [0.0, 0.3, 0.45])
@pytest.mark.parametrize("H", [[[1.0, 0.0], [0.0, 0.0]], [[0.0, 1.0], [1.0, 0.0]],
                               [[0.3, -0.7], [-0.7, 1.1]]])
def test_quadratic_fields_give_the_exact_kirchhoff_energy(H, nu):
    # w = 1/2 x^T H x: each interior triangle stores A 1/2 kappa^T D(nu) kappa exactly, the
    # twisting term (H_xz, the one MuJoCo 4.0.1's flex bending gets wrong) included.
    H = np.array(H)
    P, T, N = lattice(10)
    tris = interior_triangles(P, T, margin=0.12)
    x = P[:, [0, 2]]
    u = normal_field(P, 0.5 * np.einsum("ni,ij,nj->n", x, H, x))
    kappa = np.array([H[0, 0], H[1, 1], 2 * H[0, 1]])
    exact = 0.5 * kappa @ plate_d_matrix(D0, nu) @ kappa * areas(P, T[tris]).sum()
    terms = curvature_terms(P, T, N, bending=D0, poisson=nu, only=tris)
    assert energy(terms, u) == pytest.approx(exact, rel=ROUNDOFF)


@pytest.mark.parametrize("nu", [0.0, 0.3])
def test_plane_wave_dispersion_matches_the_stated_coefficient(nu):
    # Interior energy of w = exp(i k.x) (real and imaginary parts) over D k^4 A / 2 equals
    # 1 - c (k h)^2, angle-averaged c = (3 + nu)/24: the module's statement, which sizes the
    # dispersion correction.
    P, T, N = lattice(40)
    h = 1.0 / 40
    tris = interior_triangles(P, T, margin=0.1)
    x = P[:, [0, 2]]
    area = areas(P, T[tris]).sum()
    ratio_plain = []
    for kh in (0.05, 0.1):
        for theta in np.linspace(0.0, np.pi / 3, 6, endpoint=False):
            k = kh / h * np.array([np.cos(theta), np.sin(theta)])
            phase = x @ k
            exact = 0.5 * D0 * (kh / h) ** 4 * area  # |w|^2 = 1: cos^2 + sin^2
            curv = curvature_terms(P, T, N, bending=D0, poisson=nu, only=tris)
            e = sum(energy(curv, normal_field(P, f(phase))) for f in (np.cos, np.sin))
            ratio_plain.append((e / exact - 1) / kh**2)
    c = dispersion_coefficient(nu)
    assert np.mean(ratio_plain) == pytest.approx(-c, abs=SYMBOL_ABS)


def test_dispersion_correction_cancels_the_k6_term_on_a_periodic_patch():
    # Energy per unit area of a plane wave with both parts summed, curvature + correction,
    # measured on the same interior vertices' region by differencing two wavenumbers.
    P, T, N = lattice(48)
    h = 1.0 / 48
    inner_tris = interior_triangles(P, T, margin=0.2)
    x = P[:, [0, 2]]
    res = []
    for kh in (0.05, 0.1):
        k = kh / h * np.array([np.cos(0.3), np.sin(0.3)])
        curv = curvature_terms(P, T, N, bending=D0, poisson=0.3, only=inner_tris)
        region = np.zeros(len(P), bool)
        region[np.unique(T[inner_tris])] = True
        disp = [t for t in dispersion_terms(P, T, N, bending=D0, poisson=0.3,
                                            image_zero=np.zeros(len(P), bool))
                if region[t.vertices].all()]
        e = 0.0
        for f in (np.cos, np.sin):
            u = normal_field(P, f(x @ k))
            e += energy(curv, u) + energy(disp, u)
        exact = 0.5 * D0 * (kh / h) ** 4 * areas(P, T[inner_tris]).sum()
        res.append(e / exact - 1)
    # uncorrected the relative error is -c (k h)^2 = -0.034 % and -0.14 %; corrected it is the
    # anisotropic remainder (measured -3e-5 and -1.2e-4, an (k h)^2 term 8.5x smaller)
    c = dispersion_coefficient(0.3)
    for kh, r in zip((0.05, 0.1), res):
        assert abs(r) < 0.15 * c * kh**2


@pytest.mark.parametrize("separate", [(), ("bottom",)])
def test_rigid_motions_of_a_folded_box_store_no_energy(separate):
    # Translations and small rotations of the whole box (rigid folds) or of the separate
    # bottom: the fold mapping of the neighbour's slope must get every sign right.
    mesh = box_mesh(1.0, 6, 10.0, separate=separate)
    faces = list(mesh.faces)
    T = np.vstack([mesh.faces[f] for f in faces])
    N = np.vstack([np.tile(face_normal(f), (len(mesh.faces[f]), 1)) for f in faces])
    terms = bending_terms(mesh.points, T, bending=D0, poisson=0.3, normals=N)
    K = stiffness_matrix(terms, len(mesh.points))
    scale = abs(K).max()
    c = mesh.points - 0.5
    for axis in range(3):
        e = np.zeros(3)
        e[axis] = 1.0
        u_t = np.tile(e, (len(c), 1))
        u_r = np.cross(e, c)
        for u in (u_t, u_r):
            q = u.ravel()
            assert abs(q @ (K @ q)) < ROUNDOFF * scale * (q @ q)
    # ... but bending the bottom does store energy (the operator is not trivially zero)
    w = np.where(mesh.points[:, 1] < 1e-9, np.sin(np.pi * mesh.points[:, 0]), 0.0)
    q = normal_field(mesh.points, w).ravel()
    assert q @ (K @ q) > 1e-3 * scale * (q @ q)


def test_fold_rotation_is_shared_by_the_rigid_joint():
    # Rotating only one face of a rigid L about the common edge kinks the joint: it stores
    # energy (the joint carries moment); with separate edge vertices (a hinge) it does not.
    for separate, loaded in (((), True), (("bottom",), False)):
        mesh = box_mesh(1.0, 6, 10.0, separate=separate, faces_used=("bottom", "side_x0"))
        faces = list(mesh.faces)
        T = np.vstack([mesh.faces[f] for f in faces])
        N = np.vstack([np.tile(face_normal(f), (len(mesh.faces[f]), 1)) for f in faces])
        K = stiffness_matrix(bending_terms(mesh.points, T, bending=D0, poisson=0.3, normals=N),
                             len(mesh.points))
        # bottom (y = 0) rotated about the edge x = 0, y = 0 (the z axis): w_bottom = -theta x
        on_bottom = np.zeros(len(mesh.points), bool)
        on_bottom[mesh.face_vertices["bottom"]] = True
        u = np.zeros_like(mesh.points)
        u[on_bottom, 1] = 1e-3 * mesh.points[on_bottom, 0]
        q = u.ravel()
        e = q @ (K @ q)
        if loaded:
            assert e > 1e-6 * abs(K).max() * (q @ q)
        else:
            assert abs(e) < ROUNDOFF * abs(K).max() * (q @ q)
