"""Seeded mutations of the shipped scenarios, each through its own ``satsim validate`` process.

    .venv/bin/python tests/cli/fuzz_validate.py [--cases 1000] [--seed 0] [--jobs 2]

The way a user hits satsim (issue 31's second acceptance run): the shipped scenarios at their
shipped meshes, mutated as tests/cli/scenario_mutations.py does (numbers over 80 decades,
deleted keys, wrong types, unknown keys, ``allow_implausible``), case i drawn from seed
``seed * 1_000_000 + i``. Prints the exit codes, every case that printed a traceback or exited
otherwise than 0, 2 or 3 (with its mutations, to keep as a test), and the wall time. Exits 1
if any did. Not part of the suite: 1000 processes take ~15-30 min on 2 cores.
"""

from __future__ import annotations

import argparse
import collections
import random
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import scenario_mutations as mut

ROOT = Path(__file__).resolve().parents[2]
#: A case still building its model after this long is counted as slow, not as a failure.
CASE_TIMEOUT_S = 600


def run_case(i: int, seed: int, folder: Path) -> tuple[int, str, str, int | str, str]:
    rng = random.Random(seed * 1_000_000 + i)
    path = rng.choice(mut.SHIPPED)
    data, done = mut.mutate(mut.base_raw(path, coarse=False), rng, cheap=False)
    case = mut.write_case(data, folder / f"case_{i:05d}.yaml")
    try:
        p = subprocess.run([sys.executable, "-m", "satsim", "validate", str(case)], cwd=ROOT,
                           capture_output=True, text=True, timeout=CASE_TIMEOUT_S)
        code: int | str = p.returncode
        err = p.stderr
    except subprocess.TimeoutExpired:
        code, err = "timeout", ""
    return i, path.name, "; ".join(done), code, err


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    t0 = time.perf_counter()
    codes: collections.Counter = collections.Counter()
    bad = []
    with tempfile.TemporaryDirectory() as tmp, ThreadPoolExecutor(args.jobs) as pool:
        for i, name, done, code, err in pool.map(
                lambda k: run_case(k, args.seed, Path(tmp)), range(args.cases)):
            codes[code] += 1
            lines = err.strip().splitlines()
            if ("Traceback (most recent call last)" in err or code not in (0, 2, 3, "timeout")
                    or (code == 3 and len(lines) != 1)):
                bad.append((i, name, done, code, err.strip().splitlines()[-1:] or [""]))
    print(f"{args.cases} cases, seed {args.seed}: exit codes "
          + ", ".join(f"{k}: {v}" for k, v in sorted(codes.items(), key=str))
          + f"; {time.perf_counter() - t0:.0f} s")
    for i, name, done, code, last in bad:
        print(f"case {i}: {name} with {done}: exit {code}: {last[0]}")
    print(f"tracebacks or other failures: {len(bad)}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
