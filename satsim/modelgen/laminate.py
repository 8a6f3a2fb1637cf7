"""Classical lamination theory for the sandwich plate and its equivalent isotropic MuJoCo shell.

All quantities are SI: moduli in Pa, thicknesses in m, A in N/m, B in N, D in N m, mass per
area in kg/m^2. Stiffness matrices are 3x3 in Voigt order (11, 22, 12) with engineering shear
strain, i.e. [N] = A [eps] + B [kappa], [M] = B [eps] + D [kappa].

Matching rule for MuJoCo's isotropic shell (``flex/elasticity`` with ``elastic2d="both"``):
the shell of thickness ``t_eq``, modulus ``E_eq`` and Poisson ratio ``nu`` has membrane
stiffness ``E_eq t_eq / (1 - nu^2)`` and bending stiffness ``E_eq t_eq^3 / (12 (1 - nu^2))``.
Both are matched to the rotation-averaged (isotropic) parts of the laminate's A and D:
``t_eq = sqrt(12 D / A)``, ``E_eq = A (1 - nu^2) / t_eq``, with ``nu`` the isotropic-part
Poisson ratio of D (bending governs the vibration; the in-plane shear modulus then follows
from ``nu_D`` instead of ``nu_A``, see :func:`equivalent_shell`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.scenario.schema import Laminate, Ply


@dataclass(frozen=True)
class Layer:
    """One layer of the stack: reduced stiffness in plate axes, through-thickness position.

    Attributes:
      qbar: (3 x 3) transformed reduced stiffness Q-bar (Pa).
      z_bottom, z_top: layer faces measured from the mid-plane (m), z_top > z_bottom.
      density: kg/m^3.
      name: e.g. "ply 45" or "core".
    """

    qbar: np.ndarray
    z_bottom: float
    z_top: float
    density: float
    name: str


def reduced_stiffness(e1: float, e2: float, g12: float, nu12: float) -> np.ndarray:
    """(3 x 3) plane-stress reduced stiffness Q of an orthotropic layer in its material axes (Pa)."""
    nu21 = nu12 * e2 / e1
    den = 1.0 - nu12 * nu21
    return np.array([
        [e1 / den, nu12 * e2 / den, 0.0],
        [nu12 * e2 / den, e2 / den, 0.0],
        [0.0, 0.0, g12],
    ])


def rotate_stiffness(q: np.ndarray, angle_deg: float) -> np.ndarray:
    """(3 x 3) Q-bar of a layer whose fibre axis is at ``angle_deg`` from the plate x axis.

    Q-bar = T^-1 Q T^-T with the stress transformation T (Voigt, engineering shear), i.e. the
    standard formulas Qbar11 = Q11 c^4 + 2 (Q12 + 2 Q66) s^2 c^2 + Q22 s^4 etc.
    """
    th = np.radians(angle_deg)
    c, s = np.cos(th), np.sin(th)
    t_inv = np.array([  # inverse stress transformation, T(-theta)
        [c * c, s * s, -2 * s * c],
        [s * s, c * c, 2 * s * c],
        [s * c, -s * c, c * c - s * s],
    ])
    return t_inv @ q @ t_inv.T


def ply_qbar(ply: Ply, angle_deg: float) -> np.ndarray:
    """(3 x 3) Q-bar of a ply at ``angle_deg`` (Pa)."""
    q = reduced_stiffness(ply.e1, ply.e2, ply.g12, ply.nu12)
    return rotate_stiffness(q, angle_deg)


def layers(laminate: Laminate) -> list[Layer]:
    """The stack from the bottom face up: face plies, core, mirrored face plies.

    The layup ``face_layup_deg`` is read from the outer surface inward, so the paper's
    [0/45/-45/90/core/90/-45/45/0] is ``face_layup_deg = [0, 45, -45, 90]``. The core enters
    with its own (tiny) in-plane stiffness.
    """
    ply, core = laminate.ply, laminate.core
    angles = list(laminate.face_layup_deg)
    stack: list[tuple[np.ndarray, float, float, str]] = []
    for ang in angles:
        stack.append((ply_qbar(ply, ang), ply.thickness, ply.density, f"ply {ang:g}"))
    q_core = reduced_stiffness(core.e1, core.e2, core.g12, core.nu12)
    stack.append((q_core, core.thickness, core.density, "core"))
    for ang in reversed(angles):
        stack.append((ply_qbar(ply, ang), ply.thickness, ply.density, f"ply {ang:g}"))
    total = sum(t for _, t, _, _ in stack)
    out, z = [], -0.5 * total
    for qbar, t, rho, name in stack:
        out.append(Layer(qbar=qbar, z_bottom=z, z_top=z + t, density=rho, name=name))
        z += t
    return out


def thickness(laminate: Laminate) -> float:
    """Total thickness (m)."""
    return 2 * len(laminate.face_layup_deg) * laminate.ply.thickness + laminate.core.thickness


def abd(stack: list[Layer]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A (N/m), B (N), D (N m), each 3 x 3: sums of Q-bar times (z_k^p - z_{k-1}^p) / p."""
    A, B, D = (np.zeros((3, 3)) for _ in range(3))
    for layer in stack:
        z0, z1 = layer.z_bottom, layer.z_top
        A += layer.qbar * (z1 - z0)
        B += layer.qbar * (z1**2 - z0**2) / 2
        D += layer.qbar * (z1**3 - z0**3) / 3
    return A, B, D


def laminate_abd(laminate: Laminate) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, B, D (3 x 3 each, SI) of a scenario laminate."""
    return abd(layers(laminate))


def mass_per_area(laminate: Laminate) -> float:
    """Structural mass per unit area (kg/m^2): sum of density x thickness."""
    return float(sum(layer.density * (layer.z_top - layer.z_bottom) for layer in layers(laminate)))


def isotropic_part(S: np.ndarray) -> tuple[float, float]:
    """Rotation average of an in-plane stiffness matrix: (S_iso, nu_iso).

    The average of S over all in-plane orientations is isotropic, with
    S11 = S22 = U1 = (3 S11 + 3 S22 + 2 S12 + 4 S66) / 8 and S12 = U4 =
    (S11 + S22 + 6 S12 - 4 S66) / 8 (Tsai-Pagano invariants); the coupling terms S16, S26
    average to zero. Returns ``U1`` (units of S) and ``nu = U4 / U1``. For an isotropic S
    (S11 = S22, S12 = nu S11, S66 = (1 - nu) S11 / 2) this returns (S11, nu) exactly, and for a
    quasi-isotropic layup's A it is exact too.
    """
    s11, s22, s12, s66 = S[0, 0], S[1, 1], S[0, 1], S[2, 2]
    u1 = (3 * s11 + 3 * s22 + 2 * s12 + 4 * s66) / 8
    u4 = (s11 + s22 + 6 * s12 - 4 * s66) / 8
    return float(u1), float(u4 / u1)


@dataclass(frozen=True)
class EquivalentShell:
    """Isotropic shell that MuJoCo's flex takes, matched to the laminate.

    Attributes:
      young: E_eq (Pa).
      poisson: nu (the isotropic part of D).
      thickness: t_eq (m); not the laminate thickness: for a sandwich t_eq ~ sqrt(3) d
        (0.030 m paper plate -> 0.051 m).
      membrane: A_iso = E_eq t_eq / (1 - nu^2) (N/m).
      bending: D_iso = E_eq t_eq^3 / (12 (1 - nu^2)) (N m).
      membrane_poisson: nu of the isotropic part of A (MuJoCo uses ``poisson`` for both).
      mass_per_area: structural mass per area (kg/m^2).
    """

    young: float
    poisson: float
    thickness: float
    membrane: float
    bending: float
    membrane_poisson: float
    mass_per_area: float


def equivalent_shell(laminate: Laminate) -> EquivalentShell:
    """The isotropic shell with the laminate's rotation-averaged membrane and bending stiffness.

    Rule: A = U1(A), D = U1(D), nu = U4(D) / U1(D) (see :func:`isotropic_part`);
    t_eq = sqrt(12 D / A), E_eq = A (1 - nu^2) / t_eq. Then the shell's membrane stiffness is A
    and its bending stiffness is D exactly. What is lost: the orthotropy of D (D11 != D22,
    D16, D26 of the +-45 plies; see :func:`orthotropy`), and the membrane Poisson ratio
    (``membrane_poisson`` vs ``poisson``), which only changes in-plane shear stiffness.
    Symmetric layups only: B must vanish.
    """
    A, B, D = laminate_abd(laminate)
    if np.max(np.abs(B)) > 1e-9 * np.max(np.abs(A)) * thickness(laminate):
        raise ValueError("laminate: B != 0 (unsymmetric layup); the isotropic shell cannot "
                         "represent membrane-bending coupling")
    a_iso, nu_a = isotropic_part(A)
    d_iso, nu_d = isotropic_part(D)
    t_eq = float(np.sqrt(12 * d_iso / a_iso))
    e_eq = a_iso * (1 - nu_d**2) / t_eq
    return EquivalentShell(young=e_eq, poisson=nu_d, thickness=t_eq, membrane=a_iso,
                           bending=d_iso, membrane_poisson=nu_a,
                           mass_per_area=mass_per_area(laminate))


def orthotropy(laminate: Laminate) -> dict[str, float]:
    """How far D is from isotropic: D11/D_iso, D22/D_iso, (D12 + 2 D66)/D_iso, D16/D_iso, D26/D_iso."""
    _, _, D = laminate_abd(laminate)
    d_iso, _ = isotropic_part(D)
    return {"D11": D[0, 0] / d_iso, "D22": D[1, 1] / d_iso,
            "D12+2D66": (D[0, 1] + 2 * D[2, 2]) / d_iso,
            "D16": D[0, 2] / d_iso, "D26": D[1, 2] / d_iso}


def face_centroid_distance(laminate: Laminate) -> float:
    """d: distance between the centroids of the two faces (m) = core + one face thickness."""
    return laminate.core.thickness + len(laminate.face_layup_deg) * laminate.ply.thickness


def core_shear_stiffness(laminate: Laminate) -> tuple[float, float]:
    """Transverse shear stiffness of the sandwich, S = G_c d^2 / t_c (N/m), for x-z and y-z.

    Returns (S along plate x, S along plate z) from the core's G13 and G23 (its axis 1, the
    ribbon, along plate ``core.ribbon``). Faces are taken as thin (their own shear stiffness
    neglected), the standard sandwich result; :func:`transverse_shear_stiffness` is the
    general one.
    """
    d, tc = face_centroid_distance(laminate), laminate.core.thickness
    s1, s2 = laminate.core.g13 * d**2 / tc, laminate.core.g23 * d**2 / tc
    return (s1, s2) if laminate.core.ribbon == "x" else (s2, s1)


def _transverse_moduli(laminate: Laminate) -> list[tuple[float, float]]:
    """(G_x, G_z) transverse shear moduli (Pa) of each layer of :func:`layers`, in plate axes:
    a ply at angle t has G_x = G13 cos^2 t + G23 sin^2 t, G_z = G13 sin^2 t + G23 cos^2 t; the
    core's axis 1 (G13) runs along plate ``core.ribbon``."""
    ply, core = laminate.ply, laminate.core

    def rotated(g13: float, g23: float, angle_deg: float) -> tuple[float, float]:
        c2, s2 = np.cos(np.radians(angle_deg)) ** 2, np.sin(np.radians(angle_deg)) ** 2
        return g13 * c2 + g23 * s2, g13 * s2 + g23 * c2

    faces = [rotated(ply.g13, ply.g23, ang) for ang in laminate.face_layup_deg]
    g_core = (core.g13, core.g23) if core.ribbon == "x" else (core.g23, core.g13)
    return faces + [g_core] + faces[::-1]


def transverse_shear_stiffness(laminate: Laminate) -> tuple[float, float]:
    """(S_x, S_z): the laminate's first-order transverse shear stiffness per plate direction
    (N/m), energy-consistent (Whitney): S = D_dir^2 / int Q(y)^2 / G(y) dy over the thickness,
    Q(y) = int_{-h/2}^{y} E(s) s ds, with E the layer's bending modulus along the direction
    (Q-bar 11 for x, Q-bar 22 for z) and D_dir = int E y^2 dy.

    This is 5/6 G t for a homogeneous plate and G_c d^2 / t_c for a sandwich with thin faces
    (:func:`core_shear_stiffness`), and between them for anything else. Exact per layer (Q is
    quadratic in y: three Gauss points integrate Q^2).
    """
    gauss = np.array([-np.sqrt(0.6), 0.0, np.sqrt(0.6)])
    weights = np.array([5.0, 8.0, 5.0]) / 9.0
    out = []
    for index, g_index in ((0, 0), (1, 1)):
        d_dir = q_acc = energy = 0.0
        for layer, moduli in zip(layers(laminate), _transverse_moduli(laminate)):
            e, g = layer.qbar[index, index], moduli[g_index]
            z0, z1 = layer.z_bottom, layer.z_top
            y = 0.5 * (z0 + z1) + 0.5 * (z1 - z0) * gauss
            q = q_acc + 0.5 * e * (y**2 - z0**2)
            energy += 0.5 * (z1 - z0) * float(np.sum(weights * q**2)) / g
            q_acc += 0.5 * e * (z1**2 - z0**2)
            d_dir += e * (z1**3 - z0**3) / 3
        out.append(d_dir**2 / energy)
    return out[0], out[1]


def rotary_inertia(laminate: Laminate) -> float:
    """Rotary inertia per area, int rho y^2 dy (kg); the non-structural mass sits on the
    mid-plane and adds none."""
    return float(sum(layer.density * (layer.z_top**3 - layer.z_bottom**3) / 3
                     for layer in layers(laminate)))


def nonstructural_mass_per_area(laminate: Laminate, total_mass: float, area: float) -> float:
    """Uniform non-structural mass (kg/m^2) that brings the plate to ``total_mass`` (kg).

    Raises:
      ValueError: when the laminate alone is heavier than ``total_mass``.
    """
    structural = mass_per_area(laminate) * area
    if total_mass < structural * (1 - 1e-12):
        raise ValueError(f"plate mass {total_mass:g} kg is below the laminate's own mass "
                         f"{structural:g} kg for {area:g} m^2")
    return max(total_mass / area - mass_per_area(laminate), 0.0)
