"""Lumped chains: MuJoCo sine dwell and linearisation against the exact chain solution."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import TRUST_THRESHOLD_DB, to_db
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.theory.chain import chain_natural_frequencies, chain_response

#: Issue acceptance: time-domain transmissibility within 0.1 dB of the exact solution.
DWELL_TOL_DB = 0.1
#: Phase of the time-domain result; RK4 at 1e-4 s measured ~0.002 deg (ZOH drive centred).
DWELL_TOL_PHASE_DEG = 0.1
#: Linearisation by finite differences of linear springs: exact up to round-off.
LINEAR_REL_TOL = 1e-6
#: Modal frequencies of the linearised model vs the closed-form eigenproblem.
MODES_REL_TOL = 1e-4  # 0.01 %


def chain_arrays(scenario):
    chain = scenario.model.chain
    return ([s.mass for s in chain], [s.stiffness for s in chain], [s.damping for s in chain])


def exact_peaks(scenario, lo=1.0, hi=200.0) -> np.ndarray:
    """Frequencies of the exact transmissibility's maxima, found on a fine grid."""
    f = np.geomspace(lo, hi, 20001)
    db = to_db(chain_response(*chain_arrays(scenario), f)["transmissibility"])
    i = np.flatnonzero((db[1:-1] > db[:-2]) & (db[1:-1] > db[2:])) + 1
    return f[i]


def dwell_scenario(name: str):
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    base = validate(raw)
    freqs = np.unique(np.concatenate([np.geomspace(1.0, 200.0, 30), exact_peaks(base)]))
    raw["analysis"]["frequencies_hz"] = [float(f) for f in freqs]
    return validate(raw)


@pytest.mark.parametrize("name", ["lumped_2stage", "lumped_3stage_y", "lumped_3stage_x",
                                  "lumped_3stage_z"])
def test_sine_dwell_matches_exact(name):
    scenario = dwell_scenario(name)
    freqs = scenario.analysis.frequencies()
    assert len(freqs) >= 30 and freqs[0] <= 1.0 and freqs[-1] >= 200.0
    peaks = exact_peaks(scenario)
    assert len(peaks) >= 1 and np.all(np.isin(peaks, freqs))
    result = run_case(scenario)
    exact = chain_response(*chain_arrays(scenario), freqs)
    got = result.frf.output("transmissibility").response
    err_db = to_db(got) - to_db(exact["transmissibility"])
    assert np.max(np.abs(err_db)) < DWELL_TOL_DB, (freqs[np.argmax(np.abs(err_db))], err_db)
    err_ph = np.degrees(np.angle(got / exact["transmissibility"]))
    assert np.max(np.abs(err_ph)) < DWELL_TOL_PHASE_DEG
    # Accelerations of every mass, too (the driven mass has direct feedthrough).
    for i, stage in enumerate(scenario.model.chain):
        acc = result.frf.output(f"accel_{stage.name}").response
        err = to_db(acc) - to_db(exact["acceleration"][:, i])
        assert np.max(np.abs(err)) < DWELL_TOL_DB, (stage.name, np.max(np.abs(err)))


@pytest.mark.parametrize("name", ["lumped_1stage", "lumped_2stage", "lumped_3stage_y",
                                  "lumped_3stage_x"])
def test_linearised_frf_equals_exact(name):
    scenario = validate(load_raw(SCENARIOS / f"{name}.yaml"))
    freqs = np.geomspace(0.5, 500.0, 200)
    _, plant, lin = build(scenario)
    H = linear.frf(lin, freqs)
    exact = chain_response(*chain_arrays(scenario), freqs)
    j = plant.output_names.index("transmissibility")
    rel = np.abs(H[:, j] / exact["transmissibility"] - 1)
    assert np.max(rel) < LINEAR_REL_TOL
    for i, stage in enumerate(scenario.model.chain):
        j = plant.output_names.index(f"accel_{stage.name}")
        rel = np.abs(H[:, j] / exact["acceleration"][:, i] - 1)
        assert np.max(rel) < LINEAR_REL_TOL


def test_linearisation_reads_mujoco_not_scenario():
    """K and C come from MuJoCo's passive forces: editing the compiled model changes them."""
    scenario = validate(load_raw(SCENARIOS / "lumped_1stage.yaml"))
    _, plant, _ = build(scenario)
    plant.model.jnt_stiffness[0] *= 2.0
    plant.model.dof_damping[0] *= 3.0
    lin = linear.linearize(plant)
    assert lin.K[0, 0] == pytest.approx(2 * 56321.0, rel=1e-9)
    assert lin.C[0, 0] == pytest.approx(3 * 600.0, rel=1e-9)


def test_isolator_mode_13354_hz():
    scenario = validate(load_raw(SCENARIOS / "lumped_1stage.yaml"))
    _, _, lin = build(scenario)
    f = linear.modes(lin).frequencies_hz
    closed_form = np.sqrt(56321.0 / 8.0) / (2 * np.pi)
    assert f[0] == pytest.approx(closed_form, rel=MODES_REL_TOL)
    assert f[0] == pytest.approx(13.354, rel=MODES_REL_TOL)  # the paper's printed value


@pytest.mark.parametrize("name", ["lumped_2stage", "lumped_3stage_y"])
def test_coupled_modes_match_eigenproblem(name):
    scenario = validate(load_raw(SCENARIOS / f"{name}.yaml"))
    _, _, lin = build(scenario)
    m, k, c = chain_arrays(scenario)
    expected = chain_natural_frequencies(m, k)
    np.testing.assert_allclose(linear.modes(lin).frequencies_hz, expected, rtol=MODES_REL_TOL)


def test_damping_ratio_single_stage():
    scenario = validate(load_raw(SCENARIOS / "lumped_1stage.yaml"))
    _, _, lin = build(scenario)
    zeta = linear.modes(lin).damping_ratios[0]
    assert zeta == pytest.approx(600.0 / (2 * np.sqrt(56321.0 * 8.0)), rel=1e-9)


def test_start_from_rest_converges_to_same_answer():
    """The linear steady-state start is a shortcut, not a bias: a dwell from rest, settled
    long enough for the slowest mode to decay by 1e-5, gives the same amplitude."""
    raw = load_raw(SCENARIOS / "lumped_2stage.yaml")
    scenario = validate(raw)
    m, k, c = chain_arrays(scenario)
    _, _, lin = build(scenario)
    modes = linear.modes(lin)
    sigma = np.min(modes.damping_ratios * 2 * np.pi * modes.frequencies_hz)
    settle = float(np.log(1e5) / sigma)
    freqs = [20.0, 52.4, 120.0]
    raw["analysis"].update(frequencies_hz=freqs,
                           settle={"initial_state": "rest", "min_time_s": settle})
    result = run_case(validate(raw))
    exact = chain_response(m, k, c, freqs)["transmissibility"]
    err = to_db(result.frf.output("transmissibility").response) - to_db(exact)
    assert np.max(np.abs(err)) < 0.01
    assert np.max(result.frf.output("transmissibility").transient_db) < TRUST_THRESHOLD_DB


def test_euler_error_is_first_order_in_timestep():
    """Convergence check of the time integration: semi-implicit Euler's error at the plate
    peak halves with the timestep (observed order 1), RK4 is far more accurate."""
    raw = load_raw(SCENARIOS / "lumped_2stage.yaml")
    freqs = [58.0]
    errs = {}
    for integ, h in [("Euler", 1e-4), ("Euler", 5e-5), ("RK4", 1e-4)]:
        raw["analysis"].update(frequencies_hz=freqs, integrator=integ, timestep_s=h,
                               settle={"cycles": 60})
        scenario = validate(raw)
        got = run_case(scenario).frf.output("transmissibility").response
        exact = chain_response(*chain_arrays(scenario), freqs)["transmissibility"]
        errs[(integ, h)] = abs(float(to_db(got)[0] - to_db(exact)[0]))
    order = np.log2(errs[("Euler", 1e-4)] / errs[("Euler", 5e-5)])
    assert 0.7 < order < 1.3, errs
    assert errs[("RK4", 1e-4)] < 0.1 * errs[("Euler", 1e-4)], errs
