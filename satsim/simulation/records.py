"""Shared records of the time-domain methods: what to keep for the logs (``Recording``), the
kept samples (``Trace``), and the message of a simulation that blew up."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.scenario.schema import Analysis
from satsim.simulation import linear
from satsim.simulation.plant import Plant


@dataclass(frozen=True)
class Recording:
    """What to keep of each dwell for logs: the last ``periods`` periods of the window,
    ``frames_per_period`` samples per period (decimated from the time steps)."""

    frames_per_period: int = 16
    periods: float = 2.0


@dataclass(frozen=True)
class Trace:
    """Decimated samples of one dwell (for MCAP / Rerun logs).

    Attributes:
      freq_hz: drive frequency; input_name: the driven input.
      time_s: (n,) step start times; drive_n: (n,) ctrl held over that step (N);
      sensordata: (n x nsensordata) sensors at time_s (computed with that step's ctrl).
      state_time_s: (n,) time after the step; qpos (n x nq), qvel (n x nv) at state_time_s.
    """

    freq_hz: float
    input_name: str
    time_s: np.ndarray
    drive_n: np.ndarray
    sensordata: np.ndarray
    state_time_s: np.ndarray
    qpos: np.ndarray
    qvel: np.ndarray


def dwell_trace(m: mujoco.MjModel, freq_hz: float, input_name: str, parts: list[tuple]) -> Trace:
    t, u, s, x = (np.concatenate([p[k] for p in parts]) for k in range(4))
    nq, nv = m.nq, m.nv
    return Trace(freq_hz=freq_hz, input_name=input_name, time_s=t, drive_n=u, sensordata=s,
                 state_time_s=x[:, 0], qpos=x[:, 1:1 + nq], qvel=x[:, 1 + nq:1 + nq + nv])


def divergence_message(plant: Plant, lin: linear.LinearModel, analysis: Analysis,
                       context: str, step: int, last_state: np.ndarray) -> str:
    """Which element, which step, what to change: for a simulation that blew up."""
    m = plant.model
    nq = m.nq
    qvel = last_state[1 + nq: 1 + nq + m.nv]
    dof = int(np.nanargmax(np.abs(np.nan_to_num(qvel, nan=np.inf))))
    jnt = int(m.dof_jntid[dof])
    body = int(m.dof_bodyid[dof])
    jname = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, jnt) or f"#{jnt}"
    bname = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, body) or f"#{body}"
    wmax = linear.max_angular_frequency(lin)
    h = analysis.timestep_s
    hint = (f"the highest natural frequency of the model is {wmax / (2 * np.pi):.4g} Hz, so an "
            f"explicit integrator needs analysis.timestep_s < 2/omega_max = {2 / wmax:.3g} s "
            f"(now {h:g} s): reduce analysis.timestep_s") if wmax > 0 else "reduce the timestep"
    return (f"simulation diverged ({context}) at step {step} "
            f"(t = {step * h:.6g} s): largest velocity in DOF {dof} (joint '{jname}', body "
            f"'{bname}'); {hint}, or use analysis.integrator: implicitfast where the model "
            f"allows it")
