"""Periodic multisine: every frequency line at once, FRF per line from whole periods.

u(t) = A sum_k sin(w_k t + phi_k), w_k = 2 pi k df, Schroeder phases phi_k = -pi k (k-1) / K.
One period T = 1/df holds every line exactly (no leakage). Under Euler the run starts on
the periodic orbit of the Euler step itself (``euler_periodic_states``): nothing is left to
decay, so one measured period is split between the runs (run r steps its share from the
orbit state at its own phase, in parallel threads) and the joined period gives the FRF; the
state mismatch where one run ends and the next began is all the transient the joined period
can hold, and ``junction_states`` turns it into each line's error (exact for the linearised
step), the transient check. Other integrators start from the linearised model's periodic
steady state, and what must decay is the discrete-vs-linear difference: each run steps whole
periods from its own phase, the last period gives the FRF, the one before it (if run) shows
what transient is left, and with one period the difference between two runs is the check.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.sparse
import scipy.sparse.linalg

from satsim import numerical
from satsim.scenario.schema import Analysis, InitialState, Integrator, MultisinePhases
from satsim.simulation import krylov, linear, transient
from satsim.simulation.drive import drive_fundamental, feedthrough
from satsim.simulation.krylov import apply_basis, extend_basis, pencil_residuals, pencil_solve
from satsim.simulation.plant import Plant
from satsim.simulation.records import Recording, Trace, divergence_message
from satsim.simulation.stepping import run_chunked, state_at
from satsim.simulation.threads import thread_count

#: Most frames kept for logs from the last period (bounds log size on large meshes).
MAX_RECORDED_FRAMES = 1000
#: One-period windows over the last two periods (ending a quarter period apart) from which
#: the transient left in the last period is extrapolated (simulation.transient.residual).
RESIDUAL_WINDOWS = 5


def recording_decimation(steps_per_period: int, timestep: float, top_hz: float,
                         frames_per_period: int) -> int:
    """Keep every n-th step of the last multisine period: ``frames_per_period`` frames per
    period of the highest line, at most MAX_RECORDED_FRAMES frames in all."""
    wanted = max(1, int(1.0 / (top_hz * frames_per_period * timestep)))
    return max(wanted, -(-steps_per_period // MAX_RECORDED_FRAMES))


@dataclass(frozen=True)
class MultisineDesign:
    """Lines and timing of a periodic multisine.

    Attributes:
      harmonics: (K,) integer line numbers k (frequency k * resolution_hz).
      resolution_hz: df = 1 / period, adjusted so the period is a whole number of steps.
      steps_per_period: N.
      phases: (K,) phase of each line (rad).
    """

    harmonics: np.ndarray
    resolution_hz: float
    steps_per_period: int
    phases: np.ndarray

    @property
    def freqs_hz(self) -> np.ndarray:
        return self.harmonics * self.resolution_hz


def design(freqs_hz: np.ndarray, analysis: Analysis) -> MultisineDesign:
    """Snap the requested frequencies to lines k df (df = analysis.multisine.resolution_hz)."""
    ms = analysis.multisine
    h = analysis.timestep_s
    n = max(2, round(1.0 / (ms.resolution_hz * h)))
    df = 1.0 / (n * h)
    k = np.unique(np.maximum(1, np.round(np.asarray(freqs_hz) / df).astype(int)))
    if ms.phases == MultisinePhases.SCHROEDER:
        phases = -np.pi * k * (k - 1) / len(k)
    else:
        phases = np.random.default_rng(ms.seed).uniform(0, 2 * np.pi, len(k))
    return MultisineDesign(harmonics=k, resolution_hz=df, steps_per_period=n, phases=phases)


def splits_period(analysis: Analysis) -> bool:
    """One measured period, nothing discarded, Euler started from the linearised steady state
    (its own periodic orbit where that solve converges): the period is split between the
    runs (run r steps its share of it from the orbit at its own phase) and the joins carry
    the transient check (``junction_states``; it holds from any start, so a start off the
    orbit shows as flagged lines, not as a wrong FRF)."""
    ms = analysis.multisine
    return (analysis.integrator is Integrator.EULER and ms.periods == 1
            and ms.settle_periods == 0
            and analysis.settle.initial_state is InitialState.LINEAR_STEADY_STATE)


def run_count(analysis: Analysis) -> int:
    """Parallel runs of the multisine (``analysis.multisine.runs``; 0: one per available core,
    and where the period is not split at least two when one period is measured, so the
    result carries a transient check)."""
    ms = analysis.multisine
    if ms.runs > 0:
        return ms.runs
    if splits_period(analysis):
        return thread_count(analysis.threads)
    return max(2 if ms.periods == 1 else 1, thread_count(analysis.threads))


def simulated_time(freqs_hz: np.ndarray, analysis: Analysis) -> float:
    """Simulated seconds of one input's multisine (settling and measured periods of every
    run; a split period once in all): what ``run_multisine`` reports progress in."""
    ms = analysis.multisine
    period = design(freqs_hz, analysis).steps_per_period * analysis.timestep_s
    if splits_period(analysis):
        return period
    return run_count(analysis) * (ms.settle_periods + ms.periods) * period


@dataclass(frozen=True)
class MultisineResult:
    """FRF per line (n_lines x n_outputs).

    Attributes:
      response: split period (``splits_period``): the DFT of the joined period; else the
        mean over the runs of each run's last period.
      check: two estimates whose difference is the residual transient: split period:
        ``response`` and ``response`` less the transient the joins leave in it (exact for
        the linearised Euler step: ``junction_states``); two or more periods: ``response``
        plus the transient its runs' last periods still hold (extrapolated from shifted
        one-period windows over the last two periods: simulation.transient) and ``response``;
        else the first two runs' last periods; both ``response`` for a single run of one
        period (no check).
      steps: steps taken over all runs.
    """

    freqs_hz: np.ndarray
    response: np.ndarray
    check: tuple[np.ndarray, np.ndarray]
    steps: int
    traces: tuple[Trace, ...] = ()
    runs: int = 1


@numerical.stage("multisine")
def run_multisine(plant: Plant, lin: linear.LinearModel, freqs_hz: np.ndarray,
                  analysis: Analysis, *, input_index: int = 0,
                  progress: Callable[[float], None] | None = None,
                  record: Recording | None = None,
                  unit_states: np.ndarray | None = None) -> MultisineResult:
    """Simulate settle + measured periods of the multisine and return the FRF per line.

    ``unit_states`` (n_lines x nv), the linearised X per unit input at each line, saves
    re-solving them for the initial state when the caller has them already. ``progress`` is
    called with the simulated seconds stepped since the last call (``simulated_time`` in all).
    """
    setup = _setup(plant, lin, freqs_hz, analysis, input_index, progress, record)
    runs = run_count(analysis)
    # The joins' check knows positions and velocities: a model with actuator activations
    # steps whole periods instead (at least two runs, so it still has a check).
    if splits_period(analysis) and plant.model.na == 0:
        return _split_period(setup, min(runs, setup.N), unit_states)
    if splits_period(analysis):  # counted for a split period: whole periods need two
        runs = max(runs, 2)
    return _whole_periods(setup, runs, unit_states)


@dataclass(frozen=True)
class _Setup:
    """What both multisine algorithms share: the design, one period of the drive, the
    output maps and the recording settings.

    Attributes:
      w: (K,) line frequencies (rad/s).
      held: (N,) one period of the held drive (sampled at step midpoints).
      fund: (N,) one period of the drive's fundamentals (sinc-corrected) at the steps.
      drive: (K x 1) complex drive per line (amplitude, sinc and phase).
      pattern: (nu,) ctrl per unit drive of the input.
      W, offsets: the sensor and rate maps stacked (2 n_outputs x nsensordata) and their
        offsets; feed: (n_outputs,) the input's direct feedthrough.
      decim: record every decim-th step of the kept period (1 without a Recording).
    """

    plant: Plant
    lin: linear.LinearModel
    analysis: Analysis
    des: MultisineDesign
    input_index: int
    amp: float
    w: np.ndarray
    held: np.ndarray
    fund: np.ndarray
    drive: np.ndarray
    pattern: np.ndarray
    W: np.ndarray
    offsets: np.ndarray
    feed: np.ndarray
    decim: int
    record: Recording | None
    progress: Callable[[float], None] | None

    @property
    def h(self) -> float:
        """Time step (s)."""
        return self.analysis.timestep_s

    @property
    def N(self) -> int:
        """Steps per period."""
        return self.des.steps_per_period

    @property
    def n_out(self) -> int:
        """Number of outputs."""
        return len(self.plant.output_names)

    def starts(self, runs: int) -> np.ndarray:
        """First step of each of ``runs`` runs, evenly spaced over the period."""
        return np.array([round(r * self.N / runs) for r in range(runs)])

    def initial_states(self, start: np.ndarray, unit_states: np.ndarray | None) -> np.ndarray:
        """Full-physics state of each run at its start step (``_initial_states``)."""
        return _initial_states(self.plant, self.lin, self.des, self.analysis, self.amp, start,
                               self.input_index, unit_states)

    def outputs(self, phase: np.ndarray, sens: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The held drive u and the recorded columns y (W s + offsets + feedthrough of the
        fundamental less the held drive) of a chunk's steps at phases ``phase``."""
        u = self.held[phase]
        return u, sens @ self.W.T + self.offsets + np.outer(self.fund[phase] - u, self.feed)

    def step(self, x0: np.ndarray, start: np.ndarray, steps_of: np.ndarray,
             on_chunk: Callable) -> None:
        """Step every run (one thread each) from ``x0``, run r from phase ``start[r]`` for
        ``steps_of[r]`` steps, each chunk to ``on_chunk`` (``stepping.run_chunked``)."""
        h, N, plant, progress = self.h, self.N, self.plant, self.progress

        def control(idx: np.ndarray, t: np.ndarray) -> np.ndarray:
            steps = (np.rint(t / h).astype(int) + start[idx][:, None]) % N
            return self.held[steps][:, :, None] * self.pattern[None, None, :]

        run_chunked(plant.model, x0, steps_of, control, on_chunk, timestep=h,
                    nthread=len(start),
                    diverged=lambda i, k, s: divergence_message(plant, self.lin, self.analysis,
                                                                "multisine", k, s),
                    step_progress=(lambda k: progress(k * h)) if progress else None)

    def lines(self, F: np.ndarray) -> np.ndarray:
        """Outputs per unit drive from the DFT sum_n y_n e^(-i w n h) of the recorded
        columns over one period (absolute step n)."""
        n_out = self.n_out
        Z = 1j * (2.0 / self.N) * F  # Im-convention amplitudes
        return (Z[:, :n_out] + 1j * self.w[:, None] * Z[:, n_out:]) / self.drive

    def per_period(self, block: np.ndarray, t0: float) -> np.ndarray:
        """FRF per line of one period of recorded columns starting at absolute time t0."""
        F = np.fft.rfft(block, axis=0)[self.des.harmonics]  # (K x 2 n_out)
        return (self.lines(F * np.exp(-1j * self.w * t0)[:, None])
                + self.plant.Wu[:, self.input_index][None, :])

    def traces(self, kept: list[tuple]) -> tuple[Trace, ...]:
        """The kept (time, drive, sensors, state) frames in time order as one Trace."""
        if self.record is None or not kept:
            return ()
        t, u, s, x = (np.concatenate([p[k] for p in kept]) for k in range(4))
        order = np.argsort(t, kind="stable")
        t, u, s, x = t[order], u[order], s[order], x[order]
        m = self.plant.model
        return (Trace(freq_hz=float(self.des.resolution_hz),
                      input_name=self.plant.input_names[self.input_index],
                      time_s=t, drive_n=u, sensordata=s, state_time_s=x[:, 0],
                      qpos=x[:, 1:1 + m.nq], qvel=x[:, 1 + m.nq:1 + m.nq + m.nv]),)


def _setup(plant: Plant, lin: linear.LinearModel, freqs_hz: np.ndarray, analysis: Analysis,
           input_index: int, progress: Callable[[float], None] | None,
           record: Recording | None) -> _Setup:
    """Design the multisine and sample one period of its drive (see _Setup)."""
    h = analysis.timestep_s
    des = design(freqs_hz, analysis)
    N = des.steps_per_period
    w = 2 * np.pi * des.freqs_hz
    amp = analysis.force_amplitude_n
    sinc = np.array([drive_fundamental(f, h) for f in des.freqs_hz])
    n_step = np.arange(N)
    n_out = len(plant.output_names)
    decim = (recording_decimation(N, h, float(des.freqs_hz.max()), record.frames_per_period)
             if record is not None else 1)
    return _Setup(plant=plant, lin=lin, analysis=analysis, des=des, input_index=input_index,
                  amp=amp, w=w, held=amp * _sum_sines(w, des.phases, (n_step + 0.5) * h),
                  fund=amp * _sum_sines(w, des.phases, n_step * h, sinc),
                  drive=(amp * sinc * np.exp(1j * des.phases))[:, None],
                  pattern=plant.G[input_index], W=np.vstack([plant.W0, plant.W1]),
                  offsets=np.concatenate([plant.offsets, np.zeros(n_out)]),
                  feed=feedthrough(plant, lin, input_index), decim=decim, record=record,
                  progress=progress)


def _split_period(s: _Setup, runs: int, unit_states: np.ndarray | None) -> MultisineResult:
    """Split one period between the runs (Euler, from its periodic orbit): the joined
    period's DFT, and the joins' transient check (``junction_states``)."""
    N, h = s.N, s.h
    start = s.starts(runs)
    steps_of = np.diff(np.append(start, N))  # run r steps from its start to the next run's
    window = np.empty((N, 2 * s.n_out))  # the joined period, indexed by phase
    kept: list[tuple] = []
    x0 = s.initial_states(start, unit_states)
    x0[:, 0] = start * h  # the joined period's traces carry absolute times
    ends = np.empty_like(x0)

    def on_chunk(i, step0, t, ctrl, state, sens) -> None:
        phase = (np.arange(step0, step0 + len(t)) + start[i]) % N
        u, y = s.outputs(phase, sens)
        window[phase] = y
        rec = phase % s.decim == 0
        if s.record is not None and rec.any():
            kept.append((phase[rec] * h, u[rec], sens[rec], state[rec]))
        if step0 + len(t) == steps_of[i]:
            ends[i] = state[-1]

    s.step(x0, start, steps_of, on_chunk)
    response = s.per_period(window, 0.0)
    # The transient the joins leave: its states' DFT, then the sensors' and outputs'.
    lin = s.lin
    jq, jv = _joins(s.plant.model, ends, x0[(np.arange(runs) + 1) % runs])
    Q, V, A = junction_states(s.plant.model, lin, s.des.freqs_hz, h, start + steps_of, jq, jv)
    S = Q @ lin.Sq.T + V @ lin.Sv.T + A @ lin.Sa.T
    return MultisineResult(freqs_hz=s.des.freqs_hz, response=response,
                           check=(response, response - s.lines(S @ s.W.T)),
                           steps=int(steps_of.sum()), traces=s.traces(kept), runs=runs)


def _whole_periods(s: _Setup, runs: int, unit_states: np.ndarray | None) -> MultisineResult:
    """Every run steps every period from its own phase: the mean of the runs' last periods,
    and the transient check of ``_run_check``."""
    ms = s.analysis.multisine
    N, h = s.N, s.h
    periods = ms.settle_periods + ms.periods
    total = periods * N
    start = s.starts(runs)
    steps_of = np.full(runs, total)
    keep_from = (periods - min(ms.periods, 2)) * N  # the last (up to) two periods
    window = np.empty((runs, total - keep_from, 2 * s.n_out))  # each run's kept periods
    kept: list[tuple] = []
    x0 = s.initial_states(start, unit_states)

    def on_chunk(i, step0, t, ctrl, state, sens) -> None:
        steps = np.arange(step0, step0 + len(t))
        u, y = s.outputs((steps + start[i]) % N, sens)
        sel = steps >= keep_from
        window[i, steps[sel] - keep_from] = y[sel]
        last = steps >= total - N
        rec = last & ((steps - (total - N)) % s.decim == 0) if i == 0 else np.zeros_like(last)
        if s.record is not None and rec.any():
            kept.append((t[rec], u[rec], sens[rec], state[rec]))

    s.step(x0, start, steps_of, on_chunk)
    # Each run's time origin is its start step: the DFT phase is referred to absolute time.
    last = [s.per_period(window[r, -N:], (start[r] + total - N) * h) for r in range(runs)]
    return MultisineResult(freqs_hz=s.des.freqs_hz, response=np.mean(last, axis=0),
                           check=_run_check(window, last, s.per_period, start, keep_from, N, h),
                           steps=int(steps_of.sum()), traces=s.traces(kept), runs=runs)


def _run_check(window: np.ndarray, last: list[np.ndarray], per_period, start: np.ndarray,
               keep_from: int, N: int, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The transient check of whole-period runs (``MultisineResult.check``)."""
    response = np.mean(last, axis=0)
    if window.shape[1] >= 2 * N:
        # What each run's last period still holds of the decaying transient, from windows
        # RESIDUAL_WINDOWS - 1 quarter periods apart over the last two periods (see
        # simulation.transient); check = (response + that, response).
        shift = N // (RESIDUAL_WINDOWS - 1)
        left = np.mean([transient.residual(np.array([
            per_period(window[r, N - j * shift:2 * N - j * shift],
                       (start[r] + keep_from + N - j * shift) * h)
            for j in range(RESIDUAL_WINDOWS - 1, -1, -1)])) for r in range(len(last))], axis=0)
        return response + left, response
    if len(last) >= 2:
        return last[0], last[1]
    return response, response


def _initial_states(plant: Plant, lin: linear.LinearModel, des: MultisineDesign,
                    analysis: Analysis, amp: float, start: np.ndarray, input_index: int,
                    unit_states: np.ndarray | None) -> np.ndarray:
    """Full-physics state of each run at its start step (state time 0)."""
    h = analysis.timestep_s
    if analysis.settle.initial_state is not InitialState.LINEAR_STEADY_STATE:
        return np.tile(state_at(plant.model, np.zeros(lin.nv), np.zeros(lin.nv)), (len(start), 1))
    if unit_states is None:
        unit_states = np.array([linear.steady_state_unit(lin, f, input_index)
                                for f in des.freqs_hz])
    discrete_h = None
    if analysis.integrator is Integrator.EULER:
        # Start on the periodic orbit of the Euler step itself, not the continuous one:
        # then nothing is left to decay (else the O(w h) mismatch decays at the modes'
        # own rates, over seconds for lightly damped plate modes).
        euler, residual = euler_periodic_states(plant.model, lin, des.freqs_hz, h,
                                                input_index, unit_states)
        if np.max(residual) <= EULER_STATE_RTOL:
            unit_states, discrete_h = euler, h
    return np.array([state_at(plant.model, *_periodic_state(lin, des, amp, unit_states,
                                                             s0 * h, discrete_h=discrete_h))
                     for s0 in start])


def _joins(model: mujoco.MjModel, ends: np.ndarray, nexts: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """(runs x nv) position and velocity differences, end state of each run less the start
    state of the run that takes over from it (positions in the tangent space)."""
    nq, nv = model.nq, model.nv
    dq = np.empty((len(ends), nv))
    for r, (a, b) in enumerate(zip(ends, nexts)):
        mujoco.mj_differentiatePos(model, dq[r], 1.0, b[1:1 + nq], a[1:1 + nq])
    return dq, ends[:, 1 + nq:1 + nq + nv] - nexts[:, 1 + nq:1 + nq + nv]


def _sum_sines(w: np.ndarray, phases: np.ndarray, t: np.ndarray,
               scale: np.ndarray | None = None, block: int = 4096) -> np.ndarray:
    """sum_k scale_k sin(w_k t + phi_k) at times t, in blocks to bound memory."""
    scale = np.ones_like(w) if scale is None else scale
    out = np.empty(len(t))
    for i in range(0, len(t), block):
        tt = t[i:i + block]
        out[i:i + block] = np.sin(np.outer(tt, w) + phases) @ scale
    return out


def _periodic_state(lin, des: MultisineDesign, amp: float, unit_states: np.ndarray,
                    t0: float = 0.0, *,
                    discrete_h: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """q(t0), qdot(t0) of the periodic steady state.

    Continuous (``discrete_h`` None): Im sum_k X_k e^(i w_k t0), Im sum_k i w_k X_k e^(i w_k t0),
    X_k the linear state per unit of the sinc-corrected fundamental. Euler's orbit
    (``discrete_h`` = h, X_k from ``euler_periodic_states``): the held drive of step n is
    sampled at t_n + h/2, so Q_k = X_k e^(i w_k (t0 + h/2)), and q_(n+1) = q_n + h v_(n+1)
    gives V_k = Q_k (1 - e^(-i w_k h)) / h."""
    q = np.zeros(lin.nv, dtype=complex)
    v = np.zeros(lin.nv, dtype=complex)
    for k, (f, p) in enumerate(zip(des.freqs_hz, des.phases)):
        unit = unit_states[k]
        w = 2 * np.pi * f
        if discrete_h is None:
            X = amp * np.exp(1j * (p + w * t0)) * unit
            q += X
            v += 1j * w * X
        else:
            X = amp * np.exp(1j * (p + w * (t0 + 0.5 * discrete_h))) * unit
            q += X
            v += X * (1 - np.exp(-1j * w * discrete_h)) / discrete_h
    return q.imag, v.imag


#: Largest relative residual ||Z_h X - b|| / ||b|| accepted for Euler's periodic states
#: (above it the run starts from the continuous steady state, as for the other integrators).
EULER_STATE_RTOL = 1e-3


def euler_operators(w: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(w_e^2, s_c) of MuJoCo's semi-implicit Euler step on M q'' + C q' + K q = B u at
    steady state e^(i w n h): q_(n+1) = q_n + h v_(n+1), M (v_(n+1) - v_n) = h (B u_n - K q_n -
    C v_n) give (K + s_c C - w_e^2 M) Q = B U with w_e^2 = 4 sin^2(w h / 2) / h^2 and
    s_c = (1 - e^(-i w h)) / h (both -> w^2 and i w as h -> 0)."""
    w = np.asarray(w, dtype=float)
    return (2 * np.sin(0.5 * w * h) / h) ** 2, (1 - np.exp(-1j * w * h)) / h


def euler_mass(model: mujoco.MjModel, M, h: float):
    """The mass Euler's velocity update sees: M + h D where MuJoCo treats joint damping D
    implicitly (``eulerdamp``, on unless disabled)."""
    if not model.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_EULERDAMP:
        damping = np.asarray(model.dof_damping, dtype=float)
        if damping.any():
            return M + h * scipy.sparse.diags(damping)
    return M


@numerical.stage("multisine periodic start")
def euler_periodic_states(model, lin, freqs_hz: np.ndarray, h: float, input_index: int,
                          continuous: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """States X_k (n_lines x nv) per unit input of Euler's periodic orbit at each line, and
    the relative residual of each (n_lines,).

    Solved in the span of the continuous states ``continuous`` (n_lines x nv, the Euler
    states differ from them by O(w h)), the residual checked on the full matrices.
    """
    K, M, C = lin.sparse
    b = lin.B[:, [input_index]].astype(float)
    X = np.asarray(continuous)
    V = extend_basis(np.zeros((lin.nv, 0)), np.hstack([X.real.T, X.imag.T, b]))
    states, residual = _euler_in_basis(K, euler_mass(model, M, h), C, b, V,
                                       2 * np.pi * np.asarray(freqs_hz), h)
    return states[:, :, 0], residual


def _euler_in_basis(K, M, C, B: np.ndarray, V: np.ndarray, w: np.ndarray, h: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """X (n x nv x n_rhs) solving Euler's (K + s_c C - w_e^2 M) X = B in the span of V, and
    the relative residual at each frequency on the full matrices."""
    KV, MV, CV = (np.asarray(A @ V) for A in (K, M, C))
    we2, sc = euler_operators(w, h)
    q = pencil_solve(V.T @ KV, V.T @ MV, V.T @ CV, V.T @ B, -we2, sc)
    return apply_basis(V, q), pencil_residuals(KV, MV, CV, B, q, -we2, sc)


#: Relative residual of the join-transient solves (the check needs a few digits at most).
JUNCTION_RTOL = 1e-3


def euler_solve(K, M, C, B: np.ndarray, freqs_hz: np.ndarray, h: float,
                rtol: float = JUNCTION_RTOL) -> np.ndarray:
    """X (n_freqs x nv x n_rhs) solving Euler's (K + s_c C - w_e^2 M) X = B at each line.

    Small systems: dense solves. Large ones: in the Krylov basis of the continuous system
    (krylov.project), the residual checked at every line on the full matrices; lines
    still above ``rtol`` (or all, without a converged basis) get a sparse factorisation.
    """
    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    we2, sc = euler_operators(w, h)
    B = np.asarray(B, dtype=float)
    K, M, C = (scipy.sparse.csc_matrix(A) for A in (K, M, C))
    if K.shape[0] <= linear.DENSE_SOLVE_MAX_NV:
        Kd, Md, Cd = (A.toarray() for A in (K, M, C))
        return np.array([np.linalg.solve(Kd - a * Md + c * Cd, B) for a, c in zip(we2, sc)])
    proj = krylov.project(K, M, C, B, freqs_hz, rtol=rtol)
    if proj is None:
        X, res = np.zeros((len(w), K.shape[0], B.shape[1]), dtype=complex), np.full(len(w), np.inf)
    else:
        X, res = _euler_in_basis(K, M, C, B, proj.basis, w, h)
    for k in np.flatnonzero(res > rtol):
        X[k] = krylov.factor(K - we2[k] * M + sc[k] * C).solve(B.astype(complex))
    return X


@numerical.stage("multisine transient check")
def junction_states(model: mujoco.MjModel, lin: linear.LinearModel, freqs_hz: np.ndarray,
                    h: float, ends_at: np.ndarray, jq: np.ndarray, jv: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What the joins of a split period leave in its DFT: sum_n e_n z^-n (z = e^(i w h)) of
    the state error e_n over the joined period, for its positions Q, velocities V and the
    accelerations A the sensors see (each n_lines x nv).

    Run s ends at step ``ends_at[s]`` (the last at N) with state error r_s = (jq_s, jv_s)
    against the orbit state the next run starts from. For the linearised Euler step
    q_(n+1) = q_n + h v_(n+1), M_e (v_(n+1) - v_n) = -h (K q_n + C v_n) (M_e: ``euler_mass``),
    the error sequence of the joined period is periodic with jumps g = -r_s where the runs
    take over, and whatever error each run started with cancels out of it:
      (K + s_c C - w_e^2 M_e) Q = (M_e / h - C) Gv + ((z - 1) M_e / h^2 + C / h) Gq,
      V = s_c Q + Gv - Gq / h,  A = -M^-1 (K Q + C V),
    with G = -sum_s r_s z^(-ends_at[s]) (with one run: the classic periodicity residual
    x(N) - x(0) of one period).
    """
    K, M, C = lin.sparse
    Me = euler_mass(model, M, h)
    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    z = np.exp(1j * w * h)
    _, sc = euler_operators(w, h)
    runs = len(ends_at)
    a = (Me @ jv.T) / h - C @ jv.T + (C @ jq.T) / h  # (nv x runs)
    b = (Me @ jq.T) / h**2
    rhs = np.hstack([a, b])
    scale = np.linalg.norm(rhs, axis=0)
    scale[scale == 0] = 1.0
    X = euler_solve(K, Me, C, rhs / scale, freqs_hz, h) * scale
    phase = np.exp(-1j * np.outer(w, ends_at) * h)  # (n_lines x runs): z^-ends_at
    Q = -(np.einsum("kns,ks->kn", X[:, :, :runs], phase)
          + (z - 1)[:, None] * np.einsum("kns,ks->kn", X[:, :, runs:], phase))
    Gq, Gv = -phase @ jq, -phase @ jv
    V = sc[:, None] * Q + Gv - Gq / h
    force = -(K @ Q.T + C @ V.T)
    if lin.nv <= linear.DENSE_SOLVE_MAX_NV:
        A = np.linalg.solve(M.toarray(), force)
    else:
        lu = scipy.sparse.linalg.splu(scipy.sparse.csc_matrix(M))
        A = lu.solve(np.ascontiguousarray(force.real)) + 1j * lu.solve(np.ascontiguousarray(force.imag))
    return Q, V, A.T
