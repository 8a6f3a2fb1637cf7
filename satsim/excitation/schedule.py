"""Wheel speed schedules: a run-up's speed profile as angle, speed and acceleration against
time (pure numpy; the simulation drives the wheels with it, the order tracking and the
scenario checks read its plateaus and angles)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.scenario.schema import ProfileKind, SpeedProfile

RAD_S_PER_RPM = 2 * np.pi / 60.0  # rad/s per rpm

#: Fraction of each plateau of a stepped profile spent changing speed (raised-cosine
#: acceleration: speed, acceleration and torque are continuous).
STEP_TRANSITION_FRACTION = 0.25

# ------------------------------------------------------------------------------ schedules


@dataclass(frozen=True)
class SpeedSchedule:
    """Piecewise wheel speed: segment j runs from starts[j] for durations[j] seconds, from
    speed omega0[j] by delta[j] (rad/s), with constant acceleration or, where ``smooth``,
    raised-cosine acceleration (zero at both ends).

    Attributes:
      plateaus: (n x 3) [t_steady_start, t_end, Omega] of every constant-speed part (s, rad/s).
    """

    starts: np.ndarray
    durations: np.ndarray
    omega0: np.ndarray
    delta: np.ndarray
    smooth: np.ndarray
    phi0: np.ndarray
    plateaus: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.starts[-1] + self.durations[-1])

    def __call__(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Angle phi (rad), speed Omega (rad/s), acceleration (rad/s^2) at times t (any shape)."""
        t = np.asarray(t, dtype=float)
        j = np.clip(np.searchsorted(self.starts, t, side="right") - 1, 0, len(self.starts) - 1)
        tau = self.durations[j]
        dt = t - self.starts[j]
        s = dt / tau
        w0, dw, smooth = self.omega0[j], self.delta[j], self.smooth[j]
        two_pi_s = 2 * np.pi * s
        # Constant acceleration.
        om_lin = w0 + dw * s
        ph_lin = w0 * dt + 0.5 * dw * tau * s**2
        # Raised-cosine acceleration: Omega = w0 + dw (s - sin(2 pi s) / 2 pi).
        om_cos = w0 + dw * (s - np.sin(two_pi_s) / (2 * np.pi))
        ph_cos = w0 * dt + dw * tau * (0.5 * s**2 + (np.cos(two_pi_s) - 1) / (4 * np.pi**2))
        al_cos = dw / tau * (1 - np.cos(two_pi_s))
        omega = np.where(smooth, om_cos, om_lin)
        phi = self.phi0[j] + np.where(smooth, ph_cos, ph_lin)
        alpha = np.where(smooth, al_cos, dw / tau)
        return phi, omega, alpha


def _schedule(starts, durations, omega0, delta, smooth, plateaus) -> SpeedSchedule:
    starts, durations, omega0, delta = (np.asarray(x, dtype=float)
                                        for x in (starts, durations, omega0, delta))
    smooth = np.asarray(smooth, dtype=bool)
    # Angle gained over a segment: omega0 tau + delta tau / 2 for either acceleration shape.
    gain = omega0 * durations + 0.5 * delta * durations
    phi0 = np.concatenate([[0.0], np.cumsum(gain)[:-1]])
    return SpeedSchedule(starts, durations, omega0, delta, smooth, phi0,
                         np.asarray(plateaus, dtype=float).reshape(-1, 3))


def speed_schedule(profile: SpeedProfile) -> SpeedSchedule:
    """The scenario's speed profile as a schedule.

    linear: start_rpm to stop_rpm at constant acceleration over duration_s.
    stepped: ``steps`` plateaus at speeds evenly spaced from start_rpm to stop_rpm, each
    duration_s / steps long; each after the first begins with a raised-cosine speed change
    over STEP_TRANSITION_FRACTION of it.
    """
    w0, w1 = profile.start_rpm * RAD_S_PER_RPM, profile.stop_rpm * RAD_S_PER_RPM
    T = profile.duration_s
    if profile.kind == ProfileKind.LINEAR:
        return _schedule([0.0], [T], [w0], [w1 - w0], [False], np.zeros((0, 3)))
    n = profile.steps
    levels = np.linspace(w0, w1, n)
    period = T / n
    tr = STEP_TRANSITION_FRACTION * period
    starts, durs, om0, dl, sm, plateaus = [], [], [], [], [], []
    for k in range(n):
        t0 = k * period
        if k == 0:
            starts.append(t0), durs.append(period), om0.append(levels[0]), dl.append(0.0)
            sm.append(False)
            plateaus.append([t0, t0 + period, levels[0]])
            continue
        starts += [t0, t0 + tr]
        durs += [tr, period - tr]
        om0 += [levels[k - 1], levels[k]]
        dl += [levels[k] - levels[k - 1], 0.0]
        sm += [True, False]
        plateaus.append([t0 + tr, t0 + period, levels[k]])
    return _schedule(starts, durs, om0, dl, sm, plateaus)
