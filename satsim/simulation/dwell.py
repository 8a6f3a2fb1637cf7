"""Time-domain sine dwell: drive each frequency, step MuJoCo, keep the outputs of the window.

All frequencies run as one batch (``stepping.run_chunked``: mujoco.rollout on native threads,
in chunks of steps so memory stays bounded; frequencies that finish drop out of the batch).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from satsim.scenario.schema import Analysis, InitialState
from satsim.simulation import linear
from satsim.simulation.drive import drive_fundamental, drive_samples, feedthrough
from satsim.simulation.harmonic import fit_harmonic
from satsim.simulation.plant import Plant
from satsim.simulation.records import Recording, Trace, divergence_message, dwell_trace
from satsim.simulation.stepping import run_chunked, state_at
from satsim.simulation.threads import one_thread, thread_count


@dataclass(frozen=True)
class DwellPlan:
    """Step counts of one dwell: ``settle`` steps discarded, then ``window`` steps fitted."""

    freq_hz: float
    settle: int
    window: int

    @property
    def total(self) -> int:
        return self.settle + self.window


def plan_dwell(freq_hz: float, analysis: Analysis) -> DwellPlan:
    """Settle for max(settle.cycles periods, settle.min_time_s); fit max(dwell.cycles, ...)."""
    h = analysis.timestep_s
    period = 1.0 / freq_hz
    settle_t = max(analysis.settle.cycles * period, analysis.settle.min_time_s)
    # Whole periods in the window keep the sin/cos columns orthogonal.
    window_t = max(analysis.dwell.cycles * period, analysis.dwell.min_time_s)
    window_t = math.ceil(window_t / period - 1e-9) * period
    return DwellPlan(freq_hz, round(settle_t / h), max(round(window_t / h), 4))


def simulated_time(freqs_hz: np.ndarray, analysis: Analysis) -> float:
    """Simulated seconds of one input's dwells at ``freqs_hz``, summed (what ``sine_dwells``
    reports progress in)."""
    return sum(plan_dwell(float(f), analysis).total for f in freqs_hz) * analysis.timestep_s


@dataclass(frozen=True)
class DwellResult:
    """Steady-state responses from the time domain.

    Attributes:
      freqs_hz: (n_freqs,)
      response: (n_freqs x n_outputs) complex output amplitude per unit drive amplitude,
        convention y(t) = Im(response * F e^{i 2 pi f t}).
      residual: (n_freqs x n_outputs) what the window holds beyond the fitted model (drive
        plus free decays), as the largest error it can put into ``response``: the amplitude of
        a sine at the drive frequency with the fit residual's RMS (``residual_bound``).
      steps: (n_freqs,) time steps simulated per frequency.
      traces: one Trace per frequency when a Recording was asked for, else empty.
    """

    freqs_hz: np.ndarray
    response: np.ndarray
    residual: np.ndarray
    steps: np.ndarray
    traces: tuple[Trace, ...] = ()


def initial_states(plant: Plant, lin: linear.LinearModel, plans: list[DwellPlan],
                   analysis: Analysis, input_index: int) -> np.ndarray:
    """Full-physics initial state per frequency (n_freqs x nstate).

    ``linear_steady_state``: q(0) = Im(X), qdot(0) = w Re(X), the steady state of the
    linearised model under F sin(wt), so only the (small) difference between the MuJoCo
    integrator's response and the linear one has to decay.
    """
    force = np.zeros(lin.B.shape[1])
    force[input_index] = analysis.force_amplitude_n
    out = []
    for plan in plans:
        if analysis.settle.initial_state is InitialState.LINEAR_STEADY_STATE:
            X = linear.steady_state(lin, plan.freq_hz, force)
            out.append(state_at(plant.model, X.imag, 2 * np.pi * plan.freq_hz * X.real))
        else:
            out.append(state_at(plant.model, np.zeros(lin.nv), np.zeros(lin.nv)))
    return np.array(out)


def sine_dwell(plant: Plant, lin: linear.LinearModel, freqs_hz: np.ndarray, analysis: Analysis,
               *, input_index: int = 0,
               progress: Callable[[int], None] | None = None,
               record: Recording | None = None) -> DwellResult:
    """Run one sine dwell per frequency of one drive input (see ``sine_dwells``)."""
    return sine_dwells(plant, lin, freqs_hz, analysis, input_indices=[input_index],
                       progress=progress, record=record)[0]


def sine_dwells(plant: Plant, lin: linear.LinearModel, freqs_hz: np.ndarray,
                analysis: Analysis, *, input_indices: list[int],
                progress: Callable[[int], None] | None = None,
                record: Recording | None = None) -> list[DwellResult]:
    """Run one sine dwell per (input, frequency) and fit the steady-state amplitude and phase.

    Every input's dwells run in one batch, so the threads share all of them (the longest
    dwell no longer bounds each input's batch).

    Args:
      plant: compiled model with output maps.
      lin: its linearisation (initial states, divergence hints).
      freqs_hz: (n_freqs,) drive frequencies.
      analysis: timestep, settling, dwell and thread settings.
      input_indices: the drive inputs, each excited on its own.
      progress: called with the simulated seconds stepped since the last call, summed over
        the dwells (``simulated_time`` per input in all).
      record: keep decimated traces of the end of each dwell (for logs).
    Returns:
      one DwellResult per input, in the order of ``input_indices``.
    """
    freq_plans = [plan_dwell(float(f), analysis) for f in freqs_hz]
    batch = _batch(freq_plans, input_indices, analysis)
    windows, kept = _step_batch(plant, lin, analysis, batch, freq_plans, input_indices,
                                progress, record)
    fitted = _fit_batch(plant, lin, analysis, batch, windows)
    results = []
    nf, n_out = len(freq_plans), len(plant.output_names)
    for k, j in enumerate(input_indices):
        rows = range(k * nf, (k + 1) * nf)
        response, residual = (np.array([fitted[i][c] for i in rows]).reshape(nf, n_out)
                              for c in range(2))
        traces = ()
        if kept is not None:
            traces = tuple(dwell_trace(plant.model, batch.plans[i].freq_hz,
                                       plant.input_names[j], kept[i]) for i in rows)
        results.append(DwellResult(np.array([p.freq_hz for p in freq_plans]), response,
                                   residual, np.array([p.total for p in freq_plans]), traces))
    return results


@dataclass(frozen=True)
class _Batch:
    """The dwells of one batch: member i drives input ``member_input[i]`` on ``plans[i]``
    at ``omega[i]`` (rad/s), its held drive's fundamental ``fundamental[i]`` times the
    sample amplitude."""

    plans: list[DwellPlan]
    member_input: np.ndarray
    omega: np.ndarray
    fundamental: np.ndarray
    amp: float
    h: float


def _batch(freq_plans: list[DwellPlan], input_indices: list[int], analysis: Analysis) -> _Batch:
    """Every (input, frequency) of ``sine_dwells`` as one batch of members."""
    h = analysis.timestep_s
    plans = [p for _ in input_indices for p in freq_plans]  # member = (input, frequency)
    return _Batch(plans=plans,
                  member_input=np.repeat(np.asarray(input_indices, dtype=int), len(freq_plans)),
                  omega=2 * np.pi * np.array([p.freq_hz for p in plans]),
                  fundamental=np.array([drive_fundamental(p.freq_hz, h) for p in plans]),
                  amp=analysis.force_amplitude_n, h=h)


def _step_batch(plant: Plant, lin: linear.LinearModel, analysis: Analysis, batch: _Batch,
                freq_plans: list[DwellPlan], input_indices: list[int],
                progress: Callable[[int], None] | None, record: Recording | None
                ) -> tuple[list[np.ndarray], list[list[tuple]] | None]:
    """Step every member; its window's [W0 s + offset, W1 s] and (``record``) kept frames."""
    plans, member_input, omega, amp, h = (batch.plans, batch.member_input, batch.omega,
                                          batch.amp, batch.h)
    patterns = plant.G[member_input]  # ctrl per unit drive, (members x nu)
    n_out = len(plant.output_names)
    # Per sample: the sensor part W0 s + offset and the rate part W1 s (differentiated after
    # the fit, exactly, as i w times its amplitude).
    W = np.vstack([plant.W0, plant.W1])
    offsets = np.concatenate([plant.offsets, np.zeros(n_out)])
    windows = [np.empty((p.window, 2 * n_out)) for p in plans]
    feeds = {j: feedthrough(plant, lin, j) for j in input_indices}
    keep = [_record_steps(p, h, record) for p in plans] if record else None
    kept: list[list[tuple]] = [[] for _ in plans]

    def control(idx: np.ndarray, t: np.ndarray) -> np.ndarray:
        drive = amp * drive_samples(omega[idx, None], t, h)
        return drive[:, :, None] * patterns[idx, None, :]

    def on_chunk(i, step0, t, ctrl, state, sens) -> None:
        drive = amp * drive_samples(omega[i], t, h)
        # Sensors read the held sample u_k at t_k; replace it by the drive's fundamental at
        # t_k so direct-feedthrough outputs share the states' timing.
        u_fund = amp * batch.fundamental[i] * np.sin(omega[i] * t)
        y = sens @ W.T + offsets + np.outer(u_fund - drive, feeds[member_input[i]])
        lo = plans[i].settle - step0  # index of the first window sample in this chunk
        take = slice(max(lo, 0), len(t))
        start = max(-lo, 0)
        n = take.stop - take.start
        if n > 0:
            windows[i][start:start + n] = y[take]
        if keep is not None:
            sel = np.flatnonzero(np.isin(np.arange(step0, step0 + len(t)), keep[i]))
            if sel.size:
                kept[i].append((t[sel], drive[sel], sens[sel], state[sel]))

    def diverged(i: int, step: int, last: np.ndarray) -> str:
        return divergence_message(plant, lin, analysis, f"sine dwell at {plans[i].freq_hz:g} Hz",
                                  step, last)

    x0 = np.vstack([initial_states(plant, lin, freq_plans, analysis, j) for j in input_indices])
    run_chunked(plant.model, x0, np.array([p.total for p in plans]), control, on_chunk,
                timestep=h, nthread=analysis.threads, diverged=diverged,
                step_progress=(lambda k: progress(k * h)) if progress else None)
    return windows, (kept if keep is not None else None)


def _fit_batch(plant: Plant, lin: linear.LinearModel, analysis: Analysis, batch: _Batch,
               windows: list[np.ndarray]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each member's response and the bound on what its window's unexplained part can have
    put into it (``residual_bound``)."""
    model_poles = lin.free_decay_poles

    def fits(i: int) -> tuple[np.ndarray, np.ndarray]:
        plan = batch.plans[i]
        t = (plan.settle + np.arange(plan.window)) * batch.h
        scale = batch.amp * batch.fundamental[i]
        fit = fit_harmonic(t, windows[i], plan.freq_hz, model_poles)
        combine = _combiner(plant, plan.freq_hz, scale, int(batch.member_input[i]))
        return combine(fit.amplitude), residual_bound(fit.residual_rms, plan.freq_hz, scale)

    # The least-squares fits release the GIL: spread them over the same threads as the steps,
    # each with a one-thread BLAS (nested BLAS threads oversubscribe the cores).
    with one_thread(), ThreadPoolExecutor(max_workers=thread_count(analysis.threads)) as pool:
        return list(pool.map(fits, range(len(batch.plans))))


def _record_steps(plan: DwellPlan, h: float, record: Recording) -> np.ndarray:
    steps_per_period = 1.0 / (plan.freq_hz * h)
    decim = max(1, round(steps_per_period / record.frames_per_period))
    count = round(record.periods * steps_per_period)
    start = max(plan.settle, plan.total - count)
    return np.arange(start, plan.total, decim)


def residual_bound(residual_rms: np.ndarray, freq_hz: float, scale: float) -> np.ndarray:
    """(n_outputs,) the most a fit residual of RMS ``residual_rms`` (2 n_outputs: the sensor
    and rate parts, as fitted) can move an output's amplitude per unit drive: a sine at the
    drive frequency of that RMS has amplitude sqrt(2) RMS; the rate part counts w times."""
    n = len(residual_rms) // 2
    w = 2 * np.pi * freq_hz
    return np.sqrt(2) * (residual_rms[:n] + w * residual_rms[n:]) / abs(scale)


def _combiner(plant: Plant, freq_hz: float, scale: float, input_index: int):
    """Amplitudes of [W0 s, W1 s] -> output per unit drive: (Z0 + i w Z1) / scale + Wu u."""
    n = len(plant.output_names)
    w = 2 * np.pi * freq_hz
    direct = plant.Wu[:, input_index]
    return lambda Z: (Z[:n] + 1j * w * Z[n:]) / scale + direct
