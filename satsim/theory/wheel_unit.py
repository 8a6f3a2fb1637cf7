"""The wheel unit's points, inertias and mount frame as docs/wheel_unit.md (and docs/runup.md's
mount frame) state them: the geometry of the references (the run-up's analytic platform, the
oracle tests).

Written here from those pages, not taken from ``satsim.modelgen.isolator`` or
``satsim.modelgen.rotor``: a mistake in the generator's geometry then shows up as a difference
instead of cancelling out of the checks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class UnitGeometry:
    base: np.ndarray  # (6 x 3) leg base points, unit frame (origin: base plane centre, y up)
    platform: np.ndarray  # (6 x 3) leg platform points; leg i joins base[i] to platform[i]
    platform_com: np.ndarray
    wheel_center: np.ndarray
    spin_axis: np.ndarray
    platform_inertia: np.ndarray  # (3 x 3) about its centre, y the disk axis
    wheel_polar: float
    wheel_transverse: float


def _on_ring(radius: float, degrees: list[float], y: float) -> np.ndarray:
    """Points at ``degrees`` from +x towards +z (the page's convention) at height y."""
    return np.array([[radius * np.cos(np.radians(d)), y, radius * np.sin(np.radians(d))]
                     for d in degrees])


def leg_points(iso) -> tuple[np.ndarray, np.ndarray]:
    """(6 x 3) base and (6 x 3) platform points of the legs; leg i joins base[i] to
    platform[i]. ``iso``: anything with the isolator's radii, height and pair angles."""
    half_b, half_p = iso.base_pair_angle_deg / 2, iso.platform_pair_angle_deg / 2
    base_deg, platform_deg = [], []
    for centre in (0.0, 120.0, 240.0):  # base pairs; each leg goes to the neighbouring pair
        base_deg += [centre - half_b, centre + half_b]
        platform_deg += [(centre - 60.0) + half_p, (centre + 60.0) - half_p]  # its nearer point
    return (_on_ring(iso.base_radius, base_deg, 0.0),
            _on_ring(iso.platform_radius, platform_deg, iso.height))


def _axis_name(wheel) -> str:
    return str(getattr(wheel.mount_axis, "value", wheel.mount_axis))


def spin_axis(wheel) -> np.ndarray:
    """(3,) unit spin axis: +y turned by mount_angle_deg about mount_axis (x, y or z)."""
    tilt = np.radians(wheel.mount_angle_deg)
    c, s = np.cos(tilt), np.sin(tilt)
    return {"x": np.array([0.0, c, s]),  # R_x(tilt) applied to +y
            "z": np.array([-s, c, 0.0]),  # R_z(tilt) applied to +y
            "y": np.array([0.0, 1.0, 0.0])}[_axis_name(wheel)]


def wheel_center(iso, wheel) -> np.ndarray:
    """(3,) the wheel's centre: clearance above the platform top to its lowest point."""
    tilt = np.radians(wheel.mount_angle_deg)
    y_axis = _axis_name(wheel) == "y"
    sin_t = 0.0 if y_axis else abs(np.sin(tilt))
    cos_t = 1.0 if y_axis else abs(np.cos(tilt))
    top = iso.height + iso.platform_thickness
    return np.array([0.0, top + wheel.clearance + wheel.radius * sin_t
                     + 0.5 * wheel.thickness * cos_t, 0.0])


def documented_unit(iso, wheel) -> UnitGeometry:
    """From the scenario's ``model.isolator`` and flywheel records (or any with their fields)."""
    base, platform = leg_points(iso)
    m, r, t = iso.platform_mass, iso.platform_radius, iso.platform_thickness
    across = m * (3 * r**2 + t**2) / 12.0
    return UnitGeometry(
        base=base, platform=platform,
        platform_com=np.array([0.0, iso.height + 0.5 * t, 0.0]),
        wheel_center=wheel_center(iso, wheel),
        spin_axis=spin_axis(wheel),
        platform_inertia=np.diag([across, 0.5 * m * r**2, across]),
        wheel_polar=0.5 * wheel.mass * wheel.radius**2,
        wheel_transverse=wheel.mass * (3 * wheel.radius**2 + wheel.thickness**2) / 12.0)


def documented_mount_frame(spin_axis: np.ndarray) -> np.ndarray:
    """(3 x 3) columns e1, e2, a of docs/runup.md's mount frame: e1 is +x carried by the
    shortest rotation from +z onto the spin axis a (+x itself when a = -z), e2 = a x e1."""
    a = np.asarray(spin_axis, float)
    if a[2] < -1 + 1e-12:
        e1 = np.array([1.0, 0.0, 0.0])  # a half turn about x
    else:
        e1 = np.array([1.0 - a[0] ** 2 / (1 + a[2]), -a[0] * a[1] / (1 + a[2]), -a[0]])
    return np.column_stack([e1, np.cross(a, e1), a])
