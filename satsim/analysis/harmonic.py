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


def transient_columns(t: np.ndarray, freq_hz: float, poles: np.ndarray | None) -> np.ndarray:
    """(n_samples x m) free-decay terms e^{sigma tau} cos/sin(w_d tau), tau = t - t[0].

    One pair per pole s = sigma + i w_d (Im s >= 0) of the linearised model, leaving out poles
    the window cannot tell apart from the drive (|w_d - w| below one window bandwidth while
    decaying less than e-fold over the window), zero poles (the offset covers them), poles
    above Nyquist, and poles that have decayed by e^-40 within the first sample spacing.
    Slow poles that look like the offset or a drift stay in: they are collinear with each
    other, not with the drive, so least squares still separates the drive.
    """
    if poles is None or len(poles) == 0:
        return np.zeros((len(t), 0))
    tau = t - t[0]
    span = tau[-1] if len(tau) > 1 else 1.0
    dt = tau[1] if len(tau) > 1 else span
    w = 2 * np.pi * freq_hz
    bandwidth = 2 * np.pi / span
    cols = []
    for s in np.asarray(poles, dtype=complex):
        sigma, wd = s.real, abs(s.imag)
        slow = -sigma * span < 1.0
        if abs(s) < 1e-9 * (w + 1.0):
            continue  # the offset column
        if abs(wd - w) < bandwidth and slow:
            continue  # looks like the drive
        if wd * dt > np.pi or -sigma * dt > 40:
            continue
        env = np.exp(sigma * tau)
        cols.append(env * np.cos(wd * tau))
        if wd > 0:
            cols.append(env * np.sin(wd * tau))
    return np.column_stack(cols) if cols else np.zeros((len(t), 0))


def fit_harmonic(t: np.ndarray, y: np.ndarray, freq_hz: float,
                 poles: np.ndarray | None = None) -> HarmonicFit:
    """Fit offset + a cos(wt) + b sin(wt) (+ free decays at ``poles``) to each column of y.

    y: (n_samples x n_signals). With Im(Y e^{iwt}) = Re(Y) sin(wt) + Im(Y) cos(wt): Y = b + i a.
    ``poles`` (complex, rad/s) adds the model's free-decay terms, so a transient still in the
    window is fitted out instead of leaking into Y.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    y2 = y.reshape(len(t), -1)
    w = 2 * np.pi * freq_hz
    A = np.column_stack([np.ones_like(t), np.cos(w * t), np.sin(w * t),
                         transient_columns(t, freq_hz, poles)])
    coef, *_ = np.linalg.lstsq(A, y2, rcond=None)
    resid = y2 - A @ coef
    coef = coef[:3]
    shape = y.shape[1:]
    return HarmonicFit(
        amplitude=(coef[2] + 1j * coef[1]).reshape(shape),
        offset=coef[0].reshape(shape),
        residual_rms=np.sqrt(np.mean(resid**2, axis=0)).reshape(shape),
    )
