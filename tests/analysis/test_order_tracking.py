"""Order tracking (satsim.analysis.order_tracking) of synthetic swept signals with known
order amplitudes, an offset and a decaying transient."""

from __future__ import annotations

import numpy as np
import pytest

from satsim.analysis import order_tracking as ot

#: Order tracking of synthetic signals (slowly varying amplitude within a window).
TRACKING_REL_TOL = 2e-3


def test_order_tracking_recovers_amplitude_and_phase_on_a_sweep():
    t = np.arange(0, 4.0, 2e-4)
    w = 100 + 150 * t  # rad/s
    phi = 100 * t + 75 * t**2
    A1 = (1 + 0.2 * t) * np.exp(1j * (0.3 + 0.1 * t))  # slowly varying order 1
    A2 = 0.3 * np.exp(1j * 2.0)
    y = np.imag(A1 * np.exp(1j * phi)) + np.imag(A2 * np.exp(2j * phi)) + 0.7
    y += 0.2 * np.exp(-5 * t) * np.sin(2 * np.pi * 33.3 * t)  # a decaying transient
    windows = ot.sliding_windows(phi, revolutions=4, hop=2)
    tr = ot.track_orders(t, phi, w, y[:, None], [1.0, 2.0], windows)
    late = tr.time_s > 1.5  # transient gone (< 1e-4)
    A1c = (1 + 0.2 * tr.time_s) * np.exp(1j * (0.3 + 0.1 * tr.time_s))
    np.testing.assert_allclose(tr.amplitude[late, 0, 0], A1c[late], rtol=TRACKING_REL_TOL)
    np.testing.assert_allclose(tr.amplitude[late, 1, 0], A2, rtol=TRACKING_REL_TOL)
    np.testing.assert_allclose(tr.offset[late, 0], 0.7, atol=TRACKING_REL_TOL)
    np.testing.assert_allclose(tr.revolutions, 4, atol=0.05)  # to a sample


def test_order_tracking_rejects_bad_input():
    t = np.linspace(0, 1, 100)
    with pytest.raises(ValueError, match="order tracking needs a wheel angle that increases"):
        ot.sliding_windows(-t, revolutions=4, hop=2)
    with pytest.raises(ValueError, match=r"orders must be > 0, got \[0.0\]"):
        ot.track_orders(t, t * 100, t, t[:, None], [0.0], [(0, 50)])
    with pytest.raises(ValueError, match="no windows to track"):
        ot.track_orders(t, t * 100, t, t[:, None], [1.0], [])
