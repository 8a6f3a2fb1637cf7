"""The main job's cube calibrated to a twin measurement (issue 29): 4 parameters, the whole
command timed against the 3 min target, each fitted value against the truth.

    python bench/calibrate_cube.py [--seed 0] [--cells 12]

Makes the "measurement" from scenarios/cube_elastic.yaml with the bottom joint's normal
stiffness x1.5 and damping x0.6, twice the plate damping and the core's g13 x0.8
(frequency domain, its 200 lines, 3 % multiplicative complex noise on every line), then runs
``python -m satsim calibrate`` on it in a fresh process and prints the wall time, the ratio to
the target, and each parameter's value, 95 % interval and whether it holds the truth. Run it
with nothing else on the machine.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "cube_elastic.yaml"
TARGET_S = 180.0
TRUTH = {"model.cube.elastic.normal_stiffness": 1.5 * 340000.0,
         "model.cube.elastic.normal_damping": 0.6 * 2000.0,
         "model.cube.damping.ratio": 2 * 0.005,
         "model.cube.laminate.core.g13": 0.8 * 0.0738e9}
BOUNDS = {"model.cube.elastic.normal_stiffness": "1e5:1e6",
          "model.cube.elastic.normal_damping": "500:5000",
          "model.cube.damping.ratio": "0.001:0.05",
          "model.cube.laminate.core.g13": "3e7:1.5e8"}


def measurement(path: Path, cells: int, seed: int, noise: float = 0.03) -> None:
    from satsim.pipeline.frf import run_case
    from satsim.scenario import load_scenario

    sets = ["analysis.method=frequency_domain", f"model.cube.cells={cells}",
            *(f"{k}={v}" for k, v in TRUTH.items())]
    case = run_case(load_scenario(SCENARIO, sets))
    f, rng = case.frf.freqs_hz, np.random.default_rng(seed)
    cols = {"frequency_hz": f}
    for o in case.frf.outputs:
        h = o.response * (1 + noise * (rng.standard_normal(len(f))
                                       + 1j * rng.standard_normal(len(f))) / 2**0.5)
        cols[f"{o.name}_mag"], cols[f"{o.name}_phase_deg"] = np.abs(h), np.degrees(np.angle(h))
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        w.writerows([[f"{cols[c][i]:.12g}" for c in cols] for i in range(len(f))])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--cells", type=int, default=12)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        meas, out = Path(tmp) / "measured.csv", Path(tmp) / "cal"
        t0 = time.perf_counter()
        measurement(meas, args.cells, args.seed)
        made = time.perf_counter() - t0
        cmd = [sys.executable, "-m", "satsim", "calibrate", str(SCENARIO), str(meas), "--quiet",
               "--out", str(out), "--set", f"model.cube.cells={args.cells}"]
        for k, b in BOUNDS.items():
            cmd += ["--param", f"{k}={b}"]
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, cwd=ROOT)
        wall = time.perf_counter() - t0
        summary = json.loads((out / "summary.json").read_text())
    print(f"satsim calibrate, cube {args.cells} cells, 4 parameters: {wall:.1f} s whole "
          f"process ({summary['search']['evaluations']} evaluations); / {TARGET_S:.0f} s "
          f"target: {wall / TARGET_S:.2f}; the measurement (one run_case in this process, "
          f"a gauge of the machine's pace) {made:.1f} s")
    ok = True
    for k, v in TRUTH.items():
        row = summary["parameters"][k]
        lo, hi = row["ci95"]
        inside = lo <= v <= hi
        ok &= inside and row["identifiable"]
        print(f"  {k}: {row['value']:.6g} (truth {v:.6g}), 95 % [{lo:.6g}, {hi:.6g}] "
              f"({row['ci95_percent'][0]:+.2f} / {row['ci95_percent'][1]:+.2f} %): "
              f"{'holds the truth' if inside else 'MISSES the truth'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
