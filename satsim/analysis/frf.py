"""FRF records: complex responses per output, with dB/phase views, peaks and error measures."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.signal import find_peaks

#: A peak must stand this far above its surroundings to be reported (dB).
PEAK_PROMINENCE_DB = 1.0
#: A line's time-domain value is trusted when its residual transient (``transient_db``) is at
#: least this far below the response: a complex error of 1 % of |H| moves the magnitude by at
#: most 0.09 dB and the phase by at most 0.6 deg, inside the 0.1 dB accuracy the tests hold.
TRUST_THRESHOLD_DB = -40.0
#: transient_db below this is round-off (a transient that left no trace), shown as the floor.
TRANSIENT_FLOOR_DB = -200.0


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
      transient_db: (n_freqs,) residual transient of the time-domain value, in dB re the
        response: 20 log10(|transient left in the complex value| / |response|)
        (``relative_change_db`` of the simulation's two estimates), where simulated; above
        TRUST_THRESHOLD_DB the line's value cannot be trusted (``untrusted``).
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

    @property
    def untrusted(self) -> np.ndarray:
        """(n_freqs,) bool: lines whose residual transient is above TRUST_THRESHOLD_DB (all
        False where no transient was measured)."""
        if self.transient_db is None:
            return np.zeros(len(self.response), dtype=bool)
        return ~(np.asarray(self.transient_db) <= TRUST_THRESHOLD_DB)  # NaN: untrusted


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


def relative_change_db(a: np.ndarray, b: np.ndarray, response: np.ndarray) -> np.ndarray:
    """(n_freqs,) 20 log10(||a - b|| / ||response||): two estimates a, b of the complex
    response (n_freqs x n_components: a resultant's components) whose difference is the
    transient left in it, relative to the response, in dB re the response; at least
    TRANSIENT_FLOOR_DB."""
    def norm(x: np.ndarray) -> np.ndarray:
        x = np.asarray(x)
        return np.linalg.norm(x.reshape(len(x), -1), axis=1)

    change, size = norm(np.asarray(a) - np.asarray(b)), norm(response)
    with np.errstate(divide="ignore", invalid="ignore"):
        db = 20 * np.log10(change / size)
    return np.where(np.isnan(db) & (change == 0), TRANSIENT_FLOOR_DB,
                    np.maximum(db, TRANSIENT_FLOOR_DB))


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


def resultant(components: np.ndarray, cols: tuple[int, ...] | None = None) -> np.ndarray:
    """sqrt(sum_c |h_c|^2) over the last axis (only its columns ``cols`` if given): the
    magnitude of the resultant of x, y, z components (an FRF's or an order track's)."""
    h = np.asarray(components)
    if cols is not None:
        h = h[..., list(cols)]
    return np.sqrt(np.sum(np.abs(h) ** 2, axis=-1))
