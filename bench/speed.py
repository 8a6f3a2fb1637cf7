"""Speed of the simulation harness, printed as ratios measured in one run (issue 8).

    python bench/speed.py

Prints: us per step and per DOF-step of raw mj_step and of satsim's chunked rollout harness
(ratio = harness overhead) for a plate and the cube; 1- vs 2-thread wall time of a batched
sine dwell (speed-up); wall time of the cube's frequency-domain FRF vs its multisine time
domain run (ratio).
"""

from __future__ import annotations

import time
from pathlib import Path

import mujoco
import numpy as np

from satsim.pipeline import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation.stepping import run_chunked, state_at

ROOT = Path(__file__).resolve().parents[1]


def scenario(name: str, **analysis):
    raw = load_raw(ROOT / "scenarios" / f"{name}.yaml")
    raw["analysis"].update(analysis)
    return validate(raw)


def step_costs(name: str, nstep: int = 2000) -> None:
    _, plant, lin = build(scenario(name))
    m = plant.model
    d = mujoco.MjData(m)
    t0 = time.perf_counter()
    mujoco.mj_step(m, d, nstep)
    raw = (time.perf_counter() - t0) / nstep
    x0 = state_at(m, np.zeros(m.nv), np.zeros(m.nv))
    t0 = time.perf_counter()
    run_chunked(m, x0[None], np.array([nstep]), lambda i, t: np.zeros((len(i), t.shape[1], m.nu)),
                lambda *a: None, timestep=m.opt.timestep, nthread=1)
    harness = (time.perf_counter() - t0) / nstep
    print(f"{name:<14} nv {m.nv:>5}  raw mj_step {raw * 1e6:8.1f} us ({raw * 1e6 / m.nv:.3f} "
          f"us/DOF)  harness {harness * 1e6:8.1f} us  overhead ratio {harness / raw:5.2f}")


def thread_speedup() -> None:
    grid = {"spacing": "log", "start_hz": 5.0, "stop_hz": 200.0, "count": 16}
    times = {}
    for n in (1, 2):
        sc = scenario("isolator_rigid", frequencies_hz=grid, threads=n)
        t0 = time.perf_counter()
        run_case(sc)
        times[n] = time.perf_counter() - t0
    print(f"isolator sine dwell, 16 lines x 3 inputs: 1 thread {times[1]:.1f} s, 2 threads "
          f"{times[2]:.1f} s, speed-up {times[1] / times[2]:.2f}x")


def cube_fd_vs_td() -> None:
    sc_fd = scenario("cube_elastic", method="frequency_domain")
    t0 = time.perf_counter()
    run_case(sc_fd)
    fd = time.perf_counter() - t0
    t0 = time.perf_counter()
    run_case(scenario("cube_elastic"))
    td = time.perf_counter() - t0
    print(f"cube_elastic: frequency-domain FRF {fd:.1f} s (linearisation included), multisine "
          f"time domain + FRF {td:.1f} s, ratio {td / fd:.1f}")


if __name__ == "__main__":
    step_costs("plate_rigid")
    step_costs("cube_elastic")
    thread_speedup()
    cube_fd_vs_td()
