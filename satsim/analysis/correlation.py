"""Correlation of a model FRF with a measured one: common band, interpolation, dB difference,
FRAC and peak-frequency shifts."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks

from satsim.analysis.frf import band_mean, to_db

#: A peak must stand this far (dB) above the lowest points within PEAK_WINDOW_RATIO on either
#: side (before higher ground) to count: flatter humps (a heavily damped mode) have no
#: well-defined frequency under measurement noise (a 1.3 dB hump of the lumped chain moved
#: 1.5 % with 1 % noise; its 2.6 dB and sharper peaks < 0.2 %).
PEAK_PROMINENCE_DB = 2.0
#: Frequency ratio each side of a peak over which its prominence is measured (an octave).
PEAK_WINDOW_RATIO = 2.0
#: A measured peak is paired with a model peak only within this frequency ratio (either way);
#: further apart they are taken to be different modes.
MAX_PEAK_RATIO = 1.25
#: Peaks compared per output: the largest model peaks in the common band.
PEAK_COUNT = 3
#: A peak's frequency is the vertex of the parabola (dB against frequency) fitted by least
#: squares to the points between its two bases that lie within this many dB of its maximum
#: (its two neighbours at least): on a fine, noisy measured grid many points average the
#: noise out (noise dips below the threshold are left out, not ends of the window); on a
#: coarse grid it is the three-point parabola.
PEAK_FIT_DB = 1.0


def common_band(f_model: np.ndarray, f_measured: np.ndarray) -> tuple[float, float] | None:
    """[lo, hi] Hz covered by both grids, or None if they do not overlap."""
    lo = max(float(np.min(f_model)), float(np.min(f_measured)))
    hi = min(float(np.max(f_model)), float(np.max(f_measured)))
    return (lo, hi) if hi > lo else None


def interpolate(f_src: np.ndarray, h_src: np.ndarray, f_dst: np.ndarray) -> np.ndarray:
    """FRF ``h_src`` (n,) on ``f_src`` (n,) Hz at ``f_dst`` (m,) Hz, inside [f_src].

    Log-magnitude and unwrapped phase are interpolated linearly in frequency (both vary
    smoothly through a resonance, where real and imaginary parts swing). Real input stays real
    (a magnitude-only measurement).
    """
    f_src = np.asarray(f_src, dtype=float)
    order = np.argsort(f_src)
    f_src, h_src = f_src[order], np.asarray(h_src)[order]
    mag = np.abs(h_src)
    with np.errstate(divide="ignore"):
        logmag = np.interp(f_dst, f_src, np.log(np.where(mag > 0, mag, np.finfo(float).tiny)))
    if not np.iscomplexobj(h_src):
        return np.exp(logmag)
    phase = np.interp(f_dst, f_src, np.unwrap(np.angle(h_src)))
    return np.exp(logmag + 1j * phase)


def frac(h_model: np.ndarray, h_measured: np.ndarray) -> float:
    """Frequency response assurance criterion on a common grid (n,), 0..1:
    |sum conj(a) b|^2 / (sum |a|^2 sum |b|^2) (1 = same shape, any complex scale)."""
    a, b = np.asarray(h_model), np.asarray(h_measured)
    den = float(np.sum(np.abs(a) ** 2) * np.sum(np.abs(b) ** 2))
    return float(np.abs(np.sum(np.conj(a) * b)) ** 2 / den) if den > 0 else float("nan")


def mean_abs_db_difference(f_hz: np.ndarray, h_model: np.ndarray, h_measured: np.ndarray
                           ) -> float:
    """Frequency-weighted mean of |dB(model) - dB(measured)| over the grid (n,) (dB)."""
    f = np.asarray(f_hz, dtype=float)
    return band_mean(f, np.abs(to_db(h_model) - to_db(h_measured)), float(f[0]), float(f[-1]))


@dataclass(frozen=True)
class Peak:
    """A resonance peak: frequency (Hz, refined between grid points) and level (dB)."""

    frequency_hz: float
    value_db: float


def _base(f: np.ndarray, db: np.ndarray, i: int, step: int) -> int:
    """Index of the lowest point from peak i in direction ``step`` (-1, +1) within
    PEAK_WINDOW_RATIO in frequency, stopping before a point higher than the peak."""
    best = j = i
    while 0 <= j + step < len(f) and db[j + step] <= db[i]:
        j += step
        if max(f[j] / f[i], f[i] / f[j]) > PEAK_WINDOW_RATIO:
            break
        if db[j] < db[best]:
            best = j
    return best


def refined_peaks(f_hz: np.ndarray, h: np.ndarray) -> list[Peak]:
    """Prominent maxima of 20 log10|h| (n,) on an increasing grid f_hz (n,), largest first,
    each refined by a parabola in dB against frequency (PEAK_FIT_DB)."""
    f = np.asarray(f_hz, dtype=float)
    db = to_db(h)
    idx, _ = find_peaks(db)
    out = []
    for i in idx:
        lo, hi = _base(f, db, i, -1), _base(f, db, i, +1)
        if db[i] - max(db[lo], db[hi]) < PEAK_PROMINENCE_DB:
            continue
        j = np.arange(lo, hi + 1)
        j = j[(db[j] >= db[i] - PEAK_FIT_DB) | (np.abs(j - i) <= 1)]
        x, y = f[j] - f[i], db[j]
        a, b, c = np.polyfit(x, y, 2)
        if a < 0:
            dx = float(np.clip(-b / (2 * a), x[0], x[-1]))
            out.append(Peak(float(f[i] + dx), float(a * dx**2 + b * dx + c)))
        else:
            out.append(Peak(float(f[i]), float(db[i])))
    return sorted(out, key=lambda p: -p.value_db)


def peak_shifts(f_model: np.ndarray, h_model: np.ndarray, f_measured: np.ndarray,
                h_measured: np.ndarray, band: tuple[float, float], *,
                count: int = PEAK_COUNT) -> list[dict]:
    """The ``count`` largest model peaks in ``band`` and the measured peak paired with each
    (nearest in log frequency within MAX_PEAK_RATIO), each on its own grid.

    Returns:
      [{model_hz, model_db, measured_hz, measured_db, shift_hz, shift_percent}] with None for
      the measured fields where no measured peak pairs; shift = measured - model.
    """
    def inside(f, h):
        f = np.asarray(f, dtype=float)
        sel = (f >= band[0]) & (f <= band[1])
        return f[sel], np.asarray(h)[sel]

    model = refined_peaks(*inside(f_model, h_model))[:count]
    measured = refined_peaks(*inside(f_measured, h_measured))
    out = []
    for p in model:
        best = min(measured, key=lambda q: abs(np.log(q.frequency_hz / p.frequency_hz)),
                   default=None)
        if best is not None and max(best.frequency_hz / p.frequency_hz,
                                    p.frequency_hz / best.frequency_hz) > MAX_PEAK_RATIO:
            best = None
        row = {"model_hz": p.frequency_hz, "model_db": p.value_db, "measured_hz": None,
               "measured_db": None, "shift_hz": None, "shift_percent": None}
        if best is not None:
            row.update(measured_hz=best.frequency_hz, measured_db=best.value_db,
                       shift_hz=best.frequency_hz - p.frequency_hz,
                       shift_percent=100.0 * (best.frequency_hz / p.frequency_hz - 1.0))
        out.append(row)
    return sorted(out, key=lambda r: r["model_hz"])
