"""Kirchhoff plate references: Navier series, Leissa's tables, a Legendre Rayleigh-Ritz solver,
rigid-body modes on edge springs and the sandwich transverse-shear correction.

Pure numpy/scipy, no MuJoCo: these are the oracles the MuJoCo flex plate is tested against.
Plate coordinates: x in [0, a], z in [0, b], deflection w along the normal. Units SI, Hz.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from numpy.polynomial import legendre as npleg
from numpy.polynomial import polynomial as nppoly

#: Leissa, Vibration of Plates (NASA SP-160, 1969): square plate, all edges clamped,
#: omega a^2 sqrt(rho_h / D), first six modes (Table 4.20 / reference.md §4).
LEISSA_CLAMPED_SQUARE = (35.99, 73.41, 73.41, 108.27, 131.64, 132.24)
#: Leissa (SP-160, Table 4.58): square plate, all edges free, nu = 0.3, first five flexible modes.
LEISSA_FREE_SQUARE_NU03 = (13.468, 19.596, 24.270, 34.801, 34.801)

#: Effective modal mass of the simply supported (1,1) mode as a fraction of the plate mass,
#: (int sin sin / sqrt(int sin^2 sin^2))^2 / (a b) = (8 / pi^2)^2 = 64 / pi^4.
SS11_EFFECTIVE_MASS_FRACTION = 64.0 / np.pi**4


# ------------------------------------------------------------------------ closed forms


def navier_frequencies(a: float, b: float, bending: float, rho_h: float, count: int = 6
                       ) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Simply supported rectangular plate: the lowest ``count`` Navier frequencies (Hz).

    f_mn = (pi / 2) ((m / a)^2 + (n / b)^2) sqrt(D / rho_h).

    Args:
      a, b: side lengths (m). bending: D (N m). rho_h: mass per area (kg/m^2).

    Returns:
      (count,) frequencies ascending and the (m, n) half-wave numbers of each.
    """
    top = count + 4
    table = sorted(((np.pi / 2) * ((m / a) ** 2 + (n / b) ** 2) * np.sqrt(bending / rho_h), m, n)
                   for m in range(1, top) for n in range(1, top))
    return np.array([t[0] for t in table[:count]]), [(t[1], t[2]) for t in table[:count]]


def frequency_from_parameter(omega_a2: float, a: float, bending: float, rho_h: float) -> float:
    """Hz from Leissa's nondimensional lambda = omega a^2 sqrt(rho_h / D)."""
    return omega_a2 / a**2 * np.sqrt(bending / rho_h) / (2 * np.pi)


def ss11_effective_mass(mass: float) -> float:
    """Effective mass (kg) of the SS (1,1) mode for base motion along the normal: 64/pi^4 M."""
    return SS11_EFFECTIVE_MASS_FRACTION * mass


# ----------------------------------------------------------------------- Rayleigh-Ritz

#: Edge condition -> power of the boundary factor (1 -+ xi)^p in the Ritz basis.
_EDGE_POWER = {"free": 0, "simply_supported": 1, "clamped": 2}


def _basis_1d(n: int, left: str, right: str, xq: np.ndarray) -> np.ndarray:
    """(3 x n x nq) values, 1st and 2nd derivatives of phi(xi) P_i(xi) on [-1, 1].

    phi = (1 + xi)^p_left (1 - xi)^p_right enforces w = 0 (p >= 1) and w' = 0 (p = 2) at
    the ends; free ends (p = 0) are natural boundary conditions of the energy.
    """
    phi = nppoly.polymul(nppoly.polypow([1.0, 1.0], _EDGE_POWER[left]),
                         nppoly.polypow([1.0, -1.0], _EDGE_POWER[right]))
    ph = [nppoly.polyval(xq, nppoly.polyder(phi, k)) if k <= len(phi) - 1 else 0 * xq
          for k in range(3)]
    out = np.zeros((3, n, xq.size))
    for i in range(n):
        c = np.zeros(i + 1)
        c[i] = 1.0
        p = [npleg.legval(xq, npleg.legder(c, k)) if k <= i else 0 * xq for k in range(3)]
        out[0, i] = ph[0] * p[0]
        out[1, i] = ph[1] * p[0] + ph[0] * p[1]
        out[2, i] = ph[2] * p[0] + 2 * ph[1] * p[1] + ph[0] * p[2]
    return out


@dataclass(frozen=True)
class RitzModes:
    """Rayleigh-Ritz plate modes.

    Attributes:
      frequencies_hz: (n,) ascending (rigid-body modes of a free plate come first, ~0).
      effective_mass_kg: (n,) (int w rho_h dA)^2 / int w^2 rho_h dA per mode.
    """

    frequencies_hz: np.ndarray
    effective_mass_kg: np.ndarray


def ritz_modes(a: float, b: float, D: np.ndarray | float, rho_h: float, *,
               edges: tuple[str, str, str, str], nu: float | None = None, order: int = 14,
               count: int = 12, springs: np.ndarray | None = None) -> RitzModes:
    """Kirchhoff plate modes by Rayleigh-Ritz with Legendre polynomials times boundary factors.

    Args:
      a, b: sides along x and z (m).
      D: (3 x 3) bending stiffness matrix (N m, Voigt 11, 22, 12 with engineering twist),
        or a scalar isotropic D together with ``nu``.
      rho_h: mass per area (kg/m^2).
      edges: conditions at (x = 0, x = a, z = 0, z = b), each "free", "simply_supported" or
        "clamped".
      order: polynomials per direction (basis size order^2). 14 gives the clamped square to
        1e-4 of Leissa's values (see tests).
      count: modes returned.
      springs: optional (n x 3) rows (x, z, k): point springs (N/m) to the ground acting on
        the deflection, e.g. the plate-normal edge springs of an elastic boundary.
    """
    if np.ndim(D) == 0:
        if nu is None:
            raise ValueError("ritz_modes: a scalar D needs nu")
        d = float(D)
        D = d * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]])
    D = np.asarray(D, dtype=float)
    xq, wq = npleg.leggauss(order + 8)
    bx = _basis_1d(order, edges[0], edges[1], xq)
    bz = _basis_1d(order, edges[2], edges[3], xq)

    def gram(basis, p, q):
        return (basis[p] * wq) @ basis[q].T

    # curvature component k: (derivative order in x, in z, scale)
    comps = [(2, 0, (2 / a) ** 2), (0, 2, (2 / b) ** 2), (1, 1, 2 * (2 / a) * (2 / b))]
    K = np.zeros((order * order, order * order))
    for p, (px, pz, sp) in enumerate(comps):
        for q, (qx, qz, sq) in enumerate(comps):
            if D[p, q] != 0.0:
                K += D[p, q] * sp * sq * np.kron(gram(bx, px, qx), gram(bz, pz, qz))
    jac = a * b / 4
    K *= jac
    M = rho_h * jac * np.kron(gram(bx, 0, 0), gram(bz, 0, 0))
    if springs is not None:
        for x, z, k in np.asarray(springs, float).reshape(-1, 3):
            fx = _basis_1d(order, edges[0], edges[1], np.array([2 * x / a - 1]))[0, :, 0]
            fz = _basis_1d(order, edges[2], edges[3], np.array([2 * z / b - 1]))[0, :, 0]
            phi = np.kron(fx, fz)
            K += k * np.outer(phi, phi)
    K = 0.5 * (K + K.T)
    lam, vec = scipy.linalg.eigh(K, M, subset_by_index=[0, min(count, K.shape[0]) - 1])
    ones = rho_h * jac * np.kron(bx[0] @ wq, bz[0] @ wq)  # int f_i g_j rho_h dA
    gamma = vec.T @ ones  # vec is M-normalised
    return RitzModes(frequencies_hz=np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi),
                     effective_mass_kg=gamma**2)


def kirchhoff_frequencies(a: float, b: float, bending: float, nu: float, rho_h: float, *,
                          boundary: str, count: int = 6, order: int = 14) -> np.ndarray:
    """(count,) lowest bending frequencies (Hz) of an isotropic Kirchhoff plate.

    ``boundary``: "simply_supported" (Navier, exact), "clamped" (Ritz) or "free" (Ritz, the
    three rigid-body modes dropped).
    """
    if boundary == "simply_supported":
        return navier_frequencies(a, b, bending, rho_h, count)[0]
    if boundary not in ("clamped", "free"):
        raise ValueError(f"boundary {boundary!r}: allowed are simply_supported, clamped, free")
    skip = 3 if boundary == "free" else 0
    r = ritz_modes(a, b, bending, rho_h, edges=(boundary,) * 4, nu=nu, order=order,
                   count=count + skip)
    return r.frequencies_hz[skip:]


# ------------------------------------------------------------------ transverse shear


def shear_corrected(f_kirchhoff_hz: np.ndarray, f_shear_hz: np.ndarray) -> np.ndarray:
    """1 / f^2 = 1 / f_K^2 + 1 / f_S^2 (Dunkerley-type combination of bending and core shear)."""
    fk, fs = np.asarray(f_kirchhoff_hz, float), np.asarray(f_shear_hz, float)
    return 1.0 / np.sqrt(1.0 / fk**2 + 1.0 / fs**2)


def ss_shear_frequencies(a: float, b: float, modes: list[tuple[int, int]], shear_xz: float,
                         shear_yz: float, rho_h: float) -> np.ndarray:
    """Pure-shear frequencies f_S (Hz) of SS sandwich modes (m, n).

    For w = sin(m pi x / a) sin(n pi z / b) with rigid faces in bending and a shear-flexible
    core, rho_h omega_S^2 = S_x (m pi / a)^2 + S_z (n pi / b)^2, S = G_c d^2 / t_c (N/m).
    Combined with :func:`shear_corrected` this is the exact sandwich (Mindlin-type, thin faces)
    frequency of the SS plate without rotary inertia.
    """
    out = [np.sqrt((shear_xz * (m * np.pi / a) ** 2 + shear_yz * (n * np.pi / b) ** 2) / rho_h)
           for m, n in modes]
    return np.array(out) / (2 * np.pi)


def ss_sandwich_frequencies(a: float, b: float, bending: float, nu: float, rho_h: float,
                            shear_xz: float, shear_yz: float, modes: list[tuple[int, int]]
                            ) -> np.ndarray:
    """Exact SS frequencies (Hz) of a first-order shear (Mindlin) plate, rotary inertia neglected.

    Isotropic bending D, nu; transverse shear stiffness S_xz, S_yz (N/m; for a thin-face
    sandwich S = G_c d^2 / t_c). For w = W sin(alpha x) sin(beta z) and rotations
    psi_x = X cos sin, psi_z = Z sin cos the moment equations give X, Z per unit W and the shear
    equation gives omega^2. With S_xz = S_yz this is exactly :func:`shear_corrected` of the
    Navier and pure-shear frequencies.
    """
    out = []
    for m, n in modes:
        al, be = m * np.pi / a, n * np.pi / b
        # [Kxx Kxz; Kxz Kzz] [X; Z] = -W [S_x al; S_z be]
        kxx = bending * (al**2 + 0.5 * (1 - nu) * be**2) + shear_xz
        kzz = bending * (be**2 + 0.5 * (1 - nu) * al**2) + shear_yz
        kxz = bending * 0.5 * (1 + nu) * al * be
        X, Z = np.linalg.solve([[kxx, kxz], [kxz, kzz]], [-shear_xz * al, -shear_yz * be])
        w2 = (shear_xz * (al**2 + al * X) + shear_yz * (be**2 + be * Z)) / rho_h
        out.append(np.sqrt(w2) / (2 * np.pi))
    return np.array(out)


def ss_shear_corrected_frequencies(a: float, b: float, bending: float, rho_h: float,
                                   shear_xz: float, shear_yz: float, count: int = 6
                                   ) -> tuple[np.ndarray, np.ndarray, list[tuple[int, int]]]:
    """SS sandwich plate: (Kirchhoff f_K, shear-corrected f, (m, n)) for the lowest modes,
    ordered by their Kirchhoff frequency; the correction by :func:`shear_corrected`."""
    fk, mn = navier_frequencies(a, b, bending, rho_h, count)
    fs = ss_shear_frequencies(a, b, mn, shear_xz, shear_yz, rho_h)
    return fk, shear_corrected(fk, fs), mn


def shear_frequency_estimate(f_kirchhoff_hz: np.ndarray, bending: float, rho_h: float,
                             shear: float) -> np.ndarray:
    """Pure-shear frequency of any Kirchhoff mode from its wavenumber (Hz).

    A Kirchhoff mode at omega_K has an effective squared wavenumber k^2 = omega_K sqrt(rho_h/D)
    (exact for SS modes, where rho_h omega_K^2 = D k^4), and the core's shear gives
    rho_h omega_S^2 = S k^2. Used for clamped and free modes, where it is an estimate.
    """
    wk = 2 * np.pi * np.asarray(f_kirchhoff_hz, float)
    k2 = wk * np.sqrt(rho_h / bending)
    return np.sqrt(shear * k2 / rho_h) / (2 * np.pi)


# ----------------------------------------------------------- rigid plate on edge springs


def rigid_plate_on_springs(a: float, b: float, mass: float, points: np.ndarray,
                           k_normal: np.ndarray, k_x: np.ndarray, k_z: np.ndarray) -> dict:
    """Natural frequencies (Hz) of a rigid uniform rectangular plate on point springs.

    Args:
      a, b, mass: plate sides (m) and total mass (kg), uniform.
      points: (n x 2) spring attachment points (x, z) in plate coordinates.
      k_normal, k_x, k_z: (n,) stiffness of the normal (y), x and z springs at each point (N/m).

    Returns a dict with 'normal' (3,: bounce and two rockings, coupled when the springs are not
    symmetric) and 'inplane' (3,: x, z translation and in-plane rotation), each ascending.
    Small-motion stiffness about the plate centre; rotary inertias M a^2/12, M b^2/12,
    M (a^2 + b^2)/12.
    """
    p = np.asarray(points, float) - [a / 2, b / 2]
    kn, kx, kz = (np.asarray(k, float) for k in (k_normal, k_x, k_z))
    x, z = p[:, 0], p[:, 1]
    # normal: q = (w, rot_x (dw/dz slope), rot_z (dw/dx slope)); w_i = w + z_i tx + x_i tz
    Jn = np.stack([np.ones_like(x), z, x], axis=1)
    Kn = Jn.T @ (kn[:, None] * Jn)
    Mn = np.diag([mass, mass * b**2 / 12, mass * a**2 / 12])
    # in-plane: q = (u_x, u_z, theta about y); u_x,i = u_x + z_i theta, u_z,i = u_z - x_i theta
    Jx = np.stack([np.ones_like(x), 0 * x, z], axis=1)
    Jz = np.stack([0 * x, np.ones_like(x), -x], axis=1)
    Ki = Jx.T @ (kx[:, None] * Jx) + Jz.T @ (kz[:, None] * Jz)
    Mi = np.diag([mass, mass, mass * (a**2 + b**2) / 12])
    fn = np.sqrt(np.clip(scipy.linalg.eigh(Kn, Mn, eigvals_only=True), 0, None)) / (2 * np.pi)
    fi = np.sqrt(np.clip(scipy.linalg.eigh(Ki, Mi, eigvals_only=True), 0, None)) / (2 * np.pi)
    return {"normal": fn, "inplane": fi}


def bounce_frequency(total_stiffness: float, mass: float) -> float:
    """sqrt(K / M) / 2 pi (Hz): the normal translation of a rigid plate on its springs."""
    return float(np.sqrt(total_stiffness / mass) / (2 * np.pi))
