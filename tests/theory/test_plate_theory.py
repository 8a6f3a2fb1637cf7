"""Plate theory references (satsim.theory.plate) against published and closed-form values."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.theory import plate as P

#: Leissa's clamped and free square values come from his own few-term Ritz solutions, printed
#: to 4-5 digits; they are upper bounds a converged Ritz solution may undercut by up to 0.05 %.
LEISSA_RTOL = 6e-4
#: Ritz with 14 Legendre terms per direction against an exact solution (Navier): converged to
#: ~1e-9 on the first six modes of near-square plates; a 3:1 plate's fifth mode (5 half-waves)
#: is converged to ~7e-7.
RITZ_RTOL = 1e-5


def lam(f_hz, a, D=1.0, rho_h=1.0):
    return 2 * np.pi * np.asarray(f_hz) * a**2 * np.sqrt(rho_h / D)


def test_navier_square_and_ordering():
    f, mn = P.navier_frequencies(1.0, 1.0, 1.0, 1.0, 6)
    assert mn[0] == (1, 1) and sorted(mn[1:3]) == [(1, 2), (2, 1)] and mn[3] == (2, 2)
    np.testing.assert_allclose(lam(f, 1.0), np.pi**2 * np.array([2, 5, 5, 8, 10, 10]), rtol=1e-14)


def test_ritz_reproduces_navier_on_rectangles():
    for a, b in ((0.6, 0.9), (1.4, 1.4), (2.0, 0.7)):
        r = P.ritz_modes(a, b, 3.0, 2.0, edges=("simply_supported",) * 4, nu=0.3, count=6)
        f_ref, _ = P.navier_frequencies(a, b, 3.0, 2.0, 6)
        np.testing.assert_allclose(r.frequencies_hz, f_ref, rtol=RITZ_RTOL)


def test_ritz_clamped_square_matches_leissa():
    f = P.kirchhoff_frequencies(1.0, 1.0, 1.0, 0.3, 1.0, boundary="clamped", count=6)
    np.testing.assert_allclose(lam(f, 1.0), P.LEISSA_CLAMPED_SQUARE, rtol=LEISSA_RTOL)
    # Ritz is an upper bound of the exact values; Leissa's is a coarser Ritz: ours must not exceed
    assert np.all(lam(f, 1.0) <= np.array(P.LEISSA_CLAMPED_SQUARE) * (1 + 1e-9))


def test_ritz_clamped_rectangles_match_literature():
    # Leissa (1969) Table 4.23 / Gorman: C-C-C-C, omega b^2 sqrt(rho_h/D), b the short side.
    for ratio, ref in ((1.5, 27.00), (2.0, 24.58)):
        f = P.kirchhoff_frequencies(ratio, 1.0, 1.0, 0.3, 1.0, boundary="clamped", count=1)
        assert lam(f[0], 1.0) == pytest.approx(ref, rel=LEISSA_RTOL)


def test_ritz_free_square_matches_leissa():
    f = P.kirchhoff_frequencies(1.0, 1.0, 1.0, 0.3, 1.0, boundary="free", count=5)
    np.testing.assert_allclose(lam(f, 1.0), P.LEISSA_FREE_SQUARE_NU03, rtol=LEISSA_RTOL)


def test_ritz_free_plate_depends_on_nu():
    # The twisting mode (w ~ xz) stores D (1 - nu) per unit twist^2: its frequency scales as
    # sqrt(1 - nu) to leading order; it must move with nu, the bending-only value must not.
    f03 = P.kirchhoff_frequencies(1.0, 1.0, 1.0, 0.3, 1.0, boundary="free", count=1)[0]
    fm = P.kirchhoff_frequencies(1.0, 1.0, 1.0, -1 / 3, 1.0, boundary="free", count=1)[0]
    assert fm / f03 == pytest.approx(np.sqrt((1 + 1 / 3) / 0.7), rel=0.05)


def test_ritz_converged():
    f14 = P.kirchhoff_frequencies(0.6, 0.9, 1.0, 0.3, 1.0, boundary="clamped", count=6, order=14)
    f10 = P.kirchhoff_frequencies(0.6, 0.9, 1.0, 0.3, 1.0, boundary="clamped", count=6, order=10)
    np.testing.assert_allclose(f10, f14, rtol=RITZ_RTOL)


def test_ss11_effective_mass():
    r = P.ritz_modes(0.6, 0.9, 1.0, 2.0, edges=("simply_supported",) * 4, nu=0.3, count=40)
    mass = 2.0 * 0.6 * 0.9
    assert r.effective_mass_kg[0] == pytest.approx(P.ss11_effective_mass(mass), rel=1e-8)
    assert P.SS11_EFFECTIVE_MASS_FRACTION == pytest.approx(0.657, abs=5e-4)


def test_free_plate_effective_masses_sum_to_mass():
    # Rigid translation lies in the basis of a free plate: its effective masses sum to M.
    r = P.ritz_modes(1.0, 0.7, 1.0, 3.0, edges=("free",) * 4, nu=0.3, count=10)
    assert r.effective_mass_kg.sum() == pytest.approx(3.0 * 0.7, rel=1e-10)


def test_shear_correction_equals_mindlin_for_isotropic_core_shear():
    # Independent oracle: the SS Mindlin (thin-face sandwich) mode solved as a 3x3 problem.
    a, b, D, nu, rho_h, S = 1.2, 0.8, 2.0e4, 0.29, 40.0, 2.5e6
    fk, fc, mn = P.ss_shear_corrected_frequencies(a, b, D, rho_h, S, S, count=6)
    fm = P.ss_sandwich_frequencies(a, b, D, nu, rho_h, S, S, mn)
    np.testing.assert_allclose(fc, fm, rtol=1e-12)
    assert np.all(fc < fk)
    # stiff core: Kirchhoff again
    fk2, fc2, _ = P.ss_shear_corrected_frequencies(a, b, D, rho_h, 1e15, 1e15, count=6)
    np.testing.assert_allclose(fc2, fk2, rtol=1e-8)


def test_dunkerley_vs_mindlin_for_orthotropic_core_shear():
    # Paper core: G13 = 0.0738 GPa, G23 = 0.1107 GPa. The closed-form combination stays within
    # 0.6 % of the exact Mindlin result on the first six modes of the 1 m, 50 kg plate.
    d, tc = 0.0294, 0.0288
    sx, sz = 0.0738e9 * d**2 / tc, 0.1107e9 * d**2 / tc
    _, fc, mn = P.ss_shear_corrected_frequencies(1.0, 1.0, 17805.9, 50.0, sx, sz, count=6)
    fm = P.ss_sandwich_frequencies(1.0, 1.0, 17805.9, 0.287, 50.0, sx, sz, mn)
    np.testing.assert_allclose(fc, fm, rtol=6e-3)


def test_shear_frequency_estimate_is_exact_for_ss_modes():
    a, b, D, rho_h, S = 1.0, 1.3, 1.5e4, 30.0, 3e6
    fk, mn = P.navier_frequencies(a, b, D, rho_h, 6)
    np.testing.assert_allclose(P.shear_frequency_estimate(fk, D, rho_h, S),
                               P.ss_shear_frequencies(a, b, mn, S, S, rho_h), rtol=1e-12)


def test_rigid_plate_on_springs():
    a, b, M = 0.8, 0.5, 20.0
    pts = np.array([[0, 0], [a, 0], [a, b], [0, b]], float)
    k = np.full(4, 1000.0)
    r = P.rigid_plate_on_springs(a, b, M, pts, k, k, k)
    # four equal corner springs: bounce sqrt(4k/M); rockings sqrt(4k (b/2)^2 / (M b^2/12)) =
    # sqrt(12 k / M) whatever the side
    wn = np.sqrt(np.array([4 * 1000 / M, 12 * 1000 / M, 12 * 1000 / M])) / (2 * np.pi)
    np.testing.assert_allclose(r["normal"], np.sort(wn), rtol=1e-12)
    # in-plane rotation: stiffness sum k (x_i^2 + z_i^2) = k (a^2 + b^2), inertia M (a^2 + b^2)/12
    rot = np.sqrt(1000 * (a**2 + b**2) / (M * (a**2 + b**2) / 12)) / (2 * np.pi)
    np.testing.assert_allclose(r["inplane"], np.sort([np.sqrt(4000 / M) / (2 * np.pi)] * 2
                                                     + [rot]), rtol=1e-12)
    assert P.bounce_frequency(4000.0, M) == pytest.approx(wn[0], rel=1e-14)
