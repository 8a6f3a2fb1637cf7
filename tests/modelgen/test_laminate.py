"""Classical lamination theory and the equivalent isotropic shell (satsim.modelgen.laminate)."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.modelgen import laminate as lam
from satsim.scenario.schema import Core, Laminate, Ply

#: Round-off only: every check below is an identity of exact arithmetic.
EXACT_RTOL = 1e-12


def isotropic_laminate(E: float, nu: float, rho: float, ply_t: float, core_t: float,
                       plies: int = 2) -> Laminate:
    """Faces and core all of one isotropic material: the stack is one homogeneous layer."""
    G = E / (2 * (1 + nu))
    ply = Ply(e1=E, e2=E, g12=G, g13=G, g23=G, nu12=nu, density=rho, thickness=ply_t)
    core = Core(e1=E, e2=E, g12=G, g13=G, g23=G, nu12=nu, density=rho, thickness=core_t)
    return Laminate(ply=ply, core=core, face_layup_deg=[0.0] * plies)


def test_qbar_matches_textbook_formulas():
    # Jones, Mechanics of Composite Materials, eq. 2.85, written out term by term.
    q = lam.reduced_stiffness(160e9, 9e9, 8e9, 0.36)
    Q11, Q22, Q12, Q66 = q[0, 0], q[1, 1], q[0, 1], q[2, 2]
    for deg in (0.0, 15.0, 30.0, 45.0, -45.0, 60.0, 90.0):
        c, s = np.cos(np.radians(deg)), np.sin(np.radians(deg))
        ref = np.array([
            [Q11 * c**4 + 2 * (Q12 + 2 * Q66) * s**2 * c**2 + Q22 * s**4,
             (Q11 + Q22 - 4 * Q66) * s**2 * c**2 + Q12 * (s**4 + c**4),
             (Q11 - Q12 - 2 * Q66) * s * c**3 + (Q12 - Q22 + 2 * Q66) * s**3 * c],
            [0, Q11 * s**4 + 2 * (Q12 + 2 * Q66) * s**2 * c**2 + Q22 * c**4,
             (Q11 - Q12 - 2 * Q66) * s**3 * c + (Q12 - Q22 + 2 * Q66) * s * c**3],
            [0, 0, (Q11 + Q22 - 2 * Q12 - 2 * Q66) * s**2 * c**2 + Q66 * (s**4 + c**4)],
        ])
        ref = np.triu(ref) + np.triu(ref, 1).T
        np.testing.assert_allclose(lam.rotate_stiffness(q, deg), ref, rtol=0, atol=1e-6 * Q11)


def test_reduced_stiffness_is_symmetric_and_uses_reciprocity():
    q = lam.reduced_stiffness(160e9, 9e9, 8e9, 0.36)
    nu21 = 0.36 * 9e9 / 160e9
    assert q[0, 1] == pytest.approx(nu21 * q[0, 0], rel=EXACT_RTOL)
    assert q[0, 1] == q[1, 0]


def test_symmetric_layups_have_no_coupling():
    for layup in ([0.0, 45.0, -45.0, 90.0], [30.0, -60.0, 15.0], [10.0]):
        A, B, _ = lam.laminate_abd(Laminate(face_layup_deg=layup))
        assert np.max(np.abs(B)) <= 1e-12 * np.max(np.abs(A)) * lam.thickness(Laminate())


def test_unsymmetric_stack_has_coupling():
    # A two-ply [0/90] stack (built directly, the schema always mirrors) must couple.
    ply = Ply()
    t = ply.thickness
    stack = [lam.Layer(lam.ply_qbar(ply, 0.0), -t, 0.0, ply.density, "0"),
             lam.Layer(lam.ply_qbar(ply, 90.0), 0.0, t, ply.density, "90")]
    _, B, _ = lam.abd(stack)
    assert abs(B[0, 0]) > 1e-3 * abs(lam.ply_qbar(ply, 0.0)[0, 0]) * t**2


def test_single_isotropic_layer_reduces_to_plate_formulas():
    E, nu, rho = 70e9, 0.33, 2700.0
    L = isotropic_laminate(E, nu, rho, ply_t=1e-3, core_t=4e-3, plies=3)
    t = 2 * 3 * 1e-3 + 4e-3
    A, _, D = lam.laminate_abd(L)
    np.testing.assert_allclose(np.diag(A), [E * t / (1 - nu**2)] * 2 + [E * t / (2 * (1 + nu))],
                               rtol=EXACT_RTOL)
    np.testing.assert_allclose(np.diag(D), [E * t**3 / (12 * (1 - nu**2))] * 2
                               + [E * t**3 / (24 * (1 + nu))], rtol=EXACT_RTOL)
    assert D[0, 1] == pytest.approx(nu * E * t**3 / (12 * (1 - nu**2)), rel=EXACT_RTOL)
    shell = lam.equivalent_shell(L)
    assert shell.young == pytest.approx(E, rel=EXACT_RTOL)
    assert shell.poisson == pytest.approx(nu, rel=EXACT_RTOL)
    assert shell.thickness == pytest.approx(t, rel=EXACT_RTOL)
    assert lam.mass_per_area(L) == pytest.approx(rho * t, rel=EXACT_RTOL)


def test_quasi_isotropic_faces_give_isotropic_membrane():
    # [0/45/-45/90] faces are quasi-isotropic in-plane (the core's own tiny, non-isotropic
    # in-plane stiffness is left out here: 850 N/m of shear against 2.9e7).
    faces = [layer for layer in lam.layers(Laminate()) if layer.name != "core"]
    A, _, _ = lam.abd(faces)
    assert A[0, 0] == pytest.approx(A[1, 1], rel=1e-12)
    assert A[2, 2] == pytest.approx((A[0, 0] - A[0, 1]) / 2, rel=1e-12)
    assert abs(A[0, 2]) < 1e-12 * A[0, 0] and abs(A[1, 2]) < 1e-12 * A[0, 0]


def test_sandwich_bending_is_parallel_axis_sum():
    # D = sum_k Qbar_k t_k (zc_k^2 + t_k^2 / 12): the same integral by the parallel-axis rule.
    L = Laminate()
    _, _, D = lam.laminate_abd(L)
    ref = sum(layer.qbar * (layer.z_top - layer.z_bottom)
              * (((layer.z_top + layer.z_bottom) / 2) ** 2 + (layer.z_top - layer.z_bottom) ** 2 / 12)
              for layer in lam.layers(L))
    np.testing.assert_allclose(D, ref, rtol=1e-12, atol=1e-12 * D[0, 0])
    # Thin-face sandwich estimate D ~ A_face d^2 / 2 within 5 % (the faces are 0.6 mm on 28.8 mm).
    A_face = sum(layer.qbar * (layer.z_top - layer.z_bottom)
                 for layer in lam.layers(L) if layer.name != "core") / 2
    d = lam.face_centroid_distance(L)
    assert D[0, 0] == pytest.approx(A_face[0, 0] * d**2 / 2, rel=0.05)


def test_paper_laminate_numbers():
    L = Laminate()
    # by hand: 8 plies x 0.15 mm x 1600 + 28.8 mm x 42
    assert lam.mass_per_area(L) == pytest.approx(8 * 0.15e-3 * 1600 + 28.8e-3 * 42, rel=1e-12)
    assert lam.thickness(L) == pytest.approx(0.030, rel=1e-12)
    d = 28.8e-3 + 4 * 0.15e-3
    sx, sz = lam.core_shear_stiffness(L)
    assert sx == pytest.approx(0.0738e9 * d**2 / 28.8e-3, rel=1e-12)
    assert sz == pytest.approx(0.1107e9 * d**2 / 28.8e-3, rel=1e-12)


def test_equivalent_shell_matches_membrane_and_bending():
    shell = lam.equivalent_shell(Laminate())
    A, _, D = lam.laminate_abd(Laminate())
    a_iso, _ = lam.isotropic_part(A)
    d_iso, nu_d = lam.isotropic_part(D)
    E, nu, t = shell.young, shell.poisson, shell.thickness
    assert E * t / (1 - nu**2) == pytest.approx(a_iso, rel=EXACT_RTOL)
    assert E * t**3 / (12 * (1 - nu**2)) == pytest.approx(d_iso, rel=EXACT_RTOL)
    assert nu == pytest.approx(nu_d, rel=EXACT_RTOL)
    # sandwich: t_eq = sqrt(12 D / A) ~ sqrt(3) d
    assert t == pytest.approx(np.sqrt(3) * lam.face_centroid_distance(Laminate()), rel=0.01)


def test_isotropic_part_is_rotation_average():
    q = lam.reduced_stiffness(160e9, 9e9, 8e9, 0.36)
    angles = np.linspace(0, 180, 721)[:-1]
    mean = np.mean([lam.rotate_stiffness(q, th) for th in angles], axis=0)
    s_iso, nu = lam.isotropic_part(q)
    assert mean[0, 0] == pytest.approx(s_iso, rel=1e-10)
    assert mean[0, 1] == pytest.approx(nu * s_iso, rel=1e-10)
    for th in (0.0, 20.0, 45.0):
        s2, nu2 = lam.isotropic_part(lam.rotate_stiffness(q, th))
        assert (s2, nu2) == pytest.approx((s_iso, nu), rel=1e-12)


def test_paper_laminate_bending_is_nearly_isotropic():
    o = lam.orthotropy(Laminate())
    # D11 and D22 differ by the 0 and 90 plies' lever arms: a few percent, D16/D26 < 1 %.
    assert 1.0 < o["D11"] < 1.03 and 0.97 < o["D22"] < 1.0
    assert abs(o["D16"]) < 0.01 and abs(o["D26"]) < 0.01


def test_nonstructural_mass():
    L = Laminate()
    assert lam.nonstructural_mass_per_area(L, 50.0, 1.0) == pytest.approx(
        50.0 - lam.mass_per_area(L), rel=1e-12)
    with pytest.raises(ValueError, match=r"plate mass 1 kg is below the laminate's own mass "
                                         r"3\.1296 kg for 1 m\^2"):
        lam.nonstructural_mass_per_area(L, 1.0, 1.0)
