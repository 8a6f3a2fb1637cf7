"""Analytic 6-DOF rigid body on axial spring-dashpot legs (small motions, unstressed legs).

Coordinates about a reference point o: x = [u (translation of o, 3), theta (rotation, 3)].
A leg from base point b to platform point p with unit vector n = (p - b) / |p - b| stretches
by n.u + ((p - o) x n).theta, so K = sum k J^T J and C = sum c J^T J with J = [n, (p-o) x n].
Pure numpy: the oracle the MuJoCo isolator is tested against.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg


def leg_jacobian(base: np.ndarray, platform: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """(n_legs x 6) leg elongation per unit [u, theta]; base, platform (n_legs x 3) points (m)."""
    n = platform - base
    n = n / np.linalg.norm(n, axis=1, keepdims=True)
    return np.hstack([n, np.cross(platform - origin, n)])


def leg_matrix(base, platform, origin, coefficients) -> np.ndarray:
    """(6 x 6) sum_i c_i J_i^T J_i: the stiffness (c = k, N/m) or damping (c = c, N s/m)."""
    J = leg_jacobian(np.asarray(base, float), np.asarray(platform, float), np.asarray(origin, float))
    c = np.broadcast_to(np.asarray(coefficients, float), (J.shape[0],))
    return (J * c[:, None]).T @ J


def skew(r: np.ndarray) -> np.ndarray:
    """[r x] such that skew(r) @ v = r x v."""
    x, y, z = r
    return np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]], dtype=float)


def rigid_mass_matrix(mass: float, com: np.ndarray, inertia_com: np.ndarray,
                      origin: np.ndarray) -> np.ndarray:
    """(6 x 6) mass matrix of a rigid body in [u, theta] about ``origin`` (kg, kg m^2)."""
    r = np.asarray(com, float) - np.asarray(origin, float)
    S = skew(r)
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = np.asarray(inertia_com, float) + mass * (S.T @ S)
    return M


def combine_bodies(bodies) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, centre of mass and inertia about it of [(mass, com, inertia_com), ...]."""
    m = sum(b[0] for b in bodies)
    c = sum(b[0] * np.asarray(b[1], float) for b in bodies) / m
    inertia = np.zeros((3, 3))
    for mi, ci, Ii in bodies:
        S = skew(np.asarray(ci, float) - c)
        inertia += np.asarray(Ii, float) + mi * (S.T @ S)
    return m, c, inertia


def natural_frequencies(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Undamped natural frequencies (Hz), ascending."""
    lam = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi)
