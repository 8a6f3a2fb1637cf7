"""Batched, chunked time stepping through ``mujoco.rollout`` (native threads, bounded memory)."""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np
from mujoco import rollout

from satsim.errors import SimulationDiverged
from satsim.simulation.threads import thread_count

#: Bytes of rollout buffers per chunk (state + sensordata + controls over the active batch).
CHUNK_BUDGET_BYTES = 64 * 2**20

ControlFn = Callable[[np.ndarray, np.ndarray], np.ndarray]
"""(member indices (k,), step start times (k x chunk)) -> controls (k x chunk x ncontrol):
nu controls, then whatever else ``control_spec`` names (e.g. xfrc_applied)."""

ChunkFn = Callable[[int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray], None]
"""(member, first step, times (chunk,), controls (chunk x ncontrol), states after each step
(chunk x nstate), sensordata at each step start (chunk x nsensordata)) -> None."""


def state_at(model: mujoco.MjModel, dq: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """Full-physics state (what rollout starts from) at qpos0 displaced by dq (nv,), velocity qvel."""
    data = mujoco.MjData(model)
    mujoco.mj_integratePos(model, data.qpos, np.array(dq, dtype=float), 1.0)
    data.qvel[:] = qvel
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    out = np.zeros(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, out, spec)
    return out


def run_chunked(model: mujoco.MjModel, initial_states: np.ndarray, total_steps: np.ndarray,
                control: ControlFn, on_chunk: ChunkFn, *, timestep: float, nthread: int = 0,
                diverged: Callable[[int, int, np.ndarray], str] | None = None,
                progress: Callable[[int], None] | None = None,
                step_progress: Callable[[int], None] | None = None,
                control_spec: int = mujoco.mjtState.mjSTATE_CTRL.value) -> None:
    """Step every member from its initial state for its number of steps.

    Members run together in one rollout call per chunk (threads across members); a member
    that has finished drops out. Each chunk's states and sensors go to ``on_chunk``; a member
    whose values turn non-finite, or whose time stops advancing (MuJoCo reset it after a
    divergence), raises SimulationDiverged with ``diverged(member, step, last_good_state)``.
    ``progress`` gets the number of members finished, ``step_progress`` the steps done, after
    every chunk. ``control_spec``: the mjtState bits the controls hold (default ctrl only).
    """
    states = np.array(initial_states, dtype=float, copy=True)
    totals = np.asarray(total_steps, dtype=int)
    n = len(states)
    nthread = thread_count(nthread)
    datas = [mujoco.MjData(model) for _ in range(max(1, min(nthread, n)))]
    done = np.zeros(n, dtype=int)
    ncontrol = mujoco.mj_stateSize(model, control_spec)
    bytes_per_step = (states.shape[1] + model.nsensordata + ncontrol) * 8
    # One data: no pool, the calling thread steps (as mujoco.rollout.rollout does).
    with rollout.Rollout(nthread=len(datas) if len(datas) > 1 else 0) as pool:
        active = [i for i in range(n) if totals[i] > 0]
        while active:
            chunk = max(64, CHUNK_BUDGET_BYTES // (bytes_per_step * len(active)))
            chunk = int(min(chunk, min(totals[i] - done[i] for i in active)))
            idx = np.array(active)
            t = (done[idx, None] + np.arange(chunk)[None, :]) * timestep
            ctrl = control(idx, t)
            out_state, sens = pool.rollout([model] * len(idx), datas, states[idx], ctrl,
                                           control_spec=control_spec)
            for row, i in enumerate(idx):
                _check(i, done[i], timestep, out_state[row], sens[row], diverged)
                on_chunk(int(i), int(done[i]), t[row], ctrl[row], out_state[row], sens[row])
                states[i] = out_state[row, -1]
                done[i] += chunk
            if step_progress:
                step_progress(chunk * len(idx))
            finished = [i for i in active if done[i] >= totals[i]]
            active = [i for i in active if done[i] < totals[i]]
            if progress and finished:
                progress(len(finished))


def _check(member: int, step0: int, h: float, state: np.ndarray, sens: np.ndarray,
           diverged: Callable[[int, int, np.ndarray], str] | None) -> None:
    ok = np.isfinite(state).all(axis=1) & np.isfinite(sens).all(axis=1)
    ok &= np.diff(np.concatenate([[step0 * h - 0.5 * h], state[:, 0]])) > 0
    bad = np.flatnonzero(~ok)
    if bad.size:
        k = int(bad[0])
        last = state[k - 1] if k > 0 else state[0]
        msg = diverged(member, step0 + k, last) if diverged else f"diverged at step {step0 + k}"
        raise SimulationDiverged(msg)
