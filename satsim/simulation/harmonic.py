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
    other, not with the drive, so least squares still separates the drive. Columns come
    farthest from the drive frequency first (see ``separable_prefix``).
    """
    if poles is None or len(poles) == 0:
        return np.zeros((len(t), 0))
    tau = t - t[0]
    span = tau[-1] if len(tau) > 1 else 1.0
    dt = tau[1] if len(tau) > 1 else span
    w = 2 * np.pi * freq_hz
    bandwidth = 2 * np.pi / span
    cols = []
    ordered = np.asarray(poles, dtype=complex)
    for s in ordered[np.argsort(-np.abs(np.abs(ordered.imag) - w), kind="stable")]:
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


#: Least share of the drive's cos/sin columns that the free-decay columns may leave unexplained
#: (norm ratio). Below it the window cannot tell the drive from the transients: a few-cycle
#: window on a mesh with dozens of modes near the drive made the fit err by 70 dB (cube).
MIN_DRIVE_SEPARATION = 0.5


def separable_prefix(transient: np.ndarray, drive: np.ndarray) -> int:
    """How many leading transient columns keep every drive column at least
    MIN_DRIVE_SEPARATION (norm ratio) outside their span."""
    if transient.shape[1] == 0:
        return 0
    Q, _ = np.linalg.qr(transient)
    c2 = (Q.T @ drive) ** 2  # (m x n_drive) energy of each drive column along q_j
    left = 1.0 - np.cumsum(c2, axis=0) / np.sum(drive**2, axis=0)
    ok = np.all(left >= MIN_DRIVE_SEPARATION**2, axis=1)
    return int(np.argmin(ok)) if not ok.all() else transient.shape[1]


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
    drive = np.column_stack([np.cos(w * t), np.sin(w * t)])
    T = transient_columns(t, freq_hz, poles)
    T = T[:, :separable_prefix(T, drive)]
    A = np.column_stack([np.ones_like(t), drive, T])
    coef, *_ = np.linalg.lstsq(A, y2, rcond=None)
    resid = y2 - A @ coef
    coef = coef[:3]
    shape = y.shape[1:]
    return HarmonicFit(
        amplitude=(coef[2] + 1j * coef[1]).reshape(shape),
        offset=coef[0].reshape(shape),
        residual_rms=np.sqrt(np.mean(resid**2, axis=0)).reshape(shape),
    )
