"""Least-squares amplitude and phase of a sampled signal at a known frequency."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class HarmonicFit:
    """y(t) ~ offset + Im(amplitude e^{i w t}).

    Attributes:
      amplitude: (n_signals,) complex amplitude.
      offset: (n_signals,) constant part.
      residual_rms: (n_signals,) RMS of what the fit leaves.
    """

    amplitude: np.ndarray
    offset: np.ndarray
    residual_rms: np.ndarray


def fit_harmonic(t: np.ndarray, y: np.ndarray, freq_hz: float) -> HarmonicFit:
    """Fit offset + a cos(wt) + b sin(wt) to each column of y (n_samples x n_signals).

    With Im(Y e^{iwt}) = Re(Y) sin(wt) + Im(Y) cos(wt): Y = b + i a.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    y2 = y.reshape(len(t), -1)
    w = 2 * np.pi * freq_hz
    A = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t)])
    coef, *_ = np.linalg.lstsq(A, y2, rcond=None)
    resid = y2 - A @ coef
    shape = y.shape[1:]
    return HarmonicFit(
        amplitude=(coef[2] + 1j * coef[1]).reshape(shape),
        offset=coef[0].reshape(shape),
        residual_rms=np.sqrt(np.mean(resid**2, axis=0)).reshape(shape),
    )
