"""What the run-up's "spinning vs at rest" dB figure is made of (issue 17's correction).

    python bench/imbalance_phase.py [--scenario scenarios/isolator_runup.yaml] [--rpm 8000]

The order-1 leg force of the isolator on rigid ground at one wheel speed, from the analytic
spinning platform on legs (``satsim.theory.spinning_hexapod``, no MuJoCo), for the scenario's
static (U_s) and dynamic (U_d) imbalance at the scenario's relative phase
(``excitation.imbalance.dynamic_phase_deg``, delta: the static force along the wheel angle
phi, the dynamic torque along phi + 90 deg + delta): spinning vs at rest with both imbalances
(what the run-up's ``at_rest`` prediction compares), against the paper's method (at rest,
static imbalance only: the unit-force FRF x U_s Omega^2), the gyroscopic part alone (static
only, spinning vs at rest), and the spread of the spinning-vs-rest change over every relative
phase (a real wheel's is unknown), in 5-degree steps.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

import satsim.pipeline.runup as ru
from satsim.analysis.imbalance_phase import PHASE_SHIFTS_DEG, PHASE_STEP_DEG
from satsim.excitation.imbalance import disturbance_model, dynamic_phases, split_load_phasors
from satsim.modelgen import runup_model
from satsim.scenario import load_scenario
from satsim.theory import spinning_hexapod as sh

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "isolator_runup.yaml")
    ap.add_argument("--rpm", type=float, default=8000.0)
    args = ap.parse_args()
    scenario = load_scenario(args.scenario)
    dist = disturbance_model(scenario.excitation.imbalance)
    model = runup_model(scenario)
    oracle = ru._oracle(scenario, model)
    if oracle is None:
        raise SystemExit(f"{args.scenario}: needs an isolator on rigid ground (the oracle's case)")
    w = args.rpm * 2 * np.pi / 60
    f = w / (2 * np.pi)
    platform, frame = oracle.platform, oracle.frame  # documented geometry (theory.wheel_unit)
    point = platform.rotor_center  # the loads act at the wheel's mass centre
    split = split_load_phasors(dist, 1.0, w, np.zeros(1))  # F + e^{i delta} D
    L_s, L_d = split.fixed[0], split.dynamic[0]
    delta = float(dynamic_phases(scenario)[0])

    def leg(speed: float, L: np.ndarray) -> float:
        _, g = sh.forced_response(platform, speed, f, point, frame @ L[:3], frame @ L[3:])
        return float(np.linalg.norm(g))

    def db(a: float, b: float) -> float:
        return 20 * np.log10(a / b)

    both = L_s + np.exp(1j * delta) * L_d
    print(f"{args.scenario.name}, {args.rpm:g} rpm, U_s {dist.static:g} kg m, "
          f"U_d {dist.dynamic:g} kg m^2, dynamic_phase_deg {np.degrees(delta):g}, "
          "order-1 leg force (resultant)")
    rows = [("spinning vs at rest, both at the scenario's phase:", leg(w, both), leg(0, both)),
            ("spinning, both, vs the paper's U_s-only at rest:", leg(w, both), leg(0, L_s)),
            ("  of which gyroscopic (U_s only, spin vs rest):", leg(w, L_s), leg(0, L_s)),
            ("at rest, both vs U_s only:", leg(0, both), leg(0, L_s))]
    for label, a, b in rows:
        print(f"{label:<52}{db(a, b):+6.2f} dB")
    change = [db(leg(w, L_s + np.exp(1j * p) * L_d), leg(0, L_s + np.exp(1j * p) * L_d))
              for p in np.radians(PHASE_SHIFTS_DEG)]
    print(f"spinning vs at rest over the relative phase ({PHASE_STEP_DEG:g} deg steps): "
          f"{min(change):+.1f} ... {max(change):+.1f} dB")


if __name__ == "__main__":
    main()
