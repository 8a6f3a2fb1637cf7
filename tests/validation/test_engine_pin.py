"""A change detector for the physics engine: the shipped cube's linearised model and a short
time-domain run, pinned (issue 26).

This is not a physical check (every physical claim is checked against an independent
reference elsewhere): it makes a new MuJoCo release, or a new numpy/scipy, fail loudly when
it changes the numbers satsim's results rest on, instead of moving them silently. The pins
are the main job's cube (``scenarios/cube_elastic.yaml``, 12 cells) at the versions in
``engine_pin.json``:
- the first 30 elastic natural frequencies to 1e-6 (relative);
- K, M and C: their stored-entry counts exactly, their Frobenius norms and a seeded random
  quadratic form v^T A v to 1e-9 (linearisation is exact for the tendons and masses and a
  centred difference elsewhere: a change of the engine shows as 1e-6 or more, round-off as
  1e-13);
- 200 Euler steps of the plant from rest with 1 N on the first drive input: the norms of
  qpos, qvel and the sensor data to 1e-7 (steps of a stable model do not grow round-off).

When it fails after a deliberate upgrade: run ``python bench/engine_versions.py OLD NEW``
(docs/tests.md: every figure that moves, measured side by side), re-measure the docs, then
re-pin with ``python tests/validation/test_engine_pin.py --write``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
import scipy

ROOT = Path(__file__).resolve().parents[2]
PIN_FILE = Path(__file__).with_name("engine_pin.json")
SCENARIO = ROOT / "scenarios" / "cube_elastic.yaml"
#: Elastic modes pinned, and the frequency (Hz) below which a mode is a rigid-body one (the
#: free box's six are at ~1e-3 Hz, round-off of the linearisation: not pinned).
N_MODES = 30
RIGID_BELOW_HZ = 0.5
MODES_RTOL = 1e-6
MATRIX_RTOL = 1e-9
STEPS = 200
STEPS_RTOL = 1e-7


def fingerprint() -> dict:
    """The pinned quantities of the shipped cube at the installed versions."""
    from satsim.pipeline.frf import build
    from satsim.scenario.load import load_scenario
    from satsim.simulation import linear

    _, plant, lin = build(load_scenario(SCENARIO))
    K, M, C = lin.sparse
    v = np.random.default_rng(26).standard_normal(lin.nv)
    md = linear.modes(lin, N_MODES + 12)
    elastic = md.frequencies_hz[md.frequencies_hz > RIGID_BELOW_HZ][:N_MODES]
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]
    mujoco.mj_step(m, d, STEPS)
    return {
        "versions": {"mujoco": mujoco.__version__, "numpy": np.__version__,
                     "scipy": scipy.__version__},
        "nv": int(lin.nv),
        "nnz": {k: int(A.nnz) for k, A in zip("KMC", (K, M, C))},
        "frobenius": {k: float(scipy.sparse.linalg.norm(A)) for k, A in zip("KMC", (K, M, C))},
        "quadratic_form": {k: float(v @ (A @ v)) for k, A in zip("KMC", (K, M, C))},
        "elastic_modes_hz": [float(f) for f in elastic],
        "after_steps": {"qpos": float(np.linalg.norm(d.qpos - m.qpos0)),
                        "qvel": float(np.linalg.norm(d.qvel)),
                        "sensordata": float(np.linalg.norm(d.sensordata))},
    }


def changes(pinned: dict, now: dict) -> list[str]:
    """Every pinned quantity that moved past its tolerance, as 'what: pinned -> now'."""
    out = []

    def check(name: str, a: float, b: float, rtol: float) -> None:
        if not np.isclose(b, a, rtol=rtol, atol=0.0):
            out.append(f"{name}: {a:.10g} -> {b:.10g} ({(b / a - 1) * 100:+.3g} %, "
                       f"tolerance {rtol:g})")

    if now["nv"] != pinned["nv"]:
        out.append(f"nv: {pinned['nv']} -> {now['nv']}")
        return out
    for k in "KMC":
        if now["nnz"][k] != pinned["nnz"][k]:
            out.append(f"{k} stored entries: {pinned['nnz'][k]} -> {now['nnz'][k]}")
        check(f"|{k}|_F", pinned["frobenius"][k], now["frobenius"][k], MATRIX_RTOL)
        check(f"v^T {k} v", pinned["quadratic_form"][k], now["quadratic_form"][k], MATRIX_RTOL)
    for i, (a, b) in enumerate(zip(pinned["elastic_modes_hz"], now["elastic_modes_hz"])):
        check(f"elastic mode {i + 1} (Hz)", a, b, MODES_RTOL)
    for k, a in pinned["after_steps"].items():
        check(f"|{k}| after {STEPS} Euler steps", a, now["after_steps"][k], STEPS_RTOL)
    return out


@pytest.fixture(scope="module")
def now() -> dict:
    return fingerprint()


def test_the_engine_reproduces_the_pinned_cube(now):
    pinned = json.loads(PIN_FILE.read_text())
    moved = changes(pinned, now)
    assert not moved, (
        f"the installed engine changes the shipped cube's model (pinned at "
        f"{pinned['versions']}, installed {now['versions']}):\n  " + "\n  ".join(moved)
        + "\nIf this upgrade is deliberate: python bench/engine_versions.py, re-measure the "
        "docs, then python tests/validation/test_engine_pin.py --write (docs/tests.md).")


def test_the_detector_sees_a_change_of_a_part_per_million(now):
    """The tolerances are tight enough to see a 1e-6 change of one stiffness (a detector
    that cannot fire is no detector)."""
    pinned = json.loads(PIN_FILE.read_text())
    moved = json.loads(json.dumps(now))
    moved["frobenius"]["K"] *= 1 + 1e-6
    moved["elastic_modes_hz"][0] *= 1 + 2e-6
    assert len(changes(pinned, moved)) == len(changes(pinned, now)) + 2


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python tests/validation/test_engine_pin.py --write  (re-pins)")
    PIN_FILE.write_text(json.dumps(fingerprint(), indent=2) + "\n")
    print(f"wrote {PIN_FILE}")
