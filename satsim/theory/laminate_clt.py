"""Classical lamination theory for the references, written apart from satsim.modelgen.laminate.

The model generator and the independent references (plate theory, the shell FE, the Mindlin
plate) need the same sandwich numbers: its bending stiffness D, membrane stiffness A, Poisson
ratio and transverse shear stiffness S. If both took them from one function, an error there
would cancel in every comparison. This module computes them by other routes:

- a ply's transformed stiffness Q-bar by rotating its *compliance* with the stress
  transformation (S-bar = T_s^T S T_s) and inverting, not by rotating Q;
- A, B, D by Gauss-Legendre quadrature of Q-bar(z) (1, z, z^2) through each layer;
- the isotropic part of A and D by averaging the rotated matrix over in-plane angles
  numerically (not the Tsai-Pagano invariants);
- the transverse shear stiffness per direction by the energy-consistent (Whitney) integral
  with the shear-stress shape Q(z) integrated numerically on a fine composite grid.

Inputs are read by attribute (a scenario ``Laminate``: ``ply``, ``core``, ``face_layup_deg``),
so this module imports nothing from satsim's model generation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Gauss-Legendre points per layer: exact for the quadratic z^2 moment.
_GAUSS = 3
#: In-plane angles averaged for the isotropic part (the rotated matrix is a trigonometric
#: polynomial of degree 4 in the angle: a uniform grid of more than 8 points averages it exactly).
_ANGLES = 24
#: Sub-intervals per layer for the shear-stress shape integral (Simpson).
_SHEAR_STEPS = 200


@dataclass(frozen=True)
class CltLayer:
    """One layer: Q-bar (3 x 3, Pa), through-thickness span (m from the mid-plane), in-plane
    transverse shear moduli (G_xz, G_yz) in plate axes (Pa), density (kg/m^3)."""

    qbar: np.ndarray
    z_bottom: float
    z_top: float
    shear: tuple[float, float]
    density: float = 0.0


def compliance(e1: float, e2: float, g12: float, nu12: float) -> np.ndarray:
    """(3 x 3) plane-stress compliance of an orthotropic layer in its axes (1/Pa)."""
    return np.array([[1.0 / e1, -nu12 / e1, 0.0],
                     [-nu12 / e1, 1.0 / e2, 0.0],
                     [0.0, 0.0, 1.0 / g12]])


def strain_rotation(angle_deg: float) -> np.ndarray:
    """(3 x 3) T_e: engineering strains in plate axes -> strains in axes turned by ``angle``."""
    t = np.radians(angle_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c * c, s * s, c * s],
                     [s * s, c * c, -c * s],
                     [-2 * c * s, 2 * c * s, c * c - s * s]])


def stress_rotation(angle_deg: float) -> np.ndarray:
    """(3 x 3) T_s: stresses in plate axes -> stresses in axes turned by ``angle``."""
    t = np.radians(angle_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c * c, s * s, 2 * c * s],
                     [s * s, c * c, -2 * c * s],
                     [-c * s, c * s, c * c - s * s]])


def qbar(e1: float, e2: float, g12: float, nu12: float, angle_deg: float) -> np.ndarray:
    """Q-bar (Pa) of a layer with its axis 1 at ``angle_deg`` from plate x: the inverse of the
    compliance in plate axes, S-bar = T_s^T S T_s (complementary energy is invariant)."""
    ts = stress_rotation(angle_deg)
    return np.linalg.inv(ts.T @ compliance(e1, e2, g12, nu12) @ ts)


def stack(laminate) -> list[CltLayer]:
    """Faces (``face_layup_deg`` from the outer surface in), core, mirrored faces; the core's
    axis 1 along plate ``core.ribbon``."""
    ply, core = laminate.ply, laminate.core

    def ply_layer(angle):
        c2, s2 = np.cos(np.radians(angle)) ** 2, np.sin(np.radians(angle)) ** 2
        return (qbar(ply.e1, ply.e2, ply.g12, ply.nu12, angle), ply.thickness,
                (ply.g13 * c2 + ply.g23 * s2, ply.g13 * s2 + ply.g23 * c2), ply.density)

    core_angle = 0.0 if getattr(core, "ribbon", "x") == "x" else 90.0
    core_shear = (core.g13, core.g23) if core_angle == 0.0 else (core.g23, core.g13)
    parts = ([ply_layer(a) for a in laminate.face_layup_deg]
             + [(qbar(core.e1, core.e2, core.g12, core.nu12, core_angle), core.thickness,
                 core_shear, core.density)]
             + [ply_layer(a) for a in reversed(laminate.face_layup_deg)])
    z = -0.5 * sum(t for _, t, _, _ in parts)
    out = []
    for q, t, g, rho in parts:
        out.append(CltLayer(q, z, z + t, g, rho))
        z += t
    return out


def rotary_inertia(laminate) -> float:
    """int rho z^2 dz over the thickness (kg), by the same quadrature as :func:`abd`."""
    x, w = np.polynomial.legendre.leggauss(_GAUSS)
    total = 0.0
    for layer in stack(laminate):
        half = 0.5 * (layer.z_top - layer.z_bottom)
        z = 0.5 * (layer.z_top + layer.z_bottom) + half * x
        total += layer.density * half * float(np.sum(w * z * z))
    return total


def abd(layers: list[CltLayer]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A (N/m), B (N), D (N m) by Gauss-Legendre quadrature through each layer."""
    x, w = np.polynomial.legendre.leggauss(_GAUSS)
    A, B, D = (np.zeros((3, 3)) for _ in range(3))
    for layer in layers:
        half = 0.5 * (layer.z_top - layer.z_bottom)
        z = 0.5 * (layer.z_top + layer.z_bottom) + half * x
        A += layer.qbar * half * np.sum(w)
        B += layer.qbar * half * np.sum(w * z)
        D += layer.qbar * half * np.sum(w * z * z)
    return A, B, D


def rotated(S: np.ndarray, angle_deg: float) -> np.ndarray:
    """An in-plane stiffness matrix (engineering strains) in axes turned by ``angle_deg``."""
    te = strain_rotation(angle_deg)
    return np.linalg.inv(te).T @ S @ np.linalg.inv(te)


def isotropic_part(S: np.ndarray) -> tuple[float, float]:
    """(S11, S12 / S11) of the average of S over all in-plane orientations."""
    mean = np.mean([rotated(S, a) for a in np.linspace(0.0, 180.0, _ANGLES, endpoint=False)],
                   axis=0)
    return float(mean[0, 0]), float(mean[0, 1] / mean[0, 0])


@dataclass(frozen=True)
class Shell:
    """Isotropic equivalent of a laminate: bending D (N m), Poisson ratio (of D's isotropic
    part), membrane A (N/m), mass per area (kg/m^2)."""

    bending: float
    poisson: float
    membrane: float
    mass_per_area: float


def equivalent_shell(laminate) -> Shell:
    """The laminate's rotation-averaged bending and membrane stiffness (symmetric layups)."""
    layers = stack(laminate)
    A, B, D = abd(layers)
    if np.max(np.abs(B)) > 1e-9 * np.max(np.abs(A)) * (layers[-1].z_top - layers[0].z_bottom):
        raise ValueError("unsymmetric laminate: B != 0")
    d_iso, nu = isotropic_part(D)
    a_iso, _ = isotropic_part(A)
    ply, core = laminate.ply, laminate.core
    mass = (2 * len(laminate.face_layup_deg) * ply.thickness * ply.density
            + core.thickness * core.density)
    return Shell(bending=d_iso, poisson=nu, membrane=a_iso, mass_per_area=float(mass))


def transverse_shear(laminate) -> tuple[float, float]:
    """(S_x, S_z) (N/m): S = D_dir^2 / int tau(z)^2 / G(z) dz with the shear-stress shape
    tau(z) = -int_{-h/2}^{z} E_dir(s) s ds of cylindrical bending along the direction
    (E_dir: Q-bar 11 for x, 22 for z), on a composite Simpson grid per layer."""
    layers = stack(laminate)
    out = []
    for k in (0, 1):
        d_dir = sum(layer.qbar[k, k] * (layer.z_top**3 - layer.z_bottom**3) / 3
                    for layer in layers)
        tau0, energy = 0.0, 0.0
        for layer in layers:
            z = np.linspace(layer.z_bottom, layer.z_top, 2 * _SHEAR_STEPS + 1)
            e = layer.qbar[k, k]
            tau = tau0 + 0.5 * e * (z**2 - layer.z_bottom**2)
            dz = z[1] - z[0]
            f = tau**2 / layer.shear[k]
            energy += dz / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())
            tau0 = float(tau[-1])
        out.append(float(d_dir**2 / energy))
    return out[0], out[1]
