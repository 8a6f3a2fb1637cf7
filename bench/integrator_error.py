"""Time-integration error of the sine dwell vs the exact chain solution, per integrator/timestep.

Prints, from one run: max |dB error| of the transmissibility over 1-200 Hz (40 log-spaced
lines plus the exact peaks), max phase error, and the cost (us per step). The defaults
(RK4, 1e-4 s) in satsim/scenario/schema.py were chosen from this table.

    python bench/integrator_error.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from satsim.analysis.frf import to_db
from satsim.pipeline.frf import run_case
from satsim.scenario import load_raw, validate
from satsim.theory.chain import chain_response

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    print(f"{'model':<16} {'integrator':<12} {'h (s)':>8} {'max dB err':>11} "
          f"{'max deg err':>11} {'us/step':>8}")
    for name in ("lumped_2stage", "lumped_3stage_y"):
        raw = load_raw(ROOT / "scenarios" / f"{name}.yaml")
        chain = validate(raw).model.chain
        m, k, c = ([getattr(s, a) for s in chain] for a in ("mass", "stiffness", "damping"))
        fine = np.geomspace(1, 200, 20001)
        db = to_db(chain_response(m, k, c, fine)["transmissibility"])
        peaks = fine[np.flatnonzero((db[1:-1] > db[:-2]) & (db[1:-1] > db[2:])) + 1]
        freqs = np.unique(np.concatenate([np.geomspace(1, 200, 40), peaks]))
        exact = chain_response(m, k, c, freqs)["transmissibility"]
        for integ in ("Euler", "implicitfast", "RK4"):
            for h in (2e-4, 1e-4, 5e-5, 2e-5):
                raw["analysis"].update(integrator=integ, timestep_s=h, threads=1,
                                       frequencies_hz=freqs.tolist())
                scenario = validate(raw)
                t0 = time.perf_counter()
                case = run_case(scenario)
                wall = time.perf_counter() - t0
                got = case.frf.output("transmissibility").response
                err = np.max(np.abs(to_db(got) - to_db(exact)))
                ph = np.max(np.abs(np.degrees(np.angle(got / exact))))
                us = 1e6 * wall / case.frf.extra["steps"]
                print(f"{name:<16} {integ:<12} {h:>8.0e} {err:>11.4f} {ph:>11.3f} {us:>8.2f}")


if __name__ == "__main__":
    main()
