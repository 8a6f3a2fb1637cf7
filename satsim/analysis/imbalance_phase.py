"""Run-up predictions over the dynamic imbalances' unknown phase: worst case and spread.

A linear prediction is linear in the loads, and every wheel's loads are F_w + e^{i delta_w} D_w
(``excitation.imbalance.split_load_phasors``). With the prediction at the configured deltas
(``total``) and its dynamic-imbalance part (``dynamic``, RunUpResult.linear_dynamic), turning
every wheel's dynamic imbalance by the same further Delta gives

    total + (e^{i Delta} - 1) dynamic

(a few complex multiply-adds per speed; no new solve). Delta runs over PHASE_SHIFTS_DEG.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.analysis.frf import resultant

#: The common change Delta of every wheel's delta (deg), relative to the configured deltas:
#: a 5-degree grid over the turn, 72 values, Delta = 0 (the configured deltas) first.
PHASE_STEP_DEG = 5.0
PHASE_SHIFTS_DEG = np.arange(0.0, 360.0, PHASE_STEP_DEG)


def shifted(total: np.ndarray, dynamic: np.ndarray, shifts_deg: np.ndarray) -> np.ndarray:
    """(n_shift x ...) complex: the prediction with every wheel's dynamic imbalance turned by a
    further Delta, total + (e^{i Delta} - 1) dynamic, for each Delta in ``shifts_deg`` (deg);
    ``total`` and ``dynamic`` of one shape (any, e.g. n_win x n_out)."""
    z = np.exp(1j * np.radians(np.asarray(shifts_deg, dtype=float))) - 1.0
    z = z.reshape((-1,) + (1,) * np.ndim(total))
    return np.asarray(total)[None] + z * np.asarray(dynamic)[None]


@dataclass(frozen=True)
class PhaseSpread:
    """One quantity (a resultant's amplitude) against speed, for every common change Delta.

    Attributes:
      shifts_deg: (n_shift,) Delta (deg); row 0 must be Delta = 0 (the configured deltas).
      amplitude: (n_shift x n_win) the quantity at each Delta and window (>= 0).
    """

    shifts_deg: np.ndarray
    amplitude: np.ndarray

    def worst(self) -> tuple[int, int]:
        """(shift index, window index) of the largest amplitude over every Delta and speed."""
        i, k = np.unravel_index(int(np.argmax(self.amplitude)), self.amplitude.shape)
        return int(i), int(k)

    def change_db(self, values: np.ndarray) -> np.ndarray:
        """20 log10(values / values[0]) for (n_shift, ...) values: relative to Delta = 0
        (NaN where the configured value is 0)."""
        v = np.asarray(values, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            return 20 * np.log10(v / np.where(v[0] > 0, v[0], np.nan))


def over_dynamic_phase(total: np.ndarray, dynamic: np.ndarray, cols: tuple[int, ...], *,
                       shifts_deg: np.ndarray = PHASE_SHIFTS_DEG) -> PhaseSpread:
    """The resultant of outputs ``cols`` over Delta.

    Args:
      total: (n_win x n_out) complex prediction of one order at the configured deltas.
      dynamic: (n_win x n_out) its dynamic-imbalance part (RunUpResult.linear_dynamic).
      cols: the outputs of the resultant (analysis.runup.resultant_groups).
      shifts_deg: Delta values (deg), 0 first.
    """
    return PhaseSpread(np.asarray(shifts_deg, dtype=float),
                       resultant(shifted(total, dynamic, shifts_deg), cols))
