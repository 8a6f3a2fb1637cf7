"""Analytic rigid platform on axial legs carrying a spinning rotor (gyroscopic coupling).

Coordinates q = [u (3, translation of the reference point o), theta (3, small rotation),
psi (rotor angle relative to the platform)], linearised about the rotor spinning at Omega
relative to the platform, everything else at rest:

  M q'' + (C + G) q' + K q = f,

M: platform + rotor (rotor's transverse inertia I_t about its centre, polar I_p along the spin
axis a; M[theta, psi] = I_p a, M[psi, psi] = I_p); K, C: legs (``hexapod.leg_matrix``) plus
an optional servo k_s, c_s on psi; G: the gyroscopic matrix, G[theta, theta] = -I_p Omega [a x]
(the torque I_p Omega a x theta' a spinning rotor puts on a tilting housing). Pure numpy: the
oracle for MuJoCo's linearisation about the spinning state and for the run-up's order-1 curve.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.analysis.whirl import mode_whirl
from satsim.theory.hexapod import combine_bodies, leg_jacobian, leg_matrix, rigid_mass_matrix, skew


@dataclass(frozen=True)
class SpinningPlatform:
    """Inputs of the model (SI units; points in one frame).

    Attributes:
      base, platform: (n_legs x 3) leg end points; leg_stiffness, leg_damping: per leg.
      platform_mass, platform_com (3,), platform_inertia (3 x 3 about its com).
      rotor_mass, rotor_center (3,), spin_axis (3,) unit, rotor_polar, rotor_transverse.
      servo_stiffness, servo_damping: on the rotor angle relative to the platform.
    """

    base: np.ndarray
    platform: np.ndarray
    leg_stiffness: float
    leg_damping: float
    platform_mass: float
    platform_com: np.ndarray
    platform_inertia: np.ndarray
    rotor_mass: float
    rotor_center: np.ndarray
    spin_axis: np.ndarray
    rotor_polar: float
    rotor_transverse: float
    servo_stiffness: float = 0.0
    servo_damping: float = 0.0

    @property
    def origin(self) -> np.ndarray:
        """Reference point o of the coordinates: the platform's centre of mass."""
        return np.asarray(self.platform_com, dtype=float)


def matrices(sp: SpinningPlatform, speed: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, C + G, K), each 7 x 7, at rotor speed ``speed`` (rad/s) relative to the platform."""
    a = np.asarray(sp.spin_axis, float) / np.linalg.norm(sp.spin_axis)
    o = sp.origin
    axial = np.outer(a, a)
    rotor_inertia = sp.rotor_transverse * (np.eye(3) - axial) + sp.rotor_polar * axial
    mass, com, inertia = combine_bodies([
        (sp.platform_mass, sp.platform_com, sp.platform_inertia),
        (sp.rotor_mass, sp.rotor_center, rotor_inertia)])
    M = np.zeros((7, 7))
    M[:6, :6] = rigid_mass_matrix(mass, com, inertia, o)
    M[3:6, 6] = M[6, 3:6] = sp.rotor_polar * a
    M[6, 6] = sp.rotor_polar
    K = np.zeros((7, 7))
    C = np.zeros((7, 7))
    K[:6, :6] = leg_matrix(sp.base, sp.platform, o, sp.leg_stiffness)
    C[:6, :6] = leg_matrix(sp.base, sp.platform, o, sp.leg_damping)
    C[3:6, 3:6] += -sp.rotor_polar * speed * skew(a)
    K[6, 6] = sp.servo_stiffness
    C[6, 6] = sp.servo_damping
    return M, C, K


def poles(sp: SpinningPlatform, speed: float) -> np.ndarray:
    """(14,) state-space eigenvalues s (1/s) at ``speed``."""
    M, C, K = matrices(sp, speed)
    A = np.block([[np.zeros((7, 7)), np.eye(7)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    return np.linalg.eigvals(A)


def modes(sp: SpinningPlatform, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Oscillating poles (Im s > 0) sorted by |Im s|, and their whirl sense.

    Returns:
      s: (n,) poles; whirl: (n,) +1 forward (the tilt rotates with the spin), -1 backward,
      0 where the mode hardly tilts the spin axis (see mode_whirl).
    """
    M, C, K = matrices(sp, speed)
    A = np.block([[np.zeros((7, 7)), np.eye(7)],
                  [-np.linalg.solve(M, K), -np.linalg.solve(M, C)]])
    s, V = np.linalg.eig(A)
    keep = s.imag > 1e-9 * (1 + np.abs(s))
    s, V = s[keep], V[:7, keep]
    order = np.argsort(s.imag)
    s, V = s[order], V[:, order]
    return s, mode_whirl(V, M, slice(3, 6), sp.spin_axis)


def load_vector(sp: SpinningPlatform, point: np.ndarray, force: np.ndarray,
                torque: np.ndarray) -> np.ndarray:
    """(7,) generalised force of a force (3,) at ``point`` and a torque (3,) (complex allowed)."""
    r = np.asarray(point, float) - sp.origin
    f = np.asarray(force)
    return np.concatenate([f, np.cross(r, f) + np.asarray(torque), [0.0]])


def ground_force(sp: SpinningPlatform, X: np.ndarray, freq_hz: float) -> np.ndarray:
    """(3,) complex force into the ground, sum_i n_i (k + i w c) delta_i, for motion X (7,)."""
    J = leg_jacobian(np.asarray(sp.base, float), np.asarray(sp.platform, float), sp.origin)
    n = np.asarray(sp.platform, float) - np.asarray(sp.base, float)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    w = 2 * np.pi * freq_hz
    delta = J @ X[:6]
    return n.T @ ((sp.leg_stiffness + 1j * w * sp.leg_damping) * delta)


def forced_response(sp: SpinningPlatform, speed: float, freq_hz: float, point: np.ndarray,
                    force: np.ndarray, torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Steady state under loads Im(F e^{iwt}) at ``point`` and Im(T e^{iwt}), rotor at ``speed``.

    Returns: X (7,) complex coordinates, and the (3,) complex force into the ground.
    """
    M, C, K = matrices(sp, speed)
    w = 2 * np.pi * freq_hz
    X = np.linalg.solve(K - w**2 * M + 1j * w * C, load_vector(sp, point, force, torque))
    return X, ground_force(sp, X, freq_hz)
