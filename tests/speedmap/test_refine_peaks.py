"""The speed map's peak refinement (``analysis.speed_map.refine_peaks``) on a known response:
a resonance far narrower than the grid is found to its true height, the grid points are
kept, and a map without interior peaks gets no points."""

from __future__ import annotations

import numpy as np

from satsim.analysis.speed_map import peak_points
from satsim.pipeline.speed_map import REFINE_WIDTH, refine_peaks

F0_RPM, HALF_WIDTH_RPM = 1337.77, 1.5  # 35 rpm grid: the peak falls between two points


def response(rows: np.ndarray) -> np.ndarray:
    """Y (n x 1 wheel x 1 order x 2 parts x 1 output): a Lorentzian resonance of height 1."""
    x = (rows[:, 0] - F0_RPM) / HALF_WIDTH_RPM
    Y = np.zeros((len(rows), 1, 1, 2, 1), dtype=complex)
    Y[:, 0, 0, 0, 0] = 1.0 / (1.0 + 1j * x)
    return Y


def test_a_narrow_resonance_between_grid_points_is_found_to_its_height():
    rpm = np.linspace(1000.0, 8000.0, 200)[:, None]
    Y = response(rpm)
    assert np.abs(Y).max() < 0.2  # the grid alone misses it by > 80 %
    out_rpm, out_Y, added = refine_peaks(rpm, Y, response, {"q": (0,)}, np.zeros(1),
                                         coherent=True, count=3)
    assert added > 0 and len(out_rpm) == 200 + added
    assert np.all(np.diff(out_rpm[:, 0]) > 0)  # in map order
    assert np.isin(rpm[:, 0], out_rpm[:, 0]).all()  # the grid kept
    # the bracket's half width (REFINE_WIDTH / 2 of 7000 rpm) off the peak: 1/|1 + i x|
    x = 0.5 * REFINE_WIDTH * 7000.0 / HALF_WIDTH_RPM
    assert np.abs(out_Y).max() >= 1.0 / np.sqrt(1.0 + x**2)
    np.testing.assert_allclose(out_rpm[np.argmax(np.abs(out_Y[:, 0, 0, 0, 0])), 0], F0_RPM,
                               atol=REFINE_WIDTH * 7000.0)
    np.testing.assert_array_equal(out_Y, response(out_rpm))  # each point solved at its speed


def test_a_monotone_map_has_no_peak_to_refine():
    rpm = np.linspace(1000.0, 8000.0, 50)[:, None]
    Y = np.zeros((50, 1, 1, 2, 1), dtype=complex)
    Y[:, 0, 0, 0, 0] = rpm[:, 0]
    assert peak_points(np.abs(Y[:, 0, 0, 0, 0]), 3) == []
    _, _, added = refine_peaks(rpm, Y, response, {"q": (0,)}, np.zeros(1), coherent=True,
                               count=3)
    assert added == 0


def test_peak_points_are_the_highest_interior_maxima_first():
    y = np.array([5.0, 1.0, 3.0, 1.0, 4.0, 2.0, 2.5, 0.0])
    assert peak_points(y, 2) == [4, 2]
