"""Speed of the simulation harness, printed as ratios measured in one run (issue 8).

    python bench/speed.py

Prints: us per step and per DOF-step of raw mj_step and of satsim's chunked rollout harness
(ratio = harness overhead) for a plate and the cube; 1- vs 2-thread wall time of batched
sine dwells (speed-up) on a small and on a mesh model; wall time of the cube's
frequency-domain FRF vs its multisine time domain run (ratio); how the cost grows with the
cube's mesh (linearisation, FRF, step) and with the number of frequencies (projected vs one
factorisation per frequency).

    python bench/speed.py [--quick]   (--quick: skips the cube time-domain run)
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import mujoco
import numpy as np

from satsim.modelgen import generate
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import krylov, linear
from satsim.simulation.plant import compile_plant
from satsim.simulation.stepping import run_chunked, state_at

ROOT = Path(__file__).resolve().parents[1]


def scenario(name: str, **analysis):
    raw = load_raw(ROOT / "scenarios" / f"{name}.yaml")
    raw["analysis"].update(analysis)
    return validate(raw)


def step_costs(name: str, nstep: int = 1000, repeats: int = 5) -> None:
    """Raw mj_step vs the harness, alternated ``repeats`` times; the fastest of each (this
    machine's speed drifts by tens of % within seconds, alternating keeps both under the same
    drift)."""
    _, plant, lin = build(scenario(name))
    m = plant.model
    d = mujoco.MjData(m)
    x0 = state_at(m, np.zeros(m.nv), np.zeros(m.nv))
    raws, harnesses = [], []
    for _ in range(repeats):
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, nstep)
        raws.append((time.perf_counter() - t0) / nstep)
        t0 = time.perf_counter()
        run_chunked(m, x0[None], np.array([nstep]),
                    lambda i, t: np.zeros((len(i), t.shape[1], m.nu)), lambda *a: None,
                    timestep=m.opt.timestep, nthread=1)
        harnesses.append((time.perf_counter() - t0) / nstep)
    raw, harness = min(raws), min(harnesses)
    print(f"{name:<14} nv {m.nv:>5}  raw mj_step {raw * 1e6:8.1f} us ({raw * 1e6 / m.nv:.3f} "
          f"us/DOF)  harness {harness * 1e6:8.1f} us  overhead ratio {harness / raw:5.2f} "
          f"(fastest of {repeats} alternated)")


def thread_speedup(name: str, label: str, overrides: dict, count: int, repeats: int = 2) -> None:
    """Whole run_case (linearisation, dwells, fits) with 1 and 2 threads, alternated
    ``repeats`` times; the fastest of each."""
    grid = {"spacing": "log", "start_hz": 40.0, "stop_hz": 200.0, "count": count}
    times: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(repeats):
        for n in (1, 2):
            raw = load_raw(ROOT / "scenarios" / f"{name}.yaml",
                           [f"{k}={v}" for k, v in overrides.items()])
            raw["analysis"].update(frequencies_hz=grid, threads=n, method="sine_dwell")
            raw["outputs"] = {"plot": False, "log": {"mcap": False, "rerun": False}}
            sc = validate(raw)
            t0 = time.perf_counter()
            run_case(sc)
            times[n].append(time.perf_counter() - t0)
    one, two = min(times[1]), min(times[2])
    print(f"{label} sine dwell, {count} lines: 1 thread {one:.1f} s, 2 threads {two:.1f} s, "
          f"speed-up {one / two:.2f}x (fastest of {repeats} alternated)")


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


def mesh_growth(cells=(4, 6, 8, 10, 12)) -> None:
    freqs = np.arange(1.0, 201.0)
    for n in cells:
        sc = validate(load_raw(ROOT / "scenarios" / "cube_elastic.yaml", [f"model.cube.cells={n}"]))
        plant = compile_plant(generate(sc))
        m = plant.model
        t0 = time.perf_counter()
        lin = linear.linearize(plant)
        t_lin = time.perf_counter() - t0
        t0 = time.perf_counter()
        linear.frf_all(lin, freqs)
        t_frf = time.perf_counter() - t0
        d = mujoco.MjData(m)
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, 500)
        step = (time.perf_counter() - t0) / 500
        print(f"cube cells {n:>2}: nv {m.nv:>5}  linearise {t_lin:6.2f} s ({lin.method})  "
              f"FRF 200 lines {t_frf:6.2f} s  step {step * 1e6:7.1f} us")


def frequency_count(counts=(50, 100, 200, 400)) -> None:
    _, plant, lin = build(scenario("cube_elastic"))
    K, M, C = lin.sparse
    t0 = time.perf_counter()
    for f in (10.0, 50.0, 150.0):
        linear.solve_dynamic(lin, f, lin.B.astype(complex))
    per_solve = (time.perf_counter() - t0) / 3
    for n in counts:
        freqs = np.linspace(1.0, 200.0, n)
        t0 = time.perf_counter()
        proj = krylov.project(K, M, C, lin.B, freqs)
        t = time.perf_counter() - t0
        print(f"cube_elastic FRF, {n:>3} lines: projected {t:5.2f} s ({len(proj.shifts_hz)} "
              f"factorisations, basis {proj.basis_size}); one factorisation per line would take "
              f"{n * per_solve:5.1f} s (ratio {n * per_solve / t:4.1f})")


if __name__ == "__main__":
    quick = "--quick" in sys.argv
    step_costs("plate_rigid")
    step_costs("cube_elastic")
    thread_speedup("isolator_rigid", "isolator (nv 7), 3 inputs", {}, 16)
    thread_speedup("plate_rigid", "plate-isolator (12 cells), 3 inputs",
                   {"analysis.settle.cycles": 1, "analysis.dwell.cycles": 2,
                    "analysis.settle.min_time_s": 0, "analysis.dwell.min_time_s": 0}, 8)
    mesh_growth()
    frequency_count()
    if not quick:
        cube_fd_vs_td()
