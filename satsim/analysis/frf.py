"""FRF records: complex responses per output, with dB/phase views, peaks and error measures."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import find_peaks

#: A peak must stand this far above its surroundings to be reported (dB).
PEAK_PROMINENCE_DB = 1.0


def to_db(h: np.ndarray) -> np.ndarray:
    """20 log10 |h|."""
    with np.errstate(divide="ignore"):
        return 20 * np.log10(np.abs(h))


@dataclass(frozen=True)
class OutputFrf:
    """One output's FRF on the sweep's frequency grid (complex, per unit drive).

    Attributes:
      name, unit: output name and FRF unit (e.g. "N/N", "m/s^2/N").
      response: (n_freqs,) the run's main result (time domain, or linear for
        method frequency_domain).
      linear: (n_freqs,) frequency-domain FRF of the linearised MuJoCo model.
      exact: (n_freqs,) independent reference solution, where one exists.
      transient_db: (n_freqs,) residual transient left in the dwell window, where simulated.
      reference, reference_label: a comparison curve that is not an exact solution (e.g. the
        paper's lumped model beside a multi-DOF run) and its legend text.
    """

    name: str
    unit: str
    response: np.ndarray
    linear: np.ndarray
    exact: np.ndarray | None = None
    transient_db: np.ndarray | None = None
    reference: np.ndarray | None = None
    reference_label: str | None = None

    @property
    def db(self) -> np.ndarray:
        return to_db(self.response)

    @property
    def phase_deg(self) -> np.ndarray:
        return np.degrees(np.angle(self.response))


@dataclass(frozen=True)
class SweepFrf:
    """All outputs of one sweep."""

    freqs_hz: np.ndarray
    outputs: tuple[OutputFrf, ...]
    method: str
    extra: dict = field(default_factory=dict)

    def output(self, name: str) -> OutputFrf:
        for o in self.outputs:
            if o.name == name:
                return o
        raise KeyError(name)


def peaks(freqs_hz: np.ndarray, h: np.ndarray) -> list[dict[str, float]]:
    """Local maxima of |h| in dB that stand PEAK_PROMINENCE_DB above their surroundings."""
    db = to_db(h)
    idx, _ = find_peaks(db, prominence=PEAK_PROMINENCE_DB)
    return [{"frequency_hz": float(freqs_hz[i]), "value_db": float(db[i])} for i in idx]


def band_mean(freqs_hz: np.ndarray, values: np.ndarray, lo: float, hi: float) -> float:
    """Mean of ``values`` over [lo, hi] Hz, weighted by frequency (trapezoid rule over the
    grid points in the band), so the result does not depend on the grid's spacing."""
    sel = (freqs_hz >= lo - 1e-9) & (freqs_hz <= hi + 1e-9)
    f, v = freqs_hz[sel], np.asarray(values)[sel]
    if len(f) < 2:
        raise ValueError(f"fewer than two frequencies in [{lo:g}, {hi:g}] Hz")
    return float(np.trapezoid(v, f) / (f[-1] - f[0]))


def band_mean_db(freqs_hz: np.ndarray, h: np.ndarray, lo: float, hi: float) -> float:
    """Frequency-weighted mean of 20 log10|h| over [lo, hi] Hz (see band_mean)."""
    return band_mean(freqs_hz, to_db(h), lo, hi)


def max_abs_error_db(a: np.ndarray, b: np.ndarray) -> float:
    """max |dB(a) - dB(b)| over the grid."""
    return float(np.max(np.abs(to_db(a) - to_db(b))))
