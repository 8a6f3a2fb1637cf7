"""satsim.theory.laminate_clt, the references' own lamination theory, against textbook
identities and against satsim.modelgen.laminate (two routes to the same numbers: an error in
either shows)."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.modelgen import laminate as lam
from satsim.scenario.schema import Core, Laminate, Ply
from satsim.theory import laminate_clt as clt

PAPER = Laminate()
#: Held-out laminates: a thicker unbalanced-looking face (but symmetric), a solid plate.
OTHERS = [
    Laminate(face_layup_deg=[30, -60, 0], ply=Ply(thickness=0.2e-3),
             core=Core(thickness=12e-3, g13=0.2e9, g23=0.09e9)),
    Laminate(face_layup_deg=[0, 90, 0, 90],
             core=Core(thickness=1e-6, g13=4.8e9, g23=4.8e9, density=1600.0)),
]


def test_a_quasi_isotropic_face_is_isotropic_in_plane():
    """[0/45/-45/90]s of any ply: A11 = A22, A66 = (A11 - A12) / 2, A16 = A26 = 0 (the
    textbook property of a pi/4 layup)."""
    face = [clt.CltLayer(clt.qbar(160e9, 9e9, 8e9, 0.3, a), k * 1e-4, (k + 1) * 1e-4, (1, 1))
            for k, a in enumerate([0, 45, -45, 90, 90, -45, 45, 0])]
    A, _, _ = clt.abd(face)
    assert A[0, 0] == pytest.approx(A[1, 1], rel=1e-12)
    assert A[2, 2] == pytest.approx(0.5 * (A[0, 0] - A[0, 1]), rel=1e-12)
    assert abs(A[0, 2]) < 1e-12 * A[0, 0] and abs(A[1, 2]) < 1e-12 * A[0, 0]


def test_an_isotropic_layer_gives_the_plate_formulas():
    e, nu, t = 70e9, 0.33, 2e-3
    layer = [clt.CltLayer(clt.qbar(e, e, e / (2 * (1 + nu)), nu, 17.0), -t / 2, t / 2,
                          (26e9, 26e9))]
    A, B, D = clt.abd(layer)
    assert D[0, 0] == pytest.approx(e * t**3 / (12 * (1 - nu**2)), rel=1e-12)
    assert A[0, 0] == pytest.approx(e * t / (1 - nu**2), rel=1e-12)
    assert np.abs(B).max() < 1e-6
    assert clt.isotropic_part(D) == pytest.approx((D[0, 0], nu), rel=1e-12)


def test_thin_faces_give_the_sandwich_shear_formula():
    """S -> G_c d^2 / t_c as the faces thin, the gap shrinking with the face thickness (the
    paper's 4 x 0.15 mm faces on 28.8 mm: 1.7 %; plies 10x thinner: ten times less)."""
    gaps = []
    for t_ply in (0.15e-3, 0.015e-3):
        thin = PAPER.model_copy(update={"ply": PAPER.ply.model_copy(update={"thickness": t_ply})})
        d = thin.core.thickness + 4 * t_ply
        s_x, s_z = clt.transverse_shear(thin)
        gaps.append([s / (g * d**2 / thin.core.thickness) - 1
                     for s, g in ((s_x, thin.core.g13), (s_z, thin.core.g23))])
    gaps = np.abs(gaps)
    assert np.all(gaps[0] < 0.02) and np.all(gaps[1] < 0.002)
    np.testing.assert_allclose(gaps[1] / gaps[0], 0.1, rtol=0.1)


@pytest.mark.parametrize("laminate", [PAPER, *OTHERS], ids=["paper", "thin_core", "solid"])
def test_the_generator_laminate_agrees_with_the_references(laminate):
    """modelgen.laminate (Q rotation, closed-form moments, Tsai-Pagano invariants, Whitney
    with Gauss points) and this module (compliance rotation, quadrature, numerical angle
    average, Simpson) give the same numbers."""
    A, B, D = lam.laminate_abd(laminate)
    A2, B2, D2 = clt.abd(clt.stack(laminate))
    np.testing.assert_allclose(A2, A, rtol=1e-10, atol=1e-10 * np.abs(A).max())
    np.testing.assert_allclose(D2, D, rtol=1e-10, atol=1e-10 * np.abs(D).max())
    np.testing.assert_allclose(B2, B, atol=1e-10 * np.abs(A).max() * 1e-3)  # symmetric: 0
    mine, theirs = clt.equivalent_shell(laminate), lam.equivalent_shell(laminate)
    assert mine.bending == pytest.approx(theirs.bending, rel=1e-10)
    assert mine.poisson == pytest.approx(theirs.poisson, rel=1e-10)
    assert mine.membrane == pytest.approx(theirs.membrane, rel=1e-10)
    assert mine.mass_per_area == pytest.approx(theirs.mass_per_area, rel=1e-12)
    np.testing.assert_allclose(clt.transverse_shear(laminate),
                               lam.transverse_shear_stiffness(laminate), rtol=1e-8)
    assert clt.rotary_inertia(laminate) == pytest.approx(lam.rotary_inertia(laminate), rel=1e-10)
