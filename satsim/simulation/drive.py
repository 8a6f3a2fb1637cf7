"""The held sine drive of the time-domain FRF methods: its samples under MuJoCo's zero-order
hold, the held drive's fundamental, and the drive's direct feedthrough into the outputs."""

from __future__ import annotations

import numpy as np

from satsim.simulation import linear
from satsim.simulation.plant import Plant


def drive_samples(omega: np.ndarray, t_start: np.ndarray, h: float) -> np.ndarray:
    """Control held over each step [t, t+h]: the sine sampled at the step midpoint.

    MuJoCo holds ctrl constant over a step (zero-order hold). Sampling at the midpoint centres
    each hold on its sample, so the held staircase has no delay; its fundamental is
    sinc(f h) sin(wt) (see ``drive_fundamental``).
    """
    return np.sin(omega * (t_start + 0.5 * h))


def drive_fundamental(freq_hz: float, h: float) -> float:
    """Amplitude of the held drive's fundamental per unit amplitude: sin(pi f h) / (pi f h)."""
    return float(np.sinc(freq_hz * h))


def feedthrough(plant: Plant, lin: linear.LinearModel, input_index: int) -> np.ndarray:
    """Direct feedthrough of the drive into [W0 s, W1 s], W Sa M^-1 B, (2 n_outputs,).

    Non-zero for accelerations of driven bodies: their sensor reads the force of the same step.
    """
    acc = lin.Sa @ np.linalg.solve(lin.M, lin.B[:, input_index])
    return np.concatenate([plant.W0 @ acc, plant.W1 @ acc])
