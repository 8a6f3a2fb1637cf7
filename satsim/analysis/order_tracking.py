"""Order tracking of run-up responses: amplitude and phase at orders h of the wheel speed.

In each short window the signal is fitted by weighted least squares with
y(t) ~ c + sum_h Im(A_h e^{i h phi(t)}), phi(t) the measured wheel angle (phase-integrated:
exact for any speed history). A window spans a whole number of revolutions (sliding windows
on a sweep, the settled part of each plateau on a stepped profile); on a sweep a Hann
weighting keeps non-synchronous content (transients, other orders) out of the fit. Also:
short-time amplitude spectra for a waterfall plot.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TWO_PI = 2 * np.pi


@dataclass(frozen=True)
class OrderTrack:
    """Tracked orders, one row per window.

    Attributes:
      time_s: (n_win,) window centres (s).
      speed: (n_win,) weighted mean wheel speed over the window (rad/s).
      orders: (n_ord,) orders h.
      amplitude: (n_win x n_ord x n_ch) complex: y ~ offset + sum_h Im(amplitude e^{i h phi}).
      offset: (n_win x n_ch) constant part.
      residual_rms: (n_win x n_ch) what the fit leaves.
      revolutions: (n_win,) window lengths in revolutions.
    """

    time_s: np.ndarray
    speed: np.ndarray
    orders: np.ndarray
    amplitude: np.ndarray
    offset: np.ndarray
    residual_rms: np.ndarray
    revolutions: np.ndarray

    @property
    def rpm(self) -> np.ndarray:
        return self.speed * 60.0 / TWO_PI

    @property
    def frequency_hz(self) -> np.ndarray:
        """(n_win x n_ord) h Omega / 2 pi."""
        return self.speed[:, None] * self.orders[None, :] / TWO_PI


def _check_angle(angle: np.ndarray) -> None:
    if angle.ndim != 1 or angle.size < 4:
        raise ValueError(f"angle must be 1-D with at least 4 samples, got shape {angle.shape}")
    if np.any(np.diff(angle) <= 0):
        raise ValueError("order tracking needs a wheel angle that increases (speed > 0)")


def sliding_windows(angle: np.ndarray, *, revolutions: float,
                    hop: float) -> list[tuple[int, int]]:
    """Index ranges [i0, i1) of windows ``revolutions`` long, every ``hop`` revolutions."""
    angle = np.asarray(angle, dtype=float)
    _check_angle(angle)
    if revolutions <= 0 or hop <= 0:
        raise ValueError(f"revolutions and hop must be > 0, got {revolutions}, {hop}")
    span = TWO_PI * revolutions
    starts = np.arange(angle[0], angle[-1] - span + 1e-12, TWO_PI * hop)
    i0 = np.searchsorted(angle, starts)
    i1 = np.searchsorted(angle, starts + span)
    return [(int(a), int(b)) for a, b in zip(i0, i1) if b - a >= 4]


def plateau_windows(time_s: np.ndarray, angle: np.ndarray,
                    spans: np.ndarray) -> list[tuple[int, int]]:
    """One window per time span [t0, t1]: the whole revolutions that end at t1."""
    t = np.asarray(time_s, dtype=float)
    angle = np.asarray(angle, dtype=float)
    _check_angle(angle)
    out = []
    for t0, t1 in np.asarray(spans, dtype=float).reshape(-1, 2):
        i0, i1 = np.searchsorted(t, t0), np.searchsorted(t, t1, side="right")
        if i1 - i0 < 4:
            raise ValueError(f"span [{t0:g}, {t1:g}] s holds fewer than 4 samples")
        revs = np.floor((angle[i1 - 1] - angle[i0]) / TWO_PI)
        if revs < 1:
            raise ValueError(f"span [{t0:g}, {t1:g}] s holds less than one revolution")
        start = np.searchsorted(angle, angle[i1 - 1] - TWO_PI * revs)
        out.append((int(start), int(i1)))
    return out


def track_orders(time_s: np.ndarray, angle: np.ndarray, speed: np.ndarray, y: np.ndarray,
                 orders, windows: list[tuple[int, int]], *, taper: str = "hann",
                 rates: np.ndarray | None = None) -> OrderTrack:
    """Fit every order in every window.

    Args:
      time_s, angle, speed: (n,) samples: time, wheel angle (rad), wheel speed (rad/s).
      y: (n x n_ch) signals.
      orders: (n_ord,) orders h (> 0).
      windows: index ranges [i0, i1).
      taper: "hann" or "none" (rectangular; exact for whole revolutions at constant speed).
      rates: optional (n x n_ch) signals whose time derivative is part of y; their order
        amplitudes R become i h Omega R (quasi-steady) and are added.
    """
    t = np.asarray(time_s, dtype=float)
    phi = np.asarray(angle, dtype=float)
    w = np.asarray(speed, dtype=float)
    y = np.asarray(y, dtype=float).reshape(len(t), -1)
    h = np.atleast_1d(np.asarray(orders, dtype=float))
    if np.any(h <= 0):
        raise ValueError(f"orders must be > 0, got {h.tolist()}")
    if taper not in ("hann", "none"):
        raise ValueError(f"taper must be 'hann' or 'none', got {taper!r}")
    if not windows:
        raise ValueError("no windows to track: the record is shorter than one window")
    sig = y if rates is None else np.hstack([y, np.asarray(rates, float).reshape(len(t), -1)])
    n_ch = y.shape[1]
    nw, no = len(windows), len(h)
    amp = np.zeros((nw, no, n_ch), dtype=complex)
    off = np.zeros((nw, n_ch))
    res = np.zeros((nw, n_ch))
    tc, wc, revs = np.zeros(nw), np.zeros(nw), np.zeros(nw)
    for k, (i0, i1) in enumerate(windows):
        p = phi[i0:i1]
        n = i1 - i0
        weight = np.hanning(n + 2)[1:-1] if taper == "hann" else np.ones(n)
        cols = [np.ones(n)]
        for hh in h:
            cols += [np.cos(hh * p), np.sin(hh * p)]
        A = np.column_stack(cols)
        sw = np.sqrt(weight)[:, None]
        coef, *_ = np.linalg.lstsq(A * sw, sig[i0:i1] * sw, rcond=None)
        fit = coef[1::2] * 1j + coef[2::2]  # (n_ord x n_sig): A = b + i a
        wbar = float(np.sum(weight * w[i0:i1]) / np.sum(weight))
        a = fit[:, :n_ch]
        if rates is not None:
            a = a + 1j * h[:, None] * wbar * fit[:, n_ch:]
        amp[k] = a
        off[k] = coef[0, :n_ch]
        resid = (sig[i0:i1] - A @ coef)[:, :n_ch]
        res[k] = np.sqrt(np.sum(weight[:, None] * resid**2, axis=0) / np.sum(weight))
        tc[k] = float(np.sum(weight * t[i0:i1]) / np.sum(weight))
        wc[k] = wbar
        revs[k] = (p[-1] - p[0]) / TWO_PI
    return OrderTrack(time_s=tc, speed=wc, orders=h, amplitude=amp, offset=off,
                      residual_rms=res, revolutions=revs)


@dataclass(frozen=True)
class Waterfall:
    """Short-time amplitude spectra against wheel speed.

    Attributes:
      rpm: (n_slices,) wheel speed at each slice centre; time_s: (n_slices,).
      freqs_hz: (n_freqs,); amplitude: (n_slices x n_freqs) peak amplitude per bin (Hann,
        amplitude-normalised: a sinusoid of amplitude A on a bin reads A).
    """

    rpm: np.ndarray
    time_s: np.ndarray
    freqs_hz: np.ndarray
    amplitude: np.ndarray


def waterfall(time_s: np.ndarray, speed: np.ndarray, y: np.ndarray, *, window_s: float,
              slices: int, fmax_hz: float | None = None) -> Waterfall:
    """Amplitude spectra of y (n,) in ``slices`` Hann windows of ``window_s`` seconds, evenly
    spread over the record (uniform sampling assumed)."""
    t = np.asarray(time_s, dtype=float)
    y = np.asarray(y, dtype=float)
    dt = float(np.median(np.diff(t)))
    n = round(window_s / dt)
    if n < 8 or n > len(t):
        raise ValueError(f"window_s = {window_s:g} s gives {n} samples; the record has {len(t)}")
    starts = np.linspace(0, len(t) - n, max(1, slices)).astype(int)
    win = np.hanning(n)
    nfft = int(2 ** np.ceil(np.log2(4 * n)))
    freqs = np.fft.rfftfreq(nfft, dt)
    keep = freqs <= (fmax_hz if fmax_hz else freqs[-1])
    spectra = np.empty((len(starts), int(keep.sum())))
    rpm = np.empty(len(starts))
    tc = np.empty(len(starts))
    for k, i0 in enumerate(starts):
        seg = y[i0:i0 + n]
        seg = (seg - np.mean(seg)) * win
        spectra[k] = (2.0 / win.sum()) * np.abs(np.fft.rfft(seg, nfft))[keep]
        rpm[k] = float(np.mean(speed[i0:i0 + n])) * 60 / TWO_PI
        tc[k] = float(np.mean(t[i0:i0 + n]))
    return Waterfall(rpm=rpm, time_s=tc, freqs_hz=freqs[keep], amplitude=spectra)
