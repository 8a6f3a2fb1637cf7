"""Flywheel-isolator unit of the FE cube: one rigid platform-and-wheel body on six axial legs.

Unit frame: origin at the base centre on the plate mid-surface, +y up (world-aligned axes).
Angles are measured from +x towards +z: a point at radius r, angle a, height y is
(r cos a, y, r sin a). Body DOFs: translation of the wheel centre (m) and rotation (rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.theory.hexapod import skew
from satsim.theory.wheel_unit import leg_points, spin_axis, wheel_center


@dataclass(frozen=True)
class Hexapod:
    """Six-leg isolator (SI units, degrees)."""

    leg_stiffness: float = 50_000.0  # N/m, each leg
    leg_damping: float = 100.0  # N s/m, each leg
    base_radius: float = 0.16
    platform_radius: float = 0.10
    height: float = 0.08  # between base and platform attachment planes
    base_pair_angle_deg: float = 20.0
    platform_pair_angle_deg: float = 20.0
    platform_mass: float = 1.5  # kg
    platform_thickness: float = 0.012


@dataclass(frozen=True)
class Flywheel:
    """Solid-cylinder wheel on a free hinge about its spin axis (SI units, degrees).

    The spin axis is +y turned by ``mount_angle_deg`` about ``mount_axis`` ('x', 'y' or 'z',
    right-hand rule).
    """

    mass: float = 8.0
    radius: float = 0.12
    thickness: float = 0.06
    mount_angle_deg: float = 0.0
    mount_axis: str = "x"
    clearance: float = 0.01  # m, platform top to the wheel's lowest point


def base_points(iso: Hexapod) -> np.ndarray:
    """(6, 3) leg base points (m): angles 120 k -/+ base_pair / 2, y = 0 (theory.wheel_unit)."""
    return leg_points(iso)[0]


def platform_points(iso: Hexapod) -> np.ndarray:
    """(6, 3) leg platform points (m): angles 120 k -/+ (60 - platform_pair / 2), y = height;
    leg i joins base point i to platform point i (theory.wheel_unit)."""
    return leg_points(iso)[1]


def wheel_centre(iso: Hexapod, wheel: Flywheel) -> np.ndarray:
    """(3,) wheel centre (m): y = H + t_p + clearance + r sin|theta| + (t/2) |cos theta|."""
    return wheel_center(iso, wheel)


def _cylinder_inertia(mass: float, radius: float, length: float, axis: np.ndarray,
                      polar: bool = True) -> np.ndarray:
    """(3, 3) solid-cylinder inertia about its centre; ``polar=False`` leaves out the polar term."""
    transverse = mass * (3 * radius**2 + length**2) / 12.0
    aa = np.outer(axis, axis)
    out = transverse * (np.eye(3) - aa)
    return out + (0.5 * mass * radius**2 * aa if polar else 0.0)


def body_mass_matrix(iso: Hexapod, wheel: Flywheel) -> np.ndarray:
    """(6, 6) mass matrix (kg, kg m, kg m^2) of platform + wheel about the wheel centre.

    The wheel's polar inertia is left out (free hinge: the spin is a decoupled DOF).
    """
    o = wheel_centre(iso, wheel)
    parts = [(iso.platform_mass, np.array([0.0, iso.height + iso.platform_thickness / 2, 0.0]),
              _cylinder_inertia(iso.platform_mass, iso.platform_radius, iso.platform_thickness,
                                np.array([0.0, 1.0, 0.0]))),
             (wheel.mass, o, _cylinder_inertia(wheel.mass, wheel.radius, wheel.thickness,
                                               spin_axis(wheel), polar=False))]
    m = np.zeros((6, 6))
    for mass, com, inertia in parts:
        s = skew(com - o)  # velocity of com = v_o + w x r = v_o - S w
        m[:3, :3] += mass * np.eye(3)
        m[:3, 3:] -= mass * s
        m[3:, :3] += mass * s
        m[3:, 3:] += inertia + mass * s.T @ s
    return m


def leg_directions(iso: Hexapod) -> np.ndarray:
    """(6, 3) unit vectors from each base point to its platform point."""
    d = platform_points(iso) - base_points(iso)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def leg_body_jacobian(iso: Hexapod, wheel: Flywheel) -> np.ndarray:
    """(6, 6) leg elongation (m) per body DOF: row i = [n_i, (p_i - o) x n_i]."""
    n = leg_directions(iso)
    arm = platform_points(iso) - wheel_centre(iso, wheel)
    return np.hstack([n, np.cross(arm, n)])


def unit_on_ground(iso: Hexapod, wheel: Flywheel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(M, K, C) 6 x 6 of the unit with its leg bases on rigid ground (kg, N/m, N s/m)."""
    j = leg_body_jacobian(iso, wheel)
    return (body_mass_matrix(iso, wheel), iso.leg_stiffness * j.T @ j,
            iso.leg_damping * j.T @ j)
