"""Fast time-domain methods (issue 8): short dwells and periodic multisine vs exact/linear FRFs."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import to_db
from satsim.pipeline.frf import run_case
from satsim.scenario import load_raw, validate
from satsim.simulation.multisine import design, euler_operators
from satsim.theory.chain import chain_response

#: Issue 8: short dwells within 0.05 dB, multisine within 0.1 dB of the reference.
SHORT_DWELL_TOL_DB = 0.05
MULTISINE_TOL_DB = 0.1


def chain_exact(scenario, freqs):
    ch = scenario.model.chain
    return chain_response([s.mass for s in ch], [s.stiffness for s in ch],
                          [s.damping for s in ch], freqs)["transmissibility"]


@pytest.mark.parametrize("name", ["lumped_2stage", "lumped_3stage_y", "lumped_3stage_z"])
def test_short_dwell_two_cycles(name):
    """One settling cycle and a two-cycle window: the linear steady-state start plus the
    fitted free decays leave < 0.05 dB."""
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    raw["analysis"].update(
        frequencies_hz={"spacing": "log", "start_hz": 1.0, "stop_hz": 200.0, "count": 30},
        settle={"cycles": 1.0, "min_time_s": 0.0}, dwell={"cycles": 2.0, "min_time_s": 0.0})
    scenario = validate(raw)
    result = run_case(scenario)
    got = result.frf.output("transmissibility").response
    exact = chain_exact(scenario, result.frf.freqs_hz)
    assert np.max(np.abs(to_db(got) - to_db(exact))) < SHORT_DWELL_TOL_DB


@pytest.mark.parametrize("name", ["lumped_2stage", "lumped_3stage_y", "lumped_3stage_x"])
def test_multisine_matches_exact(name):
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    raw["analysis"].update(
        method="multisine",
        frequencies_hz={"spacing": "linear", "start_hz": 1.0, "stop_hz": 200.0, "count": 200},
        multisine={"resolution_hz": 1.0, "periods": 2})
    scenario = validate(raw)
    result = run_case(scenario)
    f = result.frf.freqs_hz
    np.testing.assert_allclose(f, np.arange(1, 201), rtol=1e-12)
    for o in result.frf.outputs:
        assert np.max(np.abs(o.db - to_db(o.exact))) < MULTISINE_TOL_DB, o.name
        assert np.max(np.abs(o.db - to_db(o.linear))) < MULTISINE_TOL_DB, o.name
    ph = np.degrees(np.angle(result.frf.output("transmissibility").response /
                             chain_exact(scenario, f)))
    assert np.max(np.abs(ph)) < 0.1


@pytest.mark.parametrize("runs", [2, 3])
def test_multisine_runs_at_other_phases_match_exact(runs):
    # One measured period per run, runs started at r T / runs from the linear periodic state:
    # each run's DFT is referred to its own start time, so every run (and their mean) must
    # still match the exact chain; the two estimates of the transient check agree closely.
    raw = load_raw(SCENARIOS / "lumped_3stage_y.yaml")
    raw["analysis"].update(
        method="multisine",
        frequencies_hz={"spacing": "linear", "start_hz": 1.0, "stop_hz": 200.0, "count": 200},
        multisine={"resolution_hz": 1.0, "periods": 1, "runs": runs})
    scenario = validate(raw)
    result = run_case(scenario)
    for o in result.frf.outputs:
        assert np.max(np.abs(o.db - to_db(o.exact))) < MULTISINE_TOL_DB, o.name
        assert np.max(o.transient_db) < MULTISINE_TOL_DB, o.name
    ph = np.degrees(np.angle(result.frf.output("transmissibility").response /
                             chain_exact(scenario, result.frf.freqs_hz)))
    assert np.max(np.abs(ph)) < 0.1


def test_multisine_design_snaps_to_lines():
    raw = load_raw(SCENARIOS / "lumped_2stage.yaml")
    raw["analysis"].update(method="multisine", frequencies_hz=[0.2, 10.4, 10.6, 97.0],
                           multisine={"resolution_hz": 2.0})
    analysis = validate(raw).analysis
    des = design(analysis.frequencies(), analysis)
    # Lines k df nearest the request, at least df, duplicates merged.
    np.testing.assert_allclose(des.freqs_hz, [2.0, 10.0, 96.0])
    assert des.steps_per_period * analysis.timestep_s == pytest.approx(0.5)


def test_multisine_on_isolator_matches_linear():
    raw = load_raw(SCENARIOS / "isolator_rigid.yaml")
    raw["analysis"].update(method="multisine",
                           frequencies_hz={"spacing": "linear", "start_hz": 2.0,
                                           "stop_hz": 200.0, "count": 100},
                           multisine={"resolution_hz": 2.0, "periods": 2})
    result = run_case(validate(raw))
    for o in result.frf.outputs:
        assert np.max(np.abs(o.db - to_db(o.linear))) < MULTISINE_TOL_DB, o.name


def test_multisine_log_frames_follow_frames_per_period():
    """Logs of a multisine: frames_per_period frames per period of the highest line, capped."""
    from satsim.simulation.multisine import MAX_RECORDED_FRAMES, recording_decimation

    # 1 s period at 1e-5 s; top line 50 Hz, 16 frames a period: every 125th step, 800 frames.
    assert recording_decimation(100_000, 1e-5, 50.0, 16) == 125
    # Top line 200 Hz would need 3200 frames: capped at MAX_RECORDED_FRAMES.
    decim = recording_decimation(100_000, 1e-5, 200.0, 16)
    assert 100_000 / decim <= MAX_RECORDED_FRAMES < 100_000 / (decim - 1)


def test_short_dwell_on_a_mesh_with_many_modes_near_the_drive():
    """Cube (dozens of modes): a two-cycle window cannot tell every free decay from the drive;
    the fit keeps only the decays it can separate and stays on the linearised FRF (before
    that it erred by tens of dB at 16-18 Hz, between the isolator modes)."""
    raw = load_raw(SCENARIOS / "cube_elastic_dwell.yaml",
                   ["model.cube.cells=5", "analysis.frequencies_hz=[16.0, 18.0]"])
    result = run_case(validate(raw))
    for name in ("accel_top", "accel_side"):
        out = result.frf.output(name)
        assert np.max(np.abs(to_db(out.response) - to_db(out.linear))) < 0.5, name


def test_separable_prefix_drops_decays_that_look_like_the_drive():
    from satsim.simulation.harmonic import MIN_DRIVE_SEPARATION, separable_prefix

    t = np.linspace(0.0, 0.1, 2001)
    drive = np.column_stack([np.cos(2 * np.pi * 20 * t), np.sin(2 * np.pi * 20 * t)])
    far = np.column_stack([np.cos(2 * np.pi * 300 * t), np.sin(2 * np.pi * 300 * t)])
    near = np.column_stack([np.cos(2 * np.pi * 21 * t), np.sin(2 * np.pi * 21 * t)])
    assert separable_prefix(far, drive) == 2
    assert separable_prefix(np.hstack([far, near]), drive) == 2  # 21 Hz in 2 cycles: too close
    # The kept columns leave at least MIN_DRIVE_SEPARATION of the drive outside their span.
    Q, _ = np.linalg.qr(far)
    left = np.linalg.norm(drive - Q @ (Q.T @ drive), axis=0) / np.linalg.norm(drive, axis=0)
    assert np.all(left >= MIN_DRIVE_SEPARATION)


def test_euler_operators_tend_to_the_continuous_ones():
    # w_e^2 = 4 sin^2(w h/2)/h^2 = w^2 (1 - (w h)^2/12 + ...), s_c = (1 - e^{-iwh})/h
    # = i w + w^2 h / 2 + ...: the series, not the code's own formula, is the reference.
    w, h = 2 * np.pi * np.array([1.0, 50.0, 200.0]), 2e-5
    we2, sc = euler_operators(w, h)
    # Tolerances: the first omitted terms, (w h)^4 / 360 and (w h)^3 / 24 relative.
    np.testing.assert_allclose(we2, w**2 * (1 - (w * h) ** 2 / 12), rtol=1e-8)
    np.testing.assert_allclose(sc, 1j * w + w**2 * h / 2 - 1j * w**3 * h**2 / 6, rtol=1e-6)


def _euler_multisine(name: str, **multisine):
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    raw["analysis"].update(
        method="multisine", integrator="Euler", timestep_s=2e-5,
        frequencies_hz={"spacing": "linear", "start_hz": 1.0, "stop_hz": 200.0, "count": 200},
        multisine={"resolution_hz": 1.0, "periods": 1, **multisine})
    return validate(raw)


@pytest.mark.parametrize("name,runs", [("lumped_2stage", 2), ("lumped_3stage_y", 2),
                                       ("lumped_3stage_y", 3), ("lumped_3stage_y", 1)])
def test_euler_multisine_starts_on_its_own_periodic_orbit(name, runs):
    # One period split between the runs, each started on Euler's periodic orbit at its own
    # phase: nothing is left to decay, so the joins carry round-off only (from the
    # continuous steady state the O(w h) mismatch left up to -37 dB on the 3-stage chain),
    # the runs step one period between them, and the line values differ from the exact
    # chain only by Euler's first-order error (h = 2e-5 s: < 0.05 dB).
    scenario = _euler_multisine(name, runs=runs)
    result = run_case(scenario)
    o = result.frf.output("transmissibility")
    assert np.max(o.transient_db) < -100.0
    assert not o.untrusted.any()
    assert result.frf.extra["steps"] == design(result.frf.freqs_hz, scenario.analysis).steps_per_period
    exact = chain_exact(scenario, result.frf.freqs_hz)
    assert np.max(np.abs(o.db - to_db(exact))) < 0.05


#: The joins' transient is computed for the linearised Euler step, which a chain of slide
#: joints and springs is: predicted and true transient agree to round-off on it (measured
#: within 0.11 dB, the rest the reference's own residual); 0.5 dB is the tolerance.
JOIN_CHECK_TOL_DB = 0.5


@pytest.mark.parametrize("name,runs", [("lumped_3stage_y", 2), ("lumped_2stage", 3)])
def test_split_period_check_is_the_transient_the_joins_leave(monkeypatch, name, runs):
    """Started off the orbit (on the continuous steady state instead), each run carries a
    real transient into the joined period. The check, computed from the state mismatch at
    the joins alone, must equal the true error of every line against a settled run of the
    same Euler model (independent: one whole period discarded, no joins), and flag exactly
    the lines whose true error is above the trust threshold."""
    from satsim.analysis.frf import TRUST_THRESHOLD_DB
    from satsim.simulation import multisine

    settled = run_case(_euler_multisine(name, runs=1, settle_periods=1))
    truth = settled.frf.output("transmissibility").response
    monkeypatch.setattr(multisine, "euler_periodic_states",
                        lambda model, lin, f, h, i, continuous: (np.asarray(continuous),
                                                                 np.zeros(len(f))))
    o = run_case(_euler_multisine(name, runs=runs)).frf.output("transmissibility")
    true_db = 20 * np.log10(np.abs(o.response - truth) / np.abs(truth))
    assert true_db.max() > TRUST_THRESHOLD_DB  # the start really left a transient
    sel = true_db > -100.0
    assert sel.sum() > 150
    assert np.max(np.abs(o.transient_db[sel] - true_db[sel])) < JOIN_CHECK_TOL_DB
    clear = np.abs(true_db - TRUST_THRESHOLD_DB) > JOIN_CHECK_TOL_DB
    np.testing.assert_array_equal(o.untrusted[clear], (true_db > TRUST_THRESHOLD_DB)[clear])


def test_split_period_log_frames_cover_the_period_in_order():
    """Logs of a split period: frames from every run, in time order, evenly spaced over
    one period, each with the state MuJoCo reached after that step."""
    from satsim.pipeline.frf import build
    from satsim.simulation import multisine
    from satsim.simulation.records import Recording

    scenario = _euler_multisine("lumped_3stage_y", runs=3)

    _, plant, lin = build(scenario)
    freqs = scenario.analysis.frequencies()
    res = multisine.run_multisine(plant, lin, freqs, scenario.analysis,
                                  record=Recording(frames_per_period=8, periods=1))
    (trace,) = res.traces
    des = design(freqs, scenario.analysis)
    h = scenario.analysis.timestep_s
    step = np.diff(trace.time_s)
    np.testing.assert_allclose(step, step[0], rtol=1e-9)
    assert trace.time_s[0] == 0.0
    assert trace.time_s[-1] + step[0] == pytest.approx(des.steps_per_period * h)
    np.testing.assert_allclose(trace.state_time_s, trace.time_s + h, rtol=1e-9)
