"""End-corrected vertex masses along free edges (satsim.modelgen.plate_mesh.end_corrected_masses).

References are closed forms and an independent plate solution: integrals of smooth fields over
the unit square (quadrature order of the vertex masses), and the Kirchhoff modes of free and
cantilevered square plates by Legendre-Ritz (satsim.theory.plate.ritz_modes), against
satsim's bending operator on the face lattice with lumped and with end-corrected masses (numpy
only, no MuJoCo).
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from satsim.modelgen.bending import bending_terms, stiffness_matrix
from satsim.modelgen.box_mesh import box_mesh, face_lattice
from satsim.modelgen.plate_mesh import end_corrected_masses, lumped_masses
from satsim.theory.convergence import fitted_order
from satsim.theory.plate import ritz_modes

#: (row bases, row spacings) of the unit face at about 12, 24 and 48 cells.
MESHES = ((13, 14), (25, 28), (49, 56))
ALL_EDGES = [(0, 0.0), (0, 1.0), (1, 0.0), (1, 1.0)]
#: Across the rows (edges v = 0, 1) the corrected rule's end error is O(h^3): fitted order
#: 2.9-3.0 measured (lumped: 2.0).
ROW_EDGE_ORDER = 2.7
#: Across the row ends (u = 0, 1: half-offset columns) the column scaling leaves an O(h^2)
#: term (rows alternate between the columns, docs/cube.md), with a constant 9x smaller than
#: lumped masses' (measured 0.11 of lumped's error at every mesh).
ROW_END_ERROR_RATIO = 0.2
#: Free and cantilevered square plates at 12 cells: first ten modes within 0.95-1.3 % of Ritz
#: with end-corrected masses, 2.2-2.8 % low with lumped ones (measured).
CORRECTED_MODES_RTOL = 0.015
LUMPED_WORST_AT_LEAST = 0.02


def unit_face(mesh):
    V, T, _ = face_lattice(1.0, *mesh)
    return V, T, lumped_masses(V, T, 1.0)


def quadrature_error(V, m, f, exact):
    return abs(float(m @ f(V[:, 0], V[:, 1])) - exact)


def test_mass_is_kept_and_masses_stay_positive():
    for mesh in MESHES:
        V, _, m = unit_face(mesh)
        mc = end_corrected_masses(V, m, ALL_EDGES)
        assert mc.sum() == pytest.approx(m.sum(), rel=1e-13)
        assert mc.min() > 0.5 * m.min()
        np.testing.assert_array_equal(end_corrected_masses(V, m, []), m)
        inner = np.all((V > 0.2) & (V < 0.8), axis=1)
        np.testing.assert_array_equal(mc[inner], m[inner])  # only the edge strips move


def test_across_row_edges_the_end_error_is_third_order():
    h = 1.0 / np.array([n for _, n in MESHES], float)
    f = lambda x, z: np.exp(z) * (1.0 + 0.0 * x)  # noqa: E731 (slope at both row edges)
    err, lumped = [], []
    for mesh in MESHES:
        V, _, m = unit_face(mesh)
        err.append(quadrature_error(V, end_corrected_masses(V, m, ALL_EDGES), f, np.e - 1))
        lumped.append(quadrature_error(V, m, f, np.e - 1))
    assert fitted_order(h, np.array(lumped)) < 2.2
    assert fitted_order(h, np.array(err)) > ROW_EDGE_ORDER


def test_across_row_ends_the_error_is_much_smaller_than_lumped():
    f = lambda x, z: np.exp(x) * np.cos(0.5 * z)  # noqa: E731
    exact = (np.e - 1) * 2 * np.sin(0.5)
    for mesh in MESHES:
        V, _, m = unit_face(mesh)
        got = quadrature_error(V, end_corrected_masses(V, m, ALL_EDGES), f, exact)
        assert got < ROW_END_ERROR_RATIO * quadrature_error(V, m, f, exact), mesh


def test_a_layered_mesh_is_required():
    V, _, m = unit_face(MESHES[0])
    V = V.copy()
    V[np.argmin(np.abs(V[:, 1] - 1.0 / 14) + np.abs(V[:, 0] - 0.5)), 1] += 0.3 / 14
    with pytest.raises(ValueError, match="uniform layers"):
        end_corrected_masses(V, m, [(1, 0.0)])


def test_box_faces_are_corrected_only_along_free_edges():
    rigid = box_mesh(1.0, 8, 10.0)
    elastic = box_mesh(1.0, 8, 10.0, separate=("bottom",))
    assert elastic.mass.sum() == pytest.approx(rigid.mass.sum(), rel=1e-13)
    top = rigid.face_vertices["top"]
    np.testing.assert_allclose(elastic.mass[elastic.face_vertices["top"]], rigid.mass[top],
                               rtol=1e-13)  # no free edge on the top face
    V, T, _ = face_lattice(1.0, rigid.counts[0], rigid.counts[2])
    lumped = lumped_masses(V, T, 10.0)
    bottom = elastic.mass[elastic.face_vertices["bottom"]]
    np.testing.assert_allclose(bottom, end_corrected_masses(V, lumped, ALL_EDGES), rtol=1e-13)


def plate_frequencies(mesh, edges, *, corrected: bool, count: int = 10) -> np.ndarray:
    """Lowest elastic bending frequencies (Hz) of the unit square, D = rho_h = 1, nu = 0.3;
    edges at (x = 0, x = 1, z = 0, z = 1) "free" or "clamped"."""
    V, T, m = unit_face(mesh)
    P = np.column_stack([V[:, 0], np.zeros(len(V)), V[:, 1]])
    on = [V[:, 0] < 1e-9, V[:, 0] > 1 - 1e-9, V[:, 1] < 1e-9, V[:, 1] > 1 - 1e-9]
    pinned = np.zeros(len(V), bool)
    clamped = set()
    for e, mask in zip(edges, on):
        if e == "clamped":
            pinned |= mask
            for tri in T:
                for a in range(3):
                    i, j = int(tri[a]), int(tri[(a + 1) % 3])
                    if mask[i] and mask[j]:
                        clamped.add((min(i, j), max(i, j)))
    if corrected:
        m = end_corrected_masses(V, m, [ln for ln, e in zip(ALL_EDGES, edges) if e == "free"])
    terms = bending_terms(P, T, bending=1.0, poisson=0.3, pinned=pinned,
                          clamped=frozenset(clamped))
    w = 3 * np.arange(len(V)) + 1
    K = stiffness_matrix(terms, len(V)).toarray()[np.ix_(w, w)][np.ix_(~pinned, ~pinned)]
    lam = scipy.linalg.eigh(K, np.diag(m[~pinned]), eigvals_only=True)
    skip = 3 if all(e == "free" for e in edges) else 0
    return np.sqrt(np.clip(lam[skip:skip + count], 0, None)) / (2 * np.pi)


@pytest.mark.parametrize("edges", [("free",) * 4, ("clamped", "free", "free", "free"),
                                   ("free", "free", "clamped", "free")])
def test_free_edged_plates_converge_with_end_corrected_masses(edges):
    skip = 3 if all(e == "free" for e in edges) else 0
    ref = ritz_modes(1.0, 1.0, 1.0, 1.0, edges=edges, nu=0.3, order=20,
                     count=10 + skip).frequencies_hz[skip:]
    got = plate_frequencies(MESHES[0], edges, corrected=True)
    lumped = plate_frequencies(MESHES[0], edges, corrected=False)
    np.testing.assert_allclose(got, ref, rtol=CORRECTED_MODES_RTOL)
    assert np.max(np.abs(lumped / ref - 1)) > LUMPED_WORST_AT_LEAST
