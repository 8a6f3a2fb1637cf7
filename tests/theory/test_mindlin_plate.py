"""The shear-deformable plate reference (satsim.theory.mindlin_plate) against exact solutions,
and the laminate's transverse shear stiffness against its closed-form limits (issue 27)."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.modelgen import laminate as lam
from satsim.scenario.ranges import ALLOW_KEY
from satsim.scenario.schema import Core, Laminate, Ply
from satsim.theory import mindlin_plate as mp
from satsim.theory import plate as theory
from satsim.theory.convergence import fitted_order

#: A held-out sandwich: 0.8 x 0.6 m, 20 kg, the paper's laminate (its S from the thin-face
#: formula, independent of the Whitney integral the model uses).
A, B, MASS = 0.8, 0.6, 20.0
PAPER = Laminate()
#: The converged reference vs the exact SS series: Richardson of 32/48 elements (measured
#: 6e-6 relative on the 1 m plate).
EXACT_RTOL = 1e-4
#: Kirchhoff limit (S x 1e6) at 32 elements across vs Navier / Ritz: the element has no shear
#: locking (a locking element is tens of % stiff there); measured within 0.52 %.
KIRCHHOFF_RTOL = 0.008


def sandwich(a=A, b=B, mass=MASS, scale=1.0) -> mp.MindlinPlate:
    shell = lam.equivalent_shell(PAPER)
    sx, sz = lam.core_shear_stiffness(PAPER)
    return mp.MindlinPlate(a, b, mp.isotropic_d(shell.bending, shell.poisson), scale * sx,
                           scale * sz, mass / (a * b))


def test_simply_supported_converges_to_the_exact_sandwich_series():
    p = sandwich()
    shell = lam.equivalent_shell(PAPER)
    _, mn = theory.navier_frequencies(A, B, shell.bending, p.rho_h, 6)
    exact = np.sort(theory.ss_sandwich_frequencies(A, B, shell.bending, shell.poisson, p.rho_h,
                                                   p.shear_x, p.shear_z, mn))
    got = mp.converged_frequencies(p, ("ss_hard",) * 4, meshes=(16, 32, 48))
    np.testing.assert_allclose(got, exact, rtol=EXACT_RTOL)
    errors = [np.max(np.abs(mp.frequencies(p, n, round(n * B / A), ("ss_hard",) * 4) / exact - 1))
              for n in (8, 16, 32)]
    assert 1.8 < fitted_order(np.array([1 / 8, 1 / 16, 1 / 32]), np.array(errors)) < 2.2


@pytest.mark.parametrize("edge", ["ss_hard", "clamped", "free"])
def test_stiff_shear_is_the_kirchhoff_plate(edge):
    p = sandwich(scale=1e6)
    shell = lam.equivalent_shell(PAPER)
    boundary = {"ss_hard": "simply_supported", "clamped": "clamped", "free": "free"}[edge]
    ref = theory.kirchhoff_frequencies(A, B, shell.bending, shell.poisson, p.rho_h,
                                       boundary=boundary)
    got = mp.frequencies(p, 32, 24, (edge,) * 4, skip_below_hz=1.0 if edge == "free" else None)
    np.testing.assert_allclose(got, ref, rtol=KIRCHHOFF_RTOL)


def test_core_shear_lowers_every_mode_and_soft_support_lowers_it_further():
    p = sandwich()
    hard = mp.frequencies(p, 24, 18, ("ss_hard",) * 4)
    soft = mp.frequencies(p, 24, 18, ("ss_soft",) * 4)
    kirchhoff = mp.frequencies(sandwich(scale=1e6), 24, 18, ("ss_hard",) * 4)
    assert np.all(soft < hard) and np.all(hard < kirchhoff)
    clamped = mp.frequencies(p, 24, 18, ("clamped",) * 4)
    assert np.all(clamped > hard)


def test_free_plate_has_three_rigid_modes():
    f = mp.frequencies(sandwich(), 16, 12, ("free",) * 4, count=4)
    assert np.all(np.abs(f[:3]) < 1e-2) and f[3] > 10.0


def test_point_springs_on_a_rigid_plate_bounce_at_sqrt_k_over_m():
    # A very stiff plate (D x 1e6) on four corner springs: the bounce mode is sqrt(4 k / M).
    p = sandwich(scale=1e6)
    stiff = mp.MindlinPlate(p.a, p.b, p.D * 1e6, p.shear_x, p.shear_z, p.rho_h)
    k = 1e4
    springs = [(0.0, 0.0, k), (A, 0.0, k), (A, B, k), (0.0, B, k)]
    f = mp.frequencies(stiff, 8, 6, ("free",) * 4, count=1, springs=springs)
    assert f[0] == pytest.approx(np.sqrt(4 * k / MASS) / (2 * np.pi), rel=1e-6)


# ---------------------------------------------------------------- laminate transverse shear


def test_homogeneous_plate_has_five_sixths_g_t():
    g = 80e9
    steel = Ply(e1=200e9, e2=200e9, g12=g, g13=g, g23=g, nu12=0.3, density=8000.0,
                thickness=0.02)
    solid = Laminate(ply=steel, face_layup_deg=[0.0], core=Core(thickness=1e-12, density=1e-6))
    sx, sz = lam.transverse_shear_stiffness(solid)
    assert sx == pytest.approx(5 / 6 * g * 0.04, rel=1e-6)
    assert sz == pytest.approx(5 / 6 * g * 0.04, rel=1e-6)


def test_thin_faces_give_the_sandwich_formula_along_the_ribbon():
    # thin faces on a core without in-plane stiffness of its own
    thin = Laminate(ply=Ply(thickness=1e-5), face_layup_deg=[0.0],
                    core=Core.model_validate({"e1": 1.0, "e2": 1.0, "g12": 0.4},  # ~0 Pa
                                             context={ALLOW_KEY: True}))
    sx, sz = lam.transverse_shear_stiffness(thin)
    d = lam.face_centroid_distance(thin)
    assert sx == pytest.approx(thin.core.g13 * d**2 / thin.core.thickness, rel=1e-3)
    assert sz == pytest.approx(thin.core.g23 * d**2 / thin.core.thickness, rel=1e-3)
    turned = thin.model_copy(update={"core": thin.core.model_copy(update={"ribbon": "z"})})
    assert lam.transverse_shear_stiffness(turned) == pytest.approx((sz, sx), rel=1e-9)
    assert lam.core_shear_stiffness(turned) == pytest.approx(lam.core_shear_stiffness(thin)[::-1])


def test_paper_sandwich_shear_and_rotary_inertia():
    # The paper's faces are 0.6 mm on a 28.8 mm core: within 2 % of the thin-face values
    # (2.215e6, 3.322e6 N/m), the +-45/90 plies' bending moduli shifting the shear flow.
    sx, sz = lam.transverse_shear_stiffness(PAPER)
    tx, tz = lam.core_shear_stiffness(PAPER)
    assert sx == pytest.approx(tx, rel=0.02) and sz == pytest.approx(tz, rel=0.02)
    # int rho y^2: the faces at +-d/2 (parallel axes) and the core's rho t_c^3 / 12
    faces = 2 * 4 * 0.15e-3 * 1600.0 * (lam.face_centroid_distance(PAPER) / 2) ** 2
    core = 42.0 * 28.8e-3**3 / 12
    assert lam.rotary_inertia(PAPER) == pytest.approx(faces + core, rel=0.01)
