"""MuJoCo's ``discrete`` integrator against the explicit Euler the main job uses (issue 26).

    .venv/bin/python bench/discrete_integrator.py [--main-job H ...]

Prints
- the numerical damping ratio ``discrete`` adds at 50, 100 and 200 Hz for several steps: the
  logarithmic decrement of an undamped unit mass on a fixed-tendon spring (as satsim's bending
  terms and edge springs are), free decay over 20 periods, beside the first-order estimate
  omega h / 2 and the main job's plate damping (zeta = pi beta f, beta from
  ``model.cube.damping``); Euler (semi-implicit) adds none;
- ``mj_step`` of the main job's 12-cell cube under each (fastest of 3 x 20 steps) and the cost
  of one simulated second at each step;
- with ``--main-job H``: the main job run under ``discrete`` at time step H (s; a whole number
  of steps per 1 s period), its wall time and its time domain vs frequency domain error
  (summary.json ``max_abs_error_db_vs_linear``). At 1/11500 s this takes ~20 min on the 2-core
  machine.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from satsim.modelgen import generate
from satsim.modelgen.plate import damping_coefficient
from satsim.scenario import load_raw, validate
from satsim.simulation.plant import compile_plant

ROOT = Path(__file__).resolve().parents[1]
STEPS = (1 / 46000, 1 / 23000, 1 / 11500)  # whole steps per 1 s multisine period
FREQS_HZ = (50.0, 100.0, 200.0)


def oscillator(freq_hz: float, h: float, integrator: str) -> mujoco.MjModel:
    k = (2 * np.pi * freq_hz) ** 2
    return mujoco.MjModel.from_xml_string(f"""
<mujoco><option timestep="{h!r}" integrator="{integrator}" gravity="0 0 0"/>
  <worldbody><body><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/>
    <joint name="x" type="slide" axis="1 0 0"/></body></worldbody>
  <tendon><fixed name="spring" stiffness="{k!r}" springlength="0">
    <joint joint="x" coef="1"/></fixed></tendon></mujoco>""")


def numerical_damping(freq_hz: float, h: float, integrator: str, periods: int = 20) -> float:
    """Damping ratio from the free decay of the undamped oscillator (log decrement of the
    energy over ``periods`` periods)."""
    m = oscillator(freq_hz, h, integrator)
    d = mujoco.MjData(m)
    d.qpos[0] = 1e-3
    w = 2 * np.pi * freq_hz
    energy0 = 0.5 * w**2 * d.qpos[0] ** 2
    n = round(periods / (freq_hz * h))
    mujoco.mj_step(m, d, n)
    energy = 0.5 * d.qvel[0] ** 2 + 0.5 * w**2 * d.qpos[0] ** 2
    # E ~ exp(-2 zeta w t)
    return float(-np.log(energy / energy0) / (2 * w * n * h))


def step_cost(integrator: str, h: float, repeats: int = 3, nstep: int = 20) -> float:
    sc = validate(load_raw(ROOT / "scenarios" / "cube_elastic.yaml",
                           [f"analysis.integrator={integrator}", f"analysis.timestep_s={h!r}"]))
    plant = compile_plant(generate(sc))
    m, d = plant.model, mujoco.MjData(plant.model)
    d.ctrl[:] = 1e-3 * plant.G[0]
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        mujoco.mj_step(m, d, nstep)
        best = min(best, (time.perf_counter() - t) / nstep)
    return best


def main_job(h: float) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "satsim", "run", "scenarios/cube_elastic.yaml",
                        "--out", f"{tmp}/run", "--quiet", "--set", "analysis.integrator=discrete",
                        "--set", f"analysis.timestep_s={h!r}"], cwd=ROOT, check=True)
        wall = time.perf_counter() - t
        s = json.loads(Path(f"{tmp}/run/summary.json").read_text())
    err = s["max_abs_error_db_vs_linear"]
    print(f"  main job, discrete, h = {h:.4g} s: {wall:.0f} s whole process; TD vs FD max "
          + ", ".join(f"{k} {v:.2f} dB" for k, v in err.items() if k.startswith("accel_")
                      and k.count("_") == 1)
          + f"; TD means {s['mean_accel_1_100hz']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--main-job", type=float, nargs="*", default=[])
    args = ap.parse_args()
    cube = validate(load_raw(ROOT / "scenarios" / "cube_elastic.yaml")).model.cube
    beta = damping_coefficient(cube.damping.ratio, cube.damping.reference_hz)
    print(f"MuJoCo {mujoco.__version__}; numerical damping ratio added by the integrator "
          f"(undamped oscillator, 20 periods) vs the main job's plate damping")
    print(f"  {'f (Hz)':>7} {'plate zeta':>11}  " + "  ".join(
        f"discrete h={h:.3g} (wh/2)" for h in STEPS) + "   Euler h=" + f"{STEPS[0]:.3g}")
    for f in FREQS_HZ:
        cols = "  ".join(f"{numerical_damping(f, h, 'discrete'):.5f} ({np.pi * f * h:.5f})"
                         .rjust(len(f"discrete h={h:.3g} (wh/2)")) for h in STEPS)
        print(f"  {f:7.0f} {np.pi * beta * f:11.5f}  {cols}   "
              f"{numerical_damping(f, STEPS[0], 'Euler'):.1e}")
    print("\nmj_step, main job's cube (12 cells; fastest of 3 x 20 steps)")
    euler = step_cost("Euler", STEPS[0])
    print(f"  Euler    h = {STEPS[0]:.4g} s: {euler * 1e3:7.2f} ms/step, "
          f"{euler / STEPS[0]:7.1f} s per simulated second")
    for h in STEPS:
        c = step_cost("discrete", h)
        print(f"  discrete h = {h:.4g} s: {c * 1e3:7.2f} ms/step, {c / h:7.1f} s per simulated "
              f"second ({c / h / (euler / STEPS[0]):.1f}x Euler's)")
    for h in args.main_job:
        main_job(h)


if __name__ == "__main__":
    main()
