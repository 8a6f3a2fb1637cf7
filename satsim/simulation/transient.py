"""What a decaying transient still leaves in a periodic estimate, from estimates over shifted windows.

A one-period DFT at line k of a periodic response plus free decays e^{s t}, taken over windows
that end ``shift`` steps apart (each referred to its own start time), is Y_k + sum_m c_m q_m^j:
the steady-state value plus one geometric sequence per decay, q_m = e^{(s_m - i w_k) shift h}.
The differences d_j between neighbouring windows hold only the decays; where the slowest of
them dominates (at the end of the record, the fast ones have died out) the last window still
carries d_last q / (1 - q), q = d_last / d_before (magnitudes: an upper bound for one decay).
"""

from __future__ import annotations

import numpy as np

#: Differences below this fraction of the estimate are round-off: the transient is gone.
ROUND_OFF = 1e-10
#: Largest per-shift decay ratio extrapolated: a slower decay (or none: an undamped mode's
#: leakage that only rotates from window to window) counts as this one, so the residual is
#: at most 1 / (1 - MAX_RATIO) = 20 times the last difference.
MAX_RATIO = 0.95


def residual(estimates: np.ndarray) -> np.ndarray:
    """Estimated transient left in the last estimate: |c q^n| of the slowest decay.

    Args:
      estimates: (n_windows >= 3, ...) complex estimates of the same quantities over windows
        ending equally far apart, oldest first.
    Returns:
      (...) magnitude of the transient still in ``estimates[-1]``: |d_last| q / (1 - q) with
      q the larger of the last two ratios |d_j+1 / d_j| (the slower decay), at most
      MAX_RATIO; |d_last| where the differences are round-off.
    """
    y = np.asarray(estimates)
    if y.shape[0] < 3:
        raise ValueError(f"need at least 3 windows, got {y.shape[0]}")
    d = np.abs(np.diff(y, axis=0))
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = d[1:] / d[:-1]
    q = np.nan_to_num(np.max(ratios[-2:], axis=0), nan=MAX_RATIO, posinf=MAX_RATIO)
    q = np.minimum(q, MAX_RATIO)
    settled = d[-2:].max(axis=0) <= ROUND_OFF * np.abs(y[-1])
    return np.where(settled, d[-1], d[-1] * q / (1.0 - q))
