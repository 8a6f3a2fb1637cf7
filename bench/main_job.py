"""Wall time of the main job and of its frequency-domain variant, whole processes (issues 13, 27).

    python bench/main_job.py [--repeats 3] [--scenario scenarios/cube_elastic.yaml]
                             [--kirchhoff TIMESTEP_S]

Runs ``python -m satsim run <scenario>`` and the same with ``--set
analysis.method=frequency_domain``, alternated ``repeats`` times (this machine's speed
drifts by tens of % within minutes; alternating keeps both under the same drift), each as a
fresh process into a temporary folder. Prints every time, the medians, their ratio, and each
median against issue 27's targets (2 min and 10 s, the cube with the core's shear, the
default). ``--kirchhoff TIMESTEP_S`` adds the same two without the core's shear
(``model.cube.shear: kirchhoff``, the time domain at TIMESTEP_S, e.g. 1/46000 s), in the
same alternation, against issue 13's targets (3 min and 10 s). Run it with nothing else on
the machine.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
#: Issues 27's (with the core's shear) and 13's (Kirchhoff) targets on this 2-core machine (s).
TARGETS = {"time domain": 120.0, "frequency domain": 10.0,
           "kirchhoff time domain": 180.0, "kirchhoff freq. domain": 10.0}


def whole_process(scenario: Path, extra: list[str]) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "satsim", "run", str(scenario), "--out",
               str(Path(tmp) / "run"), "--quiet", *extra]
        t0 = time.perf_counter()
        subprocess.run(cmd, cwd=ROOT, check=True)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "cube_elastic.yaml")
    ap.add_argument("--kirchhoff", type=float, metavar="TIMESTEP_S")
    args = ap.parse_args()
    fd = ["--set", "analysis.method=frequency_domain"]
    variants = {"time domain": [], "frequency domain": fd}
    if args.kirchhoff:
        plain = ["--set", "model.cube.shear=kirchhoff"]
        variants["kirchhoff time domain"] = [*plain, "--set",
                                             f"analysis.timestep_s={args.kirchhoff!r}"]
        variants["kirchhoff freq. domain"] = [*plain, *fd]
    times: dict[str, list[float]] = {k: [] for k in variants}
    for r in range(args.repeats):
        for name, extra in variants.items():
            t = whole_process(args.scenario, extra)
            times[name].append(t)
            print(f"repeat {r + 1}: {name:<16} {t:7.1f} s", flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, m in med.items():
        print(f"{name:<16} median {m:7.1f} s of {len(times[name])} "
              f"({', '.join(f'{t:.1f}' for t in times[name])}); target {TARGETS[name]:.0f} s, "
              f"median / target {m / TARGETS[name]:.2f}")
    print(f"time domain / frequency domain: {med['time domain'] / med['frequency domain']:.1f}")
    if args.kirchhoff:
        print(f"time domain / kirchhoff time domain: "
              f"{med['time domain'] / med['kirchhoff time domain']:.2f}")


if __name__ == "__main__":
    main()
