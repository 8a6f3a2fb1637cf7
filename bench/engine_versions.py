"""The same tree on two MuJoCo versions, side by side in one run (issue 26).

    .venv/bin/python bench/engine_versions.py 4.0.1 4.2.0 [--repeats 3] [--main-job]

For each version a virtual environment under ``.bench/`` (made once: the tested set of
``constraints.txt`` with that MuJoCo instead of the pinned one; the tree installed without
its dependency bounds), then, alternated ``--repeats`` times in fresh processes (this
machine's speed drifts by tens of % within minutes; alternating keeps both under the same
drift):
- what the results rest on: the shipped cube's pinned fingerprint (K, M, C, 30 modes, 200
  Euler steps: tests/validation/test_engine_pin.py) and the largest relative change of each
  against the first version;
- ``mj_step`` of the main job's 12-cell cube (fastest of 5 x 300 steps) and of the same cube
  with MuJoCo's own flex bending (where that version keeps a folded flex at rest);
- the frequency-domain variant of the main job in-process (``run_case``; its two means);
- with ``--main-job``: the main job itself, ``python -m satsim run
  scenarios/cube_elastic.yaml`` as a whole process (its time-domain means from summary.json).
Prints the medians and the ratios of every timing to the first version's; with ``--tests``
it then runs the test suite on the last version.

To move to a newer MuJoCo: ``python bench/engine_versions.py 4.2.0 NEW --main-job --tests``
shows what moves and what fails; docs/tests.md says the rest.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
VENVS = ROOT / ".bench"
#: Written last into a venv whose install finished (a failed install is made again).
DONE = "satsim-bench-complete"


def is_mujoco(requirement: str) -> bool:
    """mujoco and its own distributions (mujoco-core, mujoco_studio, ...), any spelling."""
    name = requirement.split("==")[0].strip().lower().replace("_", "-").replace(".", "-")
    return name == "mujoco" or name.startswith("mujoco-")


def venv_for(version: str) -> Path:
    """A venv with the tested set and MuJoCo ``version`` (made on first use): every pin of
    constraints.txt but MuJoCo's. If the new MuJoCo needs other versions of a pinned package,
    pip says which; drop those pins in a copy and say so beside the results."""
    venv = VENVS / f"mujoco-{version}"
    python = venv / "bin" / "python"
    if (venv / DONE).exists():
        return python
    lines = [ln for ln in (ROOT / "constraints.txt").read_text().splitlines()
             if ln and not ln.startswith("#") and not is_mujoco(ln)]
    subprocess.run([sys.executable, "-m", "venv", "--clear", str(venv)], check=True)
    with tempfile.TemporaryDirectory() as tmp:
        req = Path(tmp) / "requirements.txt"
        req.write_text("\n".join(lines + [f"mujoco=={version}"]) + "\n")
        pip = [str(python), "-m", "pip", "install", "--quiet"]
        subprocess.run(pip + ["-r", str(req)], check=True)
    subprocess.run(pip + ["--no-deps", "-e", str(ROOT)], check=True)
    (venv / DONE).write_text(version + "\n")
    return python


# ----------------------------------------------------------------- run inside each venv


def probe() -> dict:
    import mujoco
    import numpy as np

    sys.path.insert(0, str(ROOT / "tests" / "validation"))
    from test_engine_pin import fingerprint

    from satsim.analysis.frf import band_mean
    from satsim.modelgen.cube import cube_mjcf
    from satsim.pipeline.frf import run_case
    from satsim.scenario import load_raw, validate
    from satsim.simulation.plant import compile_plant

    raw = load_raw(ROOT / "scenarios" / "cube_elastic.yaml")
    out = {"mujoco": mujoco.__version__, "fingerprint": fingerprint()}
    sc = validate(raw)
    for native in (False, True):
        plant = compile_plant(cube_mjcf(sc.model, sc.analysis, name="p", native_bending=native))
        m, d = plant.model, mujoco.MjData(plant.model)
        mujoco.mj_forward(m, d)
        if native and float(np.max(np.abs(d.qfrc_passive))) > 1e-6:
            out["step_native_ms"] = None  # a folded flex not at rest (4.0.1): no such model
            continue
        best = np.inf
        for _ in range(5):
            t = time.perf_counter()
            mujoco.mj_step(m, d, 300)
            best = min(best, (time.perf_counter() - t) / 300)
        out["step_native_ms" if native else "step_ms"] = best * 1e3
    fd = validate(load_raw(ROOT / "scenarios" / "cube_elastic.yaml",
                           ["analysis.method=frequency_domain"]))
    t = time.perf_counter()
    case = run_case(fd)
    out["fd_run_s"] = time.perf_counter() - t
    f = case.frf.freqs_hz
    out["fd_means"] = [band_mean(f, np.abs(case.frf.output(f"accel_{s}").response), 1.0, 100.0)
                       for s in ("top", "side")]
    return out


def main_job(python: Path) -> tuple[float, list[float]]:
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run([str(python), "-m", "satsim", "run", "scenarios/cube_elastic.yaml",
                        "--out", f"{tmp}/run", "--quiet"], cwd=ROOT, check=True)
        wall = time.perf_counter() - t
        summary = json.loads(Path(f"{tmp}/run/summary.json").read_text())
    means = summary["mean_accel_1_100hz"]
    return wall, [means["top"], means["side"]]


# ----------------------------------------------------------------- the comparison


def largest_change(a: dict, b: dict) -> dict[str, float]:
    """Largest relative change of each fingerprint group of ``b`` against ``a``."""
    import numpy as np

    out = {}
    for key in ("frobenius", "quadratic_form", "after_steps"):
        out[key] = max(abs(b[key][k] / a[key][k] - 1) for k in a[key])
    fa, fb = np.array(a["elastic_modes_hz"]), np.array(b["elastic_modes_hz"])
    out["elastic_modes_hz"] = float(np.max(np.abs(fb / fa - 1)))
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("versions", nargs="*", default=["4.0.1", "4.2.0"])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--main-job", action="store_true")
    ap.add_argument("--tests", action="store_true",
                    help="then the test suite on the last version (its exit code is this one's)")
    ap.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.probe:
        print(json.dumps(probe()))
        return
    pythons = {v: venv_for(v) for v in args.versions}
    runs: dict[str, list[dict]] = {v: [] for v in args.versions}
    for r in range(args.repeats):
        for v, python in pythons.items():
            res = subprocess.run([str(python), __file__, "--probe"], cwd=ROOT, check=True,
                                 capture_output=True, text=True)
            runs[v].append(json.loads(res.stdout.strip().splitlines()[-1]))
            if args.main_job:
                runs[v][-1]["main_job_s"], runs[v][-1]["td_means"] = main_job(python)
            print(f"repeat {r + 1}: MuJoCo {v} done", flush=True)
    first = args.versions[0]

    def med(v: str, key: str) -> float | None:
        vals = [x[key] for x in runs[v] if x.get(key) is not None]
        return statistics.median(vals) if vals else None

    keys = [("step_ms", "mj_step, 12-cell cube, tendons (ms)"),
            ("step_native_ms", "mj_step, 12-cell cube, MuJoCo flex bending (ms)"),
            ("fd_run_s", "main job, frequency domain, in-process (s)")]
    if args.main_job:
        keys.append(("main_job_s", "main job, whole process (s)"))
    print(f"\nmedians of {args.repeats}, alternated; ratio = version / MuJoCo {first}")
    print(f"  {'':<48}" + "".join(f"{v:>18}" for v in args.versions))
    for key, label in keys:
        row = f"  {label:<48}"
        base = med(first, key)
        for v in args.versions:
            x = med(v, key)
            row += f"{'-':>18}" if x is None else (
                f"{x:>10.3g} ({x / base:4.2f})" if base else f"{x:>18.3g}")
        print(row)
    for v in args.versions:
        r = runs[v][-1]
        print(f"  MuJoCo {v}: FD means (top, side) {r['fd_means'][0]:.6g} {r['fd_means'][1]:.6g}"
              + (f"; TD means {r['td_means'][0]:.6g} {r['td_means'][1]:.6g}"
                 if args.main_job else ""))
        if v != first:
            ch = largest_change(runs[first][-1]["fingerprint"], r["fingerprint"])
            print("    largest relative change of the pinned cube vs " + first + ": "
                  + ", ".join(f"{k} {x:.2g}" for k, x in ch.items()))
    if args.tests:
        last = args.versions[-1]
        print(f"\nthe test suite on MuJoCo {last}:", flush=True)
        tests = subprocess.run([str(pythons[last]), "-m", "pytest", "-q"], cwd=ROOT, check=False)
        sys.exit(tests.returncode)


if __name__ == "__main__":
    main()
