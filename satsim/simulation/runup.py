"""Run-up simulation: MuJoCo rollout of spinning, imbalanced wheels on a speed schedule.

The wheels follow a speed schedule Omega(t) (``satsim.excitation.schedule``; angle phi(t) =
integral of Omega), either prescribed (feedforward torque plus a PD servo on the hinge) or by
motor torque alone (feedforward, no feedback). Loads applied as controls are computed from
phi(t), Omega(t) and dOmega/dt at every step's midpoint and fed to ``mujoco.rollout`` in
chunks by the one chunked rollout loop (``stepping.run_chunked``): no Python work per step.
Outputs are decimated as they come out of each chunk. The linearisation about the spinning
wheels is ``satsim.simulation.spinning``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from satsim import numerical
from satsim.excitation.imbalance import WheelDisturbance, wheel_loads
from satsim.excitation.schedule import SpeedSchedule
from satsim.modelgen import rotor
from satsim.simulation.plant import Plant
from satsim.simulation.records import Trace
from satsim.simulation.stepping import run_chunked

#: Most frames a run-up keeps for its logs (log.mcap, recording.rrd); see ``log_steps``.
MAX_LOG_FRAMES = 2000
#: ``RunUpTrace.input_name``: a run-up has no single drive input.
RUN_UP_INPUT = "run_up"


# ------------------------------------------------------------------------- the wheel drive


@dataclass(frozen=True)
class DrivenWheel:
    """One wheel as the drive sees it.

    Attributes:
      names: the wheel's element names (motor, servo, load actuators, sensors).
      spin_inertia: rotor inertia about the hinge (kg m^2): feedforward torque = I dOmega/dt.
      servo: PD gains when the speed is prescribed, None for torque control (open loop).
      phase: the wheel's angle at t = 0 (rad): its angle is phase + phi(t), phi the
        schedule's angle; the imbalance (rotor's local +x) starts there.
      frame: (3 x 3) mount frame e1, e2, a in platform axes (for xfrc_applied loads).
      site_offset: (3,) wheel_com in the platform frame (xfrc acts at the platform's com).
      dynamic_phase: delta (rad) of its applied dynamic imbalance (excitation.imbalance).
    """

    names: rotor.WheelNames
    spin_inertia: float
    servo: rotor.ServoGains | None
    phase: float
    frame: np.ndarray
    site_offset: np.ndarray
    dynamic_phase: float = 0.0

    @staticmethod
    def of(wheel: rotor.Wheel, phase: float = 0.0, dynamic_phase: float = 0.0) -> DrivenWheel:
        return DrivenWheel(wheel.names, wheel.rotor.spin_inertia, wheel.servo, float(phase),
                           wheel.frame, wheel.site_offset, float(dynamic_phase))


@dataclass(frozen=True)
class WheelDrive:
    """How the simulation drives the wheels and applies loads. Every wheel follows the same
    speed schedule, each from its own starting angle.

    Attributes:
      wheels: the driven wheels (their load actuators, in order, are the plant's inputs).
      applied: loads fed as controls (the whole model for method applied; the harmonic
        table only for method physical), or None; the same model for every wheel.
      load_via_xfrc: apply the loads as xfrc_applied on the (fixed) platform instead of the
        load actuators (rigid mount: actuators on a body without DOFs do nothing).
      hold_compensation: divide each order's applied loads by sinc(f h): the held (zero-order
        hold) staircase then has the intended fundamental.
      spinning: the wheels follow the schedule; False holds them at rest while the applied
        loads still follow the schedule: the paper's view of imbalance as forces on a
        structure without gyroscopic coupling (a check, not a physical run).
    """

    wheels: tuple[DrivenWheel, ...]
    applied: WheelDisturbance | None
    load_via_xfrc: bool
    hold_compensation: bool = True
    spinning: bool = True

    @property
    def load_actuators(self) -> tuple[str, ...]:
        return tuple(n for w in self.wheels for n in w.names.loads)


def log_steps(schedule: SpeedSchedule, timestep: float, *, top_order: float,
              frames_per_period: int, periods: float,
              max_frames: int = MAX_LOG_FRAMES) -> np.ndarray:
    """Steps (sorted indices from 0) whose frames a run-up keeps for its logs.

    Candidates: ``frames_per_period`` frames per period of order ``top_order`` at the current
    speed, i.e. a frame each time top_order times the schedule's angle passes a multiple of
    2 pi / frames_per_period (equally spaced in wheel angle; at most one per step; step 0
    always). All are kept if there are at most ``max_frames``; else bursts of
    ceil(frames_per_period * periods) consecutive candidates (``periods`` periods of that
    order) are kept, max_frames // burst of them, starting at times j T / n_bursts (T the
    run's duration, j = 0 .. n_bursts - 1): the whole sweep is sampled and each burst
    resolves the vibration at its speed.
    """
    total = round(schedule.duration / timestep)
    phi = schedule(np.arange(total) * timestep)[0]
    cycle = np.floor(np.abs(phi - phi[0]) * (top_order * frames_per_period / (2 * np.pi)))
    candidates = np.flatnonzero(np.diff(cycle, prepend=-1.0) > 0)
    if len(candidates) <= max_frames:
        return candidates
    size = min(max(1, math.ceil(frames_per_period * periods - 1e-9)), max_frames)
    bursts = max_frames // size
    first = np.searchsorted(candidates, np.round(np.arange(bursts) * total / bursts))
    keep = (first[:, None] + np.arange(size)[None, :]).ravel()
    return candidates[np.unique(keep[keep < len(candidates)])]


@dataclass(frozen=True)
class RunUpTrace(Trace):
    """Frames of a run-up kept for its logs (the steps of ``log_steps``).

    A dwell Trace (time_s, sensordata, state_time_s, qpos, qvel as there) with ``freq_hz``
    per frame: (n,) the schedule's wheel rotation frequency Omega / 2 pi (order 1) at time_s
    (Hz); ``input_name`` RUN_UP_INPUT and ``drive_n`` None (no single drive). Besides:

    Attributes:
      ctrl: (n x nu) every actuator's control held over the step: motor feedforward torque
        (N m), servo angle (rad) and speed (rad/s) set points, load actuators (N, N m).
      loads: (n x 6 n_wheels) the applied load channels held over the step (N, N m, along
        each wheel's mount frame e1, e2, a), also where they go in as xfrc_applied (rigid
        mount); None without applied loads. load_names: their names (the load actuators,
        wheels in order).
      schedule_speed: (n,) the schedule's speed at state_time_s (rad/s).
    """

    ctrl: np.ndarray
    loads: np.ndarray | None
    load_names: tuple[str, ...]
    schedule_speed: np.ndarray


@dataclass(frozen=True)
class RunUpRecord:
    """Decimated samples of one run-up.

    Attributes:
      time_s: (n,) sample times (a step's start).
      angle: (n,) wheel angle relative to the platform (rad, unwrapped), from MuJoCo's hinge
        sensor (the schedule's angle when the wheel is held at rest: drive.spinning False).
      speed: (n,) wheel speed (rad/s), likewise.
      outputs: (n x n_outputs) W0 s + offsets + Wu u (the plant's output map, without rates).
      rates: (n x n_outputs) W1 s, whose time derivative completes each output.
      output_names: (n_outputs,); timestep_s, decimation: step and samples kept per step.
      steps: time steps simulated.
      trace: the frames kept for the logs (``simulate``'s ``keep_frames``), or None.
    """

    time_s: np.ndarray
    angle: np.ndarray
    speed: np.ndarray
    outputs: np.ndarray
    rates: np.ndarray
    output_names: tuple[str, ...]
    timestep_s: float
    decimation: int
    steps: int
    trace: RunUpTrace | None = None


def _controls(plant: Plant, drive: WheelDrive, schedule: SpeedSchedule, t_mid: np.ndarray,
              h: float) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """(chunk x nu) ctrl, (chunk x nbody*6) xfrc_applied or None, (chunk x 6 n_wheels) load
    values (wheels in order)."""
    m = plant.model
    phi, omega, alpha = schedule(t_mid)
    ctrl = np.zeros((len(t_mid), m.nu))
    if drive.spinning:
        for w in drive.wheels:
            ctrl[:, m.actuator(w.names.motor).id] = w.spin_inertia * alpha
            if w.servo is not None:
                ctrl[:, m.actuator(w.names.servo_angle).id] = w.phase + phi
                ctrl[:, m.actuator(w.names.servo_speed).id] = omega
    if drive.applied is None:
        return ctrl, None, None
    gain = (lambda _h, f: 1.0 / np.sinc(f * h)) if drive.hold_compensation else None
    loads = _wheel_loads(drive, phi, omega, alpha, gain)
    if not drive.load_via_xfrc:
        for k, name in enumerate(drive.load_actuators):
            ctrl[:, m.actuator(name).id] = loads[:, k]
        return ctrl, None, loads
    xfrc = np.zeros((len(t_mid), m.nbody, 6))
    for i, w in enumerate(drive.wheels):
        body = m.body(w.names.platform).id
        part = loads[:, 6 * i:6 * i + 6]
        force = part[:, :3] @ w.frame.T
        torque = part[:, 3:] @ w.frame.T
        # The platform is fixed, so its frame is the world's; xfrc acts at its com.
        xfrc[:, body, :3] = force
        xfrc[:, body, 3:] = torque + np.cross(w.site_offset, force)
    return ctrl, xfrc.reshape(len(t_mid), -1), loads


def _wheel_loads(drive: WheelDrive, phi: np.ndarray, omega: np.ndarray, alpha: np.ndarray,
                 gain=None) -> np.ndarray:
    """(n x 6 n_wheels) applied loads of every wheel (angle phase + phi, its own delta),
    wheels in order."""
    return np.hstack([wheel_loads(drive.applied, w.phase + phi, omega, alpha, order_gain=gain,
                                  dynamic_phase=w.dynamic_phase) for w in drive.wheels])


@numerical.stage("run-up")
def simulate(plant: Plant, drive: WheelDrive, schedule: SpeedSchedule, *,
             initial_state: np.ndarray, decimation: int,
             keep_frames: np.ndarray | None = None,
             progress: Callable[[float], None] | None = None,
             diverged: Callable[[int, np.ndarray], str] | None = None) -> RunUpRecord:
    """Step the model through the whole schedule (``stepping.run_chunked``, one member).

    Args:
      plant: compiled run-up model (rotor.py edits applied) with its output maps.
      drive: spin drive and applied loads.
      schedule: wheel speed against time; the run lasts schedule.duration, in steps of the
        model's timestep.
      initial_state: (nstate,) full-physics state at t = 0.
      decimation: keep every ``decimation``-th step's outputs.
      keep_frames: sorted steps whose full frames (sensors, controls, loads, state) are kept
        as ``RunUpRecord.trace`` for the logs (see ``log_steps``), or None.
      progress: called after each chunk with the simulated seconds it stepped (schedule.duration
        in all).
      diverged: (step, last finite state) -> message for SimulationDiverged (default: the
        step and the timestep).
    """
    m = plant.model
    h = float(m.opt.timestep)
    total = round(schedule.duration / h)
    if np.any(plant.Wu) and plant.input_names != drive.load_actuators:
        raise ValueError("outputs with direct input terms need the load actuators as the "
                         f"plant's inputs {drive.load_actuators}, got {plant.input_names}")
    cspec = mujoco.mjtState.mjSTATE_CTRL.value
    if drive.load_via_xfrc and drive.applied is not None:
        cspec |= mujoco.mjtState.mjSTATE_XFRC_APPLIED.value
    kept = _Kept.of(plant, drive, initial_state)
    n_out = len(plant.output_names)
    frames = []
    held = {}  # the chunk's controls and load values, from control() to on_chunk()

    def control(_members: np.ndarray, t: np.ndarray) -> np.ndarray:
        ctrl, xfrc, loads = _controls(plant, drive, schedule, t[0] + 0.5 * h, h)
        held.update(ctrl=ctrl, loads=loads)
        return (ctrl if xfrc is None else np.hstack([ctrl, xfrc]))[None]

    def on_chunk(_member: int, done: int, t: np.ndarray, _control: np.ndarray,
                 out_state: np.ndarray, sens: np.ndarray) -> None:
        ctrl, loads = held["ctrl"], held["loads"]
        n = len(t)
        sel = np.flatnonzero((done + np.arange(n)) % decimation == 0)
        _keep_samples(kept, plant, drive, schedule, t[sel], sens[sel],
                      None if loads is None else loads[sel])
        if keep_frames is not None:
            lo, hi = np.searchsorted(keep_frames, [done, done + n])
            pick = np.asarray(keep_frames[lo:hi], dtype=int) - done
            frames.append((t[pick], ctrl[pick], None if loads is None else loads[pick],
                           sens[pick], out_state[pick]))

    def message(_member: int, step: int, last: np.ndarray) -> str:
        if diverged is not None:
            return diverged(step, last)
        return (f"run-up simulation diverged at step {step} (t = {step * h:.6g} s): reduce "
                f"analysis.timestep_s (now {h:g} s) or use analysis.integrator: implicitfast")

    run_chunked(m, np.asarray(initial_state, dtype=float)[None], np.array([total]), control,
                on_chunk, timestep=h, nthread=1, control_spec=cspec, diverged=message,
                step_progress=(lambda steps: progress(steps * h)) if progress else None)
    cat = np.concatenate
    trace = _trace(m, drive, schedule, frames) if keep_frames is not None else None
    return RunUpRecord(time_s=cat(kept.t), angle=cat(kept.angle), speed=cat(kept.speed),
                       outputs=cat(kept.outputs).reshape(-1, n_out),
                       rates=cat(kept.rates).reshape(-1, n_out),
                       output_names=plant.output_names, timestep_s=h, decimation=decimation,
                       steps=total, trace=trace)


@dataclass
class _Kept:
    """The decimated samples ``simulate`` keeps, chunk by chunk.

    Attributes:
      D: ``feedthrough`` at the initial state, or None without applied loads.
      adr_angle, adr_speed: sensordata addresses of the first wheel's angle and speed.
    """

    D: np.ndarray | None
    adr_angle: int
    adr_speed: int
    t: list[np.ndarray] = field(default_factory=list)
    angle: list[np.ndarray] = field(default_factory=list)
    speed: list[np.ndarray] = field(default_factory=list)
    outputs: list[np.ndarray] = field(default_factory=list)
    rates: list[np.ndarray] = field(default_factory=list)

    @staticmethod
    def of(plant: Plant, drive: WheelDrive, initial_state: np.ndarray) -> _Kept:
        """Nothing kept yet, for ``plant`` driven by ``drive`` from ``initial_state``."""
        m, ref = plant.model, drive.wheels[0]
        D = feedthrough(plant, drive, initial_state) if drive.applied is not None else None
        return _Kept(D, int(m.sensor(ref.names.angle_sensor).adr[0]),
                     int(m.sensor(ref.names.speed_sensor).adr[0]))


def _keep_samples(kept: _Kept, plant: Plant, drive: WheelDrive, schedule: SpeedSchedule,
                  t: np.ndarray, s: np.ndarray, loads: np.ndarray | None) -> None:
    """Append the samples at times t (sensors s, held loads) to ``kept``."""
    y = s @ plant.W0.T + plant.offsets
    if loads is not None:
        # Sensors at t_k read the load held over [t_k, t_k + h] (sampled at the
        # midpoint, hold-compensated); the states see its fundamental, the load at
        # t_k itself. Direct feedthrough (D, Wu) gets the same: no delay, no gain.
        phi, om, al = schedule(t)
        fundamental = _wheel_loads(drive, phi, om, al)
        y += (fundamental - loads) @ kept.D.T + fundamental @ plant.Wu.T
    kept.t.append(t)
    if drive.spinning:
        # The reference angle phi is the first wheel's measured angle less its starting angle.
        kept.angle.append(s[:, kept.adr_angle] - drive.wheels[0].phase)
        kept.speed.append(s[:, kept.adr_speed])
    else:  # the loads' angle and speed
        phi_ref, om_ref, _ = schedule(t)
        kept.angle.append(phi_ref)
        kept.speed.append(om_ref)
    kept.outputs.append(y)
    kept.rates.append(s @ plant.W1.T)


def _trace(m: mujoco.MjModel, drive: WheelDrive, schedule: SpeedSchedule,
           frames: list[tuple]) -> RunUpTrace:
    t, ctrl, sens, x = (np.concatenate([f[k] for f in frames]) for k in (0, 1, 3, 4))
    loads = None if drive.applied is None else np.concatenate([f[2] for f in frames])
    state_t = x[:, 0]
    return RunUpTrace(freq_hz=schedule(t)[1] / (2 * np.pi), input_name=RUN_UP_INPUT, time_s=t,
                      drive_n=None, sensordata=sens, state_time_s=state_t,
                      qpos=x[:, 1:1 + m.nq], qvel=x[:, 1 + m.nq:1 + m.nq + m.nv], ctrl=ctrl,
                      loads=loads, load_names=drive.load_actuators,
                      schedule_speed=schedule(state_t)[1])


def feedthrough(plant: Plant, drive: WheelDrive, state: np.ndarray) -> np.ndarray:
    """(n_outputs x 6 n_wheels) direct dependence of the outputs' sensor part on each applied
    load channel at a fixed state (accelerations and force sensors read the current load)."""
    m = plant.model
    d = mujoco.MjData(m)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    channels = [(w, k) for w in drive.wheels for k in range(6)]
    out = np.zeros((len(plant.output_names), len(channels)))
    for col in range(len(channels) + 1):
        mujoco.mj_setState(m, d, np.asarray(state, float), spec)
        d.ctrl[:] = 0
        d.xfrc_applied[:] = 0
        if col < len(channels):
            w, k = channels[col]
            unit = np.zeros(6)
            unit[k] = 1.0
            if drive.load_via_xfrc:
                f, tq = w.frame @ unit[:3], w.frame @ unit[3:]
                d.xfrc_applied[m.body(w.names.platform).id] = np.concatenate(
                    [f, tq + np.cross(w.site_offset, f)])
            else:
                d.ctrl[m.actuator(w.names.loads[k]).id] = 1.0
        mujoco.mj_forward(m, d)
        y = plant.W0 @ d.sensordata
        if col < len(channels):
            out[:, col] = y
        else:
            out -= y[:, None]
    return out
