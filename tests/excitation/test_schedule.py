"""Speed schedules (satsim.excitation.schedule): the angle is the integral of the speed, the
acceleration its derivative, the stepped profile's plateaus hold their speeds."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.excitation.schedule import speed_schedule
from satsim.scenario.schema import SpeedProfile

RPM = 2 * np.pi / 60


@pytest.mark.parametrize("profile", [
    SpeedProfile(kind="linear", start_rpm=1000, stop_rpm=8000, duration_s=2.0),
    SpeedProfile(kind="linear", start_rpm=6000, stop_rpm=1500, duration_s=1.0),
    SpeedProfile(kind="stepped", start_rpm=1000, stop_rpm=8000, duration_s=2.0, steps=4),
], ids=["up", "down", "stepped"])
def test_schedule_angle_is_the_integral_of_speed(profile):
    sched = speed_schedule(profile)
    t = np.linspace(0, profile.duration_s, 200_001)
    phi, w, alpha = sched(t)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(t))])
    np.testing.assert_allclose(phi, integral, rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(np.gradient(w, t)[2:-2], alpha[2:-2], rtol=2e-3,
                               atol=2e-3 * np.abs(alpha).max())
    assert np.max(np.abs(np.diff(w))) < 1e-3 * np.max(w)  # speed is continuous
    np.testing.assert_allclose(w[[0, -1]], [profile.start_rpm * RPM, profile.stop_rpm * RPM])


def test_stepped_plateaus():
    p = SpeedProfile(kind="stepped", start_rpm=1000, stop_rpm=8000, duration_s=3.0, steps=3)
    sched = speed_schedule(p)
    np.testing.assert_allclose(sched.plateaus[:, 2], np.array([1000, 4500, 8000]) * RPM)
    for t0, t1, w in sched.plateaus:
        t = np.linspace(t0, t1, 50)
        np.testing.assert_allclose(sched(t)[1], w)
        np.testing.assert_allclose(sched(t)[2], 0.0, atol=1e-12)
