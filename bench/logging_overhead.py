"""Wall time of a run with and without its logs (log.mcap + recording.rrd), and the ratio.

Each run is a fresh ``python -m satsim run`` process (imports included), with and without
logs in turn, timed by wall clock and by CPU time (user + sys of the process). Then, in one
process, the simulation without logs, the simulation recording traces, and ``write_logs``
are timed apart. Logging must cost at most 10 % of the simulation.

    python bench/logging_overhead.py                    # plate_rigid, one measured period
    python bench/logging_overhead.py scenarios/isolator_rigid.yaml --repeat 2
    python bench/logging_overhead.py scenarios/cube_elastic_runup.yaml \
        --set analysis.run_up.profile.duration_s=0.6 --set model.cube.cells=5   # a run-up

Other jobs sharing the cores make wall times noisy: CPU times are steadier (but count both
threads of a sine dwell, while logging runs on one).
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
PLATE = ROOT / "scenarios" / "plate_rigid.yaml"
ISOLATOR = ROOT / "scenarios" / "isolator_rigid.yaml"
#: Default shortenings. Logs keep a fixed number of frames per dwell (sine dwell: fewer
#: frequencies shorten simulation and logs alike) or per input (multisine: its last period;
#: fewer measured periods shorten only the simulation, so the ratio errs high).
SHORTEN = {
    PLATE: ["analysis.multisine.periods=1"],
    ISOLATOR: ["analysis.frequencies_hz={spacing: log, start_hz: 1.0, stop_hz: 200.0, count: 12}"],
}
NO_LOGS = ["outputs.log.mcap=false", "outputs.log.rerun=false"]
#: The shipped run-up scenarios turn their logs off; the runs with logs turn them on.
LOGS = ["outputs.log.mcap=true", "outputs.log.rerun=true"]


def timed_run(scenario: Path, sets: list[str], out: Path) -> tuple[float, float]:
    """(wall time, CPU time user + sys) in s of one ``satsim run`` process."""
    cmd = [sys.executable, "-m", "satsim", "run", str(scenario), "--out", str(out), "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, cwd=ROOT, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def in_process(scenario: Path, sets: list[str], out: Path) -> dict:
    """In this process: the simulation without logs, with traces recorded, and write_logs
    (a run-up: run_runup and write_runup_logs)."""
    from satsim.outputs.logs import MCAP_FILE, RRD_FILE, write_logs
    from satsim.outputs.logs.runup import write_runup_logs
    from satsim.pipeline.frf import run_case
    from satsim.pipeline.runup import run_runup
    from satsim.scenario import load_raw, study_cases, validate
    from satsim.scenario.schema import Method

    def simulate(extra: list[str]):
        raw = load_raw(scenario, [*sets, *extra])
        sc = validate(raw, source=str(scenario))
        t0, c0 = time.perf_counter(), time.process_time()
        if sc.analysis.method == Method.RUN_UP:
            results = run_runup(sc)
        else:
            results = [run_case(case, study_value=v) for v, case in study_cases(raw, sc)]
        return raw, sc, results, (time.perf_counter() - t0, time.process_time() - c0)

    _, _, _, plain = simulate(NO_LOGS)
    raw, sc, results, recorded = simulate(LOGS)
    out.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(raw, sort_keys=False)
    t0, c0 = time.perf_counter(), time.process_time()
    if sc.analysis.method == Method.RUN_UP:
        summary = write_runup_logs(out, scenario_text=text, result=results)
    else:
        summary = write_logs(out, scenario_text=text, scenario=sc, results=results)
    logs = (time.perf_counter() - t0, time.process_time() - c0)
    sizes = {p.name: p.stat().st_size for p in (out / MCAP_FILE, out / RRD_FILE) if p.exists()}
    return {"plain": plain, "recorded": recorded, "logs": logs, "frames": summary.frames,
            "sizes": sizes, "messages": sum(summary.messages.values())}


def main(argv: list[str] | None = None) -> int:
    default = PLATE if PLATE.exists() else ISOLATOR
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("scenario", nargs="?", type=Path, default=default)
    p.add_argument("--set", dest="sets", action="append", default=None, metavar="KEY=VALUE",
                   help="overrides (default: the shortening in SHORTEN for the default scenario)")
    p.add_argument("--repeat", type=int, default=1, help="process pairs to time (best kept)")
    args = p.parse_args(argv)
    scenario = args.scenario.resolve()
    sets = args.sets if args.sets is not None else SHORTEN.get(scenario, [])
    print(f"scenario: {scenario.relative_to(ROOT) if scenario.is_relative_to(ROOT) else scenario}")
    print(f"overrides: {sets or 'none'}")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        without, with_logs = [], []
        print(f"{'repeat':>6}  {'wall, no logs':>13}  {'wall, logs':>10}  {'ratio':>6}  "
              f"{'CPU, no logs':>12}  {'CPU, logs':>9}  {'ratio':>6}   (s)")
        for i in range(args.repeat):
            # Alternate the order so a drifting machine load biases neither side.
            pair = [(False, tmp / f"off{i}"), (True, tmp / f"on{i}")]
            for logs_on, out in (pair if i % 2 == 0 else pair[::-1]):
                t = timed_run(scenario, [*sets, *(LOGS if logs_on else NO_LOGS)], out)
                (with_logs if logs_on else without).append(t)
            (w0, c0), (w1, c1) = without[-1], with_logs[-1]
            print(f"{i + 1:>6}  {w0:>13.2f}  {w1:>10.2f}  {w1 / w0:>6.3f}  {c0:>12.2f}  "
                  f"{c1:>9.2f}  {c1 / c0:>6.3f}")
        w0, w1 = min(w for w, _ in without), min(w for w, _ in with_logs)
        c0, c1 = min(c for _, c in without), min(c for _, c in with_logs)
        print(f"best: wall {w0:.2f} s without logs, {w1:.2f} s with logs (ratio {w1 / w0:.3f}); "
              f"CPU {c0:.2f} s, {c1:.2f} s (ratio {c1 / c0:.3f})")
        r = in_process(scenario, sets, tmp / "inproc")
        sizes = ", ".join(f"{k} {v / 2**20:.1f} MiB" for k, v in r["sizes"].items())
        (pw, pc), (rw, rc), (lw, lc) = r["plain"], r["recorded"], r["logs"]
        print(f"in one process (wall / CPU): simulation {pw:.2f} / {pc:.2f} s without logs, "
              f"{rw:.2f} / {rc:.2f} s recording traces; write_logs {lw:.2f} / {lc:.2f} s "
              f"({r['frames']} frames, {r['messages']} MCAP messages; {sizes})")
        print(f"write_logs / simulation: {lw / pw:.3f} wall, {lc / pc:.3f} CPU")
    return 0


if __name__ == "__main__":
    sys.exit(main())
