"""Two runs at once vs one alone: the cube's frequency-domain FRF (issue 14, item 5).

    python bench/threads.py [--repeats N] [--scenario FILE] [--set KEY=VALUE ...]

Runs ``satsim run scenarios/cube_elastic.yaml --set analysis.method=frequency_domain`` (each
in its own process, as a user would) alone, then two such processes started together,
``--repeats`` times alternated (this machine's speed drifts within seconds; alternating keeps
both under the same drift). Prints every wall time and the ratio (slower of the pair) / (the
alone run before it), for the whole command and for the run itself (``wall_time_s`` of its
summary.json: no interpreter start or imports) and for the CPU time each process used (user
+ system over all its threads: BLAS threads spinning against each other show here), measured
in this one run. Target (2 cores):
two at once <= 1.5x one alone. Whatever the scenario generates is what runs.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET_RATIO = 1.5


def _command(scenario: Path, out: Path, overrides: list[str]) -> list[str]:
    sets = [a for o in ["analysis.method=frequency_domain", "outputs.plot=false", *overrides]
            for a in ("--set", o)]
    return [sys.executable, "-m", "satsim", "run", str(scenario), "--out", str(out), "--quiet",
            *sets]


def _runs(scenario: Path, outs: list[Path], overrides: list[str]
          ) -> list[tuple[float, float, float]]:
    """Start one process per output folder together; (command wall s, run wall s, CPU s of
    the process: user + system, all its threads) each."""
    t0 = time.perf_counter()
    procs = []
    for o in outs:
        o.mkdir(parents=True, exist_ok=True)
        err = (o.parent / f"{o.name}.stderr").open("w")
        procs.append((subprocess.Popen(_command(scenario, o, overrides), cwd=ROOT,
                                       stdout=subprocess.DEVNULL, stderr=err), err))
    results = []
    for p, err in procs:
        _, status, usage = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        err.close()
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            raise SystemExit(f"satsim run failed ({p.returncode}): "
                             f"{Path(err.name).read_text().strip()[-2000:]}")
        results.append((wall, usage.ru_utime + usage.ru_stime))
    inner = [json.loads((o / "summary.json").read_text())["wall_time_s"] for o in outs]
    return [(w, i, c) for (w, c), i in zip(results, inner)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "cube_elastic.yaml")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    args = ap.parse_args()
    cores = len(os.sched_getaffinity(0))
    print(f"{args.scenario.name} --set analysis.method=frequency_domain; {cores} cores "
          f"available; {args.repeats} alternated repeats")
    ratios, inner_ratios, cpu_ratios = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp)
        _runs(args.scenario, [base / "warm"], args.overrides)  # file caches, compiled .pyc
        for k in range(args.repeats):
            (alone, alone_in, alone_cpu), = _runs(args.scenario, [base / f"a{k}"], args.overrides)
            pair = _runs(args.scenario, [base / f"p{k}x", base / f"p{k}y"], args.overrides)
            worst, worst_in = max(w for w, _, _ in pair), max(i for _, i, _ in pair)
            ratios.append(worst / alone)
            inner_ratios.append(worst_in / alone_in)
            cpu_ratios.append(max(c for _, _, c in pair) / alone_cpu)
            print(f"repeat {k + 1}: alone {alone:6.2f} s (run {alone_in:5.2f} s, CPU "
                  f"{alone_cpu:5.2f} s); two at once {pair[0][0]:6.2f} / {pair[1][0]:6.2f} s "
                  f"(runs {pair[0][1]:5.2f} / {pair[1][1]:5.2f} s, CPU {pair[0][2]:5.2f} / "
                  f"{pair[1][2]:5.2f} s); ratio {ratios[-1]:4.2f} (runs {inner_ratios[-1]:4.2f}, "
                  f"CPU {cpu_ratios[-1]:4.2f})")
    load = os.getloadavg()[0]
    med, med_in = statistics.median(ratios), statistics.median(inner_ratios)
    verdict = "met" if med <= TARGET_RATIO else "missed"
    print(f"two at once / alone: median {med:.2f} (whole command), {med_in:.2f} (run only), "
          f"CPU time {statistics.median(cpu_ratios):.2f}; range {min(ratios):.2f}-"
          f"{max(ratios):.2f}; target <= {TARGET_RATIO}: {verdict}")
    print(f"load average at the end: {load:.2f} on {cores} cores (other processes share them: "
          f"a wall ratio above 1 with a CPU ratio near 1 is their share, not this run's)")


if __name__ == "__main__":
    main()
