"""Run-up order-tracking analysis: the tracking windows a speed schedule leaves after
settling, which windows sit near a resonance or in a sweep transient, waterfalls, the x/y/z
output groups of resultants and means over the speed range (``order_tracking`` does the
tracking)."""

from __future__ import annotations

import numpy as np

from satsim.analysis import order_tracking as ot
from satsim.analysis.campbell import Campbell, Crossing
from satsim.analysis.speed_map import quantities
from satsim.errors import ScenarioError
from satsim.excitation.schedule import RAD_S_PER_RPM, SpeedSchedule, speed_schedule
from satsim.scenario.schema import ProfileKind, Scenario
from satsim.simulation.runup import RunUpRecord

#: Order-tracking window on a sweep (revolutions of the wheel) and its hop. Four turns
#: separate integer orders under a Hann weighting while the speed changes little within a
#: window (<= 1.4 % at 1000 rpm on the shipped 1000 -> 8000 rpm, 20 s sweep).
WINDOW_REVOLUTIONS = 4.0
WINDOW_HOP = 2.0
#: Waterfall: slices over the run; each slice lasts this many revolutions at the lowest
#: speed (at least WATERFALL_MIN_WINDOW_S, at most a quarter of the run).
WATERFALL_SLICES = 60
WATERFALL_REVOLUTIONS = 8.0
WATERFALL_MIN_WINDOW_S = 0.1
#: Modes count as resonances (for near_resonance) up to this damping ratio: above it the
#: response has no marked peak (none at all for zeta > 1/sqrt(2)). "Near" = the order's
#: frequency within f_n (1 +- 2 zeta): twice the half-power half-width.
RESONANCE_MAX_DAMPING = 0.3
RESONANCE_HALF_WIDTHS = 2.0
#: Where an order line crosses a mode faster than quasi-steady, the response does not follow
#: the steady state: near the mode and after the crossing, while the mode rings freely (decay
#: time 1 / (zeta omega)) and the order moves on. "Near" is the wider of the band
#: f_n +- RESONANCE_HALF_WIDTHS zeta f_n and f_n +- sqrt(r): a fast sweep (rate r, Hz/s)
#: spreads the resonance over about sqrt(r) Hz, the frequency it sweeps in the time 1/sqrt(r)
#: an undamped mode needs to build up (measured on the rigid cube: errors up to 2.8 dB at
#: 2 Hz below an 80 Hz plate mode with zeta 0.008, r = 19.4 Hz/s). Windows there, or up to
#: this many decay times after the crossing, are flagged ``sweep_transient`` (e^-5 < 1 %).
RINGING_DECAY_TIMES = 5.0
#: Outputs whose predicted order amplitude is below this fraction of the largest output of
#: the same unit are left out of dB error measures (e.g. the axial force of a radial load).
NEGLIGIBLE_FRACTION = 1e-3


def settling_time(scenario: Scenario) -> float:
    """Time (s) before order tracking starts: the larger of ``analysis.settle.min_time_s``
    and ``analysis.settle.cycles`` revolutions at the start speed."""
    a = scenario.analysis
    w0 = a.run_up.profile.start_rpm * RAD_S_PER_RPM
    return max(a.settle.min_time_s, a.settle.cycles * 2 * np.pi / w0)


def window_problems(scenario: Scenario) -> list[str]:
    """Why the sweep leaves no order-tracking window after settling (the windows ``windows``
    takes from the record, predicted from the speed schedule); [] when it leaves some."""
    prof = scenario.analysis.run_up.profile
    schedule = speed_schedule(prof)
    settle_t = settling_time(scenario)
    if prof.kind == ProfileKind.LINEAR:
        hop, span = 2 * np.pi * WINDOW_HOP, 2 * np.pi * WINDOW_REVOLUTIONS
        phi_settle = float(schedule(min(settle_t, prof.duration_s))[0])
        phi_end = float(schedule(prof.duration_s)[0])
        first = np.ceil(phi_settle / hop - 1e-9) * hop
        if settle_t < prof.duration_s and first + span <= phi_end:
            return []
        revs = max(phi_end - phi_settle, 0.0) / (2 * np.pi)
        return [f"analysis.run_up.profile.duration_s: {prof.duration_s:g} s leaves no "
                f"{WINDOW_REVOLUTIONS:g}-revolution order-tracking window after settling "
                f"({settle_t:g} s, analysis.settle): the wheel turns {revs:.3g} revolutions "
                f"after it; allowed: at least {WINDOW_REVOLUTIONS + WINDOW_HOP:g} (windows "
                f"start every {WINDOW_HOP:g}); lengthen duration_s or shorten analysis.settle"]
    for t0, t1, level in schedule.plateaus:
        steady = t1 - (t0 + settle_t)
        if steady <= 0:
            return [f"analysis.settle: settling time {settle_t:g} s is longer than a plateau's "
                    f"steady part ({t1 - t0:.4g} s); lengthen "
                    f"analysis.run_up.profile.duration_s, lower analysis.run_up.profile.steps "
                    f"or shorten analysis.settle.min_time_s"]
        if level * steady < 2 * np.pi:
            return [f"analysis.run_up.profile.duration_s: the plateau at "
                    f"{level / RAD_S_PER_RPM:g} rpm "
                    f"turns the wheel {level * steady / (2 * np.pi):.3g} revolutions after "
                    f"settling; allowed: at least 1; lengthen duration_s, lower "
                    f"analysis.run_up.profile.steps or shorten analysis.settle"]
    return []


def windows(scenario: Scenario, record: RunUpRecord, schedule: SpeedSchedule,
            settle_t: float) -> tuple[list[tuple[int, int]], str]:
    """Order-tracking windows after the settling time, and their taper."""
    prof = scenario.analysis.run_up.profile
    if prof.kind == ProfileKind.LINEAR:
        found = ot.sliding_windows(record.angle, revolutions=WINDOW_REVOLUTIONS,
                                   hop=WINDOW_HOP)
        found = [(i0, i1) for i0, i1 in found if record.time_s[i0] >= settle_t]
        taper = "hann"
    else:
        spans = schedule.plateaus[:, :2].copy()
        spans[:, 0] += settle_t
        if np.any(spans[:, 0] >= spans[:, 1]):
            raise ScenarioError(
                f"analysis.settle: settling time {settle_t:g} s is longer than a plateau's "
                f"steady part; lengthen analysis.run_up.profile.duration_s or shorten "
                f"analysis.settle.min_time_s")
        found = ot.plateau_windows(record.time_s, record.angle, spans)
        taper = "none"
    if not found:
        raise ScenarioError(
            f"analysis.run_up.profile.duration_s: {prof.duration_s:g} s leaves no "
            f"{WINDOW_REVOLUTIONS:g}-revolution window after settling ({settle_t:g} s)")
    return found, taper


def near_resonance(track: ot.OrderTrack, camp: Campbell | None) -> np.ndarray:
    """(n_win x n_ord): the order frequency lies within f_n (1 +- 2 zeta) of a mode with
    zeta <= RESONANCE_MAX_DAMPING (Campbell curves interpolated to each window's speed)."""
    out = np.zeros((len(track.time_s), len(track.orders)), dtype=bool)
    if camp is None:
        return out
    for j in range(camp.freqs_hz.shape[1]):
        fn = np.interp(track.rpm, camp.rpm, camp.freqs_hz[:, j])[:, None]
        z = np.interp(track.rpm, camp.rpm, camp.damping_ratios[:, j])[:, None]
        hit = np.abs(track.frequency_hz - fn) <= RESONANCE_HALF_WIDTHS * z * fn
        out |= hit & (z <= RESONANCE_MAX_DAMPING)
    return out


def sweep_transients(track: ot.OrderTrack, crossings: tuple[Crossing, ...]) -> np.ndarray:
    """(n_win x n_ord): windows near a mode crossed faster than quasi-steady or up to
    RINGING_DECAY_TIMES decay times 1 / (zeta omega) after the crossing (its time from the
    tracked speeds); see RINGING_DECAY_TIMES."""
    out = np.zeros((len(track.time_s), len(track.orders)), dtype=bool)
    order = np.argsort(track.rpm)
    for c in crossings:
        if c.quasi_steady or not c.damping_ratio > 0:
            continue
        j = int(np.argmin(np.abs(track.orders - c.order)))
        half = max(RESONANCE_HALF_WIDTHS * c.damping_ratio * c.freq_hz,
                   np.sqrt(c.sweep_rate_hz_s))
        band = np.abs(track.frequency_hz[:, j] - c.freq_hz) <= half
        t_c = np.interp(c.rpm, track.rpm[order], track.time_s[order])
        tau = 1.0 / (c.damping_ratio * 2 * np.pi * c.freq_hz)
        out[:, j] |= band | ((track.time_s >= t_c)
                             & (track.time_s <= t_c + RINGING_DECAY_TIMES * tau))
    return out


def waterfalls(record: RunUpRecord, schedule: SpeedSchedule, names, low_speed: float,
                fmax_hz: float) -> dict[str, ot.Waterfall]:
    win_s = min(max(WATERFALL_MIN_WINDOW_S, WATERFALL_REVOLUTIONS * 2 * np.pi / low_speed),
                0.25 * schedule.duration)
    if record.time_s[-1] - record.time_s[0] <= win_s:
        return {}
    return {name: ot.waterfall(record.time_s, record.speed, record.outputs[:, c],
                               window_s=win_s, slices=WATERFALL_SLICES, fmax_hz=fmax_hz)
            for c, name in enumerate(names)}


def resultant_groups(reports, names: tuple[str, ...]) -> dict[str, tuple[int, ...]]:
    """The resultants among a wheel-driven model's quantities (``GeneratedModel.report_list()``,
    modelgen.types.wheel_quantities: x/y/z triples such as ``accel_top``, a payload's line of
    sight), {name: output columns}: the speed map's ``quantities`` of several outputs."""
    return {q: cols for q, cols in quantities(reports, names).items() if len(cols) > 1}


def mean_over_speed(rpm: np.ndarray, values: np.ndarray) -> float:
    """Mean of ``values`` over the speed range (trapezoid rule in rpm, so it does not depend
    on where the windows fall); the plain mean where the speed does not vary."""
    if np.shape(rpm) != np.shape(values):
        raise ValueError(f"mean_over_speed: {np.shape(values)} values at {np.shape(rpm)} speeds")
    order = np.argsort(rpm)
    x, y = np.asarray(rpm, float)[order], np.asarray(values, float)[order]
    if x[-1] - x[0] <= 1e-9 * max(abs(x[-1]), 1.0):
        return float(np.mean(y))
    return float(np.trapezoid(y, x) / (x[-1] - x[0]))


def significant(linear: np.ndarray, units: tuple[str, ...]) -> np.ndarray:
    """(n_ord x n_out) bool: outputs whose predicted amplitude (``linear``: n_win x n_ord x
    n_out, as RunUpResult.linear) is not negligible (see NEGLIGIBLE_FRACTION) for that order,
    among outputs of the same unit (``units``: (n_out,))."""
    peak = np.max(np.abs(linear), axis=0)  # (n_ord x n_out)
    out = np.zeros_like(peak, dtype=bool)
    unit = np.array(units)
    for u in set(units):
        cols = unit == u
        ref = np.max(peak[:, cols], axis=1, keepdims=True)
        out[:, cols] = peak[:, cols] > NEGLIGIBLE_FRACTION * np.where(ref > 0, ref, np.inf)
    return out
