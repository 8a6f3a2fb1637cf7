"""Run-up of the isolator: whirl of the spinning isolator, order-1 curves against the
unit-force FRF (wheel at rest) and the analytic gyroscopic model (spinning), the run-up's
scenario checks (speed schedules: tests/excitation; order tracking: tests/analysis)."""

from __future__ import annotations

import copy
import json

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.campbell import QUASI_STEADY_MIN_RATIO
from satsim.analysis.frf import to_db
from satsim.analysis.imbalance_phase import PHASE_SHIFTS_DEG, over_dynamic_phase
from satsim.analysis.whirl import mode_whirl
from satsim.cli import main
from satsim.errors import ScenarioError
from satsim.excitation.imbalance import load_phasors
from satsim.modelgen import generate, rotor, runup_model
from satsim.outputs.runup.files import CSV_FILE, PLOTS, write_runup
from satsim.pipeline.frf import build
from satsim.pipeline.runup import run_runup, sweep_crossings
from satsim.scenario import load_raw, load_scenario, validate
from satsim.simulation import linear, spinning
from satsim.simulation.plant import compile_plant
from satsim.simulation.stepping import state_at
from satsim.theory import spinning_hexapod as sh
from satsim.theory.wheel_unit import documented_mount_frame, documented_unit

#: Issue acceptance: whirl frequencies of MuJoCo's spinning model vs the analytic one.
WHIRL_REL_TOL = 0.01
#: Issue acceptance: order-1 response of a short (6 s, 5x faster) run-up vs FRF x load, away
#: from resonance; the shipped 30 s run-up's claim (0.05 dB vs the spinning rigid body on legs)
#: lives in `satsim verify` (case isolator_runup).
RUNUP_VS_FRF_TOL_DB = 1.0
#: MuJoCo's linearisation about the spinning state vs the analytic model (both exact
#: linear models of the same system: only finite-difference error remains).
LINEAR_VS_ANALYTIC_TOL_DB = 1e-3
#: The gyroscopic coupling must matter in this test (else the spinning checks prove
#: nothing): at the top speed spinning and at-rest predictions differ by more than this.
GYROSCOPIC_EFFECT_MIN_DB = 10.0
#: (a) applied vs (b) physical imbalance on the isolator: same run, two load paths.
APPLIED_VS_PHYSICAL_DB = 0.05
APPLIED_VS_PHYSICAL_DEG = 0.5
#: Superposition over the dynamic imbalance's phase vs recomputing from the loads: the same
#: linear model, so round-off only.
SUPERPOSITION_REL_TOL = 1e-9

RPM = 2 * np.pi / 60


# ---------------------------------------------------------------------- whirl of the rotor


GEOMETRIES = {
    "paper": {},
    "tilted": {"isolator": {"base_radius": 0.2, "platform_radius": 0.07, "height": 0.12,
                            "leg_stiffness": 2.0e5, "platform_mass": 0.7},
               "flywheel": {"mass": 5.0, "radius": 0.09, "thickness": 0.04,
                            "mount_angle_deg": 45.0, "mount_axis": "z"}},
}


def isolator_scenario(changes: dict, **run_up):
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    for section, values in changes.items():
        raw["model"][section] = {**raw["model"][section], **values}
    for key, value in run_up.items():
        raw["analysis"]["run_up"]["profile"][key] = value
    return validate(raw)


def analytic_platform(scenario, servo: rotor.ServoGains | None) -> sh.SpinningPlatform:
    """The oracle, from the scenario's numbers and docs/wheel_unit.md's geometry (written in
    satsim/theory/wheel_unit.py, not the generator's; same construction as test_isolator)."""
    iso, w = scenario.model.isolator, scenario.model.flywheel
    geo = documented_unit(iso, w)
    return sh.SpinningPlatform(geo.base, geo.platform, iso.leg_stiffness, iso.leg_damping,
                               iso.platform_mass, geo.platform_com, geo.platform_inertia,
                               w.mass, geo.wheel_center, geo.spin_axis, geo.wheel_polar,
                               geo.wheel_transverse,
                               servo.kp if servo else 0.0, servo.kv if servo else 0.0)


def spinning_plant(scenario, prescribed: bool):
    model = rotor.runup_mjcf(generate(scenario), static=0.0, dynamic=0.0, physical=False,
                             prescribed=prescribed, rigid=False)
    return model, compile_plant(model.generated)


def mujoco_modes(lin: linear.LinearModel) -> tuple[np.ndarray, np.ndarray]:
    nv = lin.nv
    s, V = np.linalg.eig(linear.state_matrix(lin))
    keep = s.imag > 1e-6 * (1 + np.abs(s))
    order = np.argsort(s[keep].imag)
    assert len(s) == 2 * nv
    return s[keep][order], V[:nv, keep][:, order]


@pytest.mark.parametrize("prescribed", [False, True], ids=["torque", "prescribed"])
@pytest.mark.parametrize("geometry", list(GEOMETRIES))
def test_whirl_frequencies_match_analytic_gyroscopic_model(geometry, prescribed):
    """Eigenvalues of MuJoCo's model linearised about the spinning wheel vs the analytic
    platform on legs with the gyroscopic matrix -I_p Omega [a x]: every oscillating mode, and
    its forward / backward whirl sense, at three speeds."""
    scenario = isolator_scenario(GEOMETRIES[geometry])
    model, plant = spinning_plant(scenario, prescribed)
    sp = analytic_platform(scenario, model.servo)
    axis = documented_unit(scenario.model.isolator, scenario.model.flywheel).spin_axis
    fw, bw = [], []
    for rpm in (2000.0, 5000.0, 8000.0):
        plant_lin = spinning.linearize_spinning(plant, rpm * RPM)
        s_mj, V = mujoco_modes(plant_lin)
        s_th, whirl_th = sh.modes(sp, rpm * RPM)
        assert len(s_mj) == len(s_th)
        np.testing.assert_allclose(s_mj.imag, s_th.imag, rtol=WHIRL_REL_TOL)
        np.testing.assert_allclose(s_mj.real, s_th.real, rtol=WHIRL_REL_TOL)
        whirl_mj = mode_whirl(V, plant_lin.M, slice(3, 6), axis)
        tilted = whirl_th != 0
        np.testing.assert_array_equal(whirl_mj[tilted], whirl_th[tilted])
        fw.append(np.max(s_th.imag[whirl_th > 0]))
        bw.append(np.min(s_th.imag[whirl_th < 0]))
    # The rocking pair splits: forward whirl rises with speed, backward whirl falls.
    assert np.all(np.diff(fw) > 0) and np.all(np.diff(bw) < 0), (fw, bw)
    assert fw[-1] > 10 * bw[-1]


def matrix_pencil(z: np.ndarray, dt: float, order: int) -> np.ndarray:
    """Poles s of a sum of complex exponentials sampled at dt (matrix pencil, SVD-truncated)."""
    L = 6 * order  # pencil parameter: enough columns to separate ``order`` exponentials
    # Columns of the Hankel matrix are the signal shifted in time: its column space holds
    # (lambda_k^i)_i, and shifting by one sample multiplies by lambda_k.
    Y = np.lib.stride_tricks.sliding_window_view(z, L + 1)
    U = np.linalg.svd(Y, full_matrices=False)[0][:, :order]
    lam = np.linalg.eigvals(np.linalg.pinv(U[:-1]) @ U[1:])
    return np.log(lam) / dt


def test_free_whirl_in_the_time_domain():
    """A small tilt of the spinning isolator rings at the analytic forward and backward
    whirl frequencies (signed: the tilt rate theta_1 + i theta_2 turns with or against the
    spin), stepped by MuJoCo's integrator, not linearised."""
    scenario = isolator_scenario({})
    rpm = 3000.0
    model, plant = spinning_plant(scenario, prescribed=False)
    sp = analytic_platform(scenario, None)
    s_th, whirl = sh.modes(sp, rpm * RPM)
    m = plant.model
    qvel = np.zeros(m.nv)
    qvel[spinning.hinge_dof(m)] = rpm * RPM
    e1, e2 = model.frame[:, 0], model.frame[:, 1]
    qvel[3:6] = 1e-3 * e1  # a tilt rate about a radial axis (free joint: body = world axes)
    x0 = state_at(m, np.zeros(m.nv), qvel)
    nstep, decim = 20_000, 20
    state, _ = mujoco.rollout.rollout(m, mujoco.MjData(m), x0[None], np.zeros((1, nstep, m.nu)))
    ang = state[0, ::decim, 1 + m.nq + 3:1 + m.nq + 6]
    z = ang @ e1 + 1j * ang @ e2
    dt = decim * m.opt.timestep
    s_fit = matrix_pencil(z, dt, order=12)
    # The gyroscopic pair: the slowest backward and the fastest forward whirl.
    pair = [int(np.flatnonzero(whirl < 0)[0]), int(np.flatnonzero(whirl > 0)[-1])]
    assert s_th[pair[1]].imag > 10 * s_th[pair[0]].imag
    for k in pair:
        want = whirl[k] * s_th[k].imag  # signed: forward whirl at positive frequency
        got = s_fit[np.argmin(np.abs(s_fit.imag - want) + np.abs(s_fit.real - s_th[k].real))]
        assert abs(got.imag - want) < WHIRL_REL_TOL * abs(want), (k, got, s_th[k], whirl[k])


# -------------------------------------------------------------- run-up vs FRF and oracle


def short_runup(method="applied", control="torque", duration=6.0, dynamic=None,
                dynamic_phase_deg=0.0):
    """isolator_runup.yaml, 1000 -> 8000 rpm in ``duration`` s (a faster sweep: only the
    windows away from resonance are held to the quasi-steady tolerance)."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["run_up"]["profile"].update(duration_s=duration, control=control)
    raw["analysis"]["settle"]["min_time_s"] = 0.3
    raw["excitation"]["imbalance"]["method"] = method
    if dynamic is not None:
        raw["excitation"]["imbalance"]["dynamic"] = dynamic
    raw["excitation"]["imbalance"]["dynamic_phase_deg"] = dynamic_phase_deg
    return validate(raw)


LEG = ["leg_force_x", "leg_force_z"]  # the radial components (upright wheel: spin axis y)


def away_from_resonance(result) -> np.ndarray:
    far = ~result.near_resonance[:, 0]
    assert far.sum() > 0.8 * len(far)  # the check covers most of the sweep
    return far


def test_short_runup_at_rest_matches_unit_force_frf_times_imbalance_within_1_db():
    """Wheel held at rest, static imbalance loads applied along the profile: the order-1
    response is the paper's unit-force FRF (the isolator model of the sine dwell, linearised
    by the existing pipeline) times the rotating load U_s Omega^2 (cos phi e1 + sin phi e2)."""
    scenario = short_runup(dynamic=0.0)
    result = run_runup(scenario, spin=False)
    tr = result.track
    _, plant, lin = build(scenario)
    frame = documented_mount_frame(  # docs/runup.md's frame, not read from the generated XML
        documented_unit(scenario.model.isolator, scenario.model.flywheel).spin_axis)
    e1, e2 = frame[:, 0], frame[:, 1]
    us = scenario.excitation.imbalance.static
    rows = [plant.output_index(n) for n in LEG]
    cols = [result.output_names.index(n) for n in LEG]
    want = np.zeros((len(tr.time_s), len(LEG)), dtype=complex)
    for k, w in enumerate(tr.speed):
        H = np.column_stack([linear.frf(lin, [w / (2 * np.pi)], plant.input_index(f"drive_{a}"))[0]
                             for a in "xyz"])  # (n_outputs x 3): per newton along x, y, z
        want[k] = (H @ (us * w**2 * (1j * e1 + e2)))[rows]
    far = away_from_resonance(result)
    err = np.abs(to_db(tr.amplitude[far, 0][:, cols]) - to_db(want[far]))
    assert np.max(err) < RUNUP_VS_FRF_TOL_DB, np.max(err)
    # The run's own at-rest prediction is that FRF (same model, other code path).
    np.testing.assert_allclose(result.at_rest[:, 0, cols], want, rtol=1e-5)


@pytest.fixture(scope="module")
def spinning_applied():
    return run_runup(short_runup(control="prescribed"))


def test_short_spinning_runup_matches_gyroscopic_model_within_1_db(spinning_applied):
    """With the rotor spinning, the order-1 leg forces follow the analytic platform on legs
    with the gyroscopic matrix (and MuJoCo's linearisation about the spinning state), not
    the at-rest FRF: at the top speed the two differ by far more than the tolerance."""
    r = spinning_applied
    cols = [r.output_names.index(n) for n in LEG]
    exact, lin, rest = (x[:, 0][:, cols] for x in (r.exact, r.linear, r.at_rest))
    assert np.max(np.abs(to_db(lin) - to_db(exact))) < LINEAR_VS_ANALYTIC_TOL_DB
    far = away_from_resonance(r)
    err = np.abs(to_db(r.track.amplitude[far, 0][:, cols]) - to_db(exact[far]))
    assert np.max(err) < RUNUP_VS_FRF_TOL_DB, np.max(err)
    gap = np.abs(to_db(exact[-1]) - to_db(rest[-1]))
    assert np.min(gap) > GYROSCOPIC_EFFECT_MIN_DB, gap


def test_applied_and_physical_imbalance_agree_on_the_isolator(spinning_applied):
    a = spinning_applied
    b = run_runup(short_runup(method="physical", control="prescribed"))
    cols = [a.output_names.index(n) for n in LEG + ["accel_wheel_x", "accel_wheel_z"]]
    A, B = a.track.amplitude[:, 0][:, cols], b.track.amplitude[:, 0][:, cols]
    np.testing.assert_allclose(a.track.speed, b.track.speed, rtol=1e-6)
    assert np.max(np.abs(to_db(A) - to_db(B))) < APPLIED_VS_PHYSICAL_DB
    assert np.max(np.abs(np.degrees(np.angle(A / B)))) < APPLIED_VS_PHYSICAL_DEG


# ------------------------------------------------------------------------------ pipeline


def test_write_runup(tmp_path, spinning_applied):
    summary = write_runup(tmp_path, spinning_applied)
    for name in [CSV_FILE, *PLOTS.values()]:
        assert (tmp_path / name).stat().st_size > 1000, name
    header = (tmp_path / CSV_FILE).read_text().splitlines()[0].split(",")
    assert header[:5] == ["time_s", "wheel_speed_rpm", "order", "frequency_hz", "near_resonance"]
    assert set(header) <= set(summary["units"])
    assert summary["units"]["leg_force_x_amp"] == "N"
    assert summary["method"] == "run_up"
    json.dumps(summary)  # JSON types only
    lines = (tmp_path / CSV_FILE).read_text().splitlines()
    assert len(lines) == 1 + len(spinning_applied.track.time_s)


def test_dynamic_phase_spread_equals_brute_force(tmp_path):
    """The worst case and spread over a common turn Delta of the dynamic imbalance (5-degree
    grid), by superposition, against the predictions recomputed from the loads at every
    delta + Delta with the same linearised spinning model, at every window, and the csv's
    band over Delta against the same brute force."""
    delta = 50.0
    result = run_runup(short_runup(control="prescribed", duration=2.0, dynamic_phase_deg=delta))
    sc = result.scenario
    np.testing.assert_allclose(result.dynamic_phases_rad, [np.radians(delta)])
    top = sc.analysis.run_up.profile.stop_rpm * RPM
    slin = spinning.spinning_linearization(
        compile_plant(runup_model(sc, balanced=True).generated), top)
    cols = [result.output_names.index(f"leg_force_{a}") for a in "xyz"]
    brute = np.zeros((len(PHASE_SHIFTS_DEG), len(result.track.speed)))
    for k, w in enumerate(result.track.speed):
        lin_k = slin.at(w)
        for i, shift in enumerate(PHASE_SHIFTS_DEG):
            L = load_phasors(result.disturbance, 1.0, w, result.phases_rad,
                             dynamic_phases=np.radians(delta + shift))
            brute[i, k] = np.linalg.norm(spinning.output_response(lin_k, w / (2 * np.pi), L)[cols])
    spread = over_dynamic_phase(result.linear[:, 0], result.linear_dynamic[:, 0], tuple(cols))
    np.testing.assert_allclose(spread.amplitude, brute, rtol=SUPERPOSITION_REL_TOL)
    summary = write_runup(tmp_path, result, plot=False)
    entry = summary["dynamic_phase_spread"]["resultants"]["leg_force@1"]
    i, k = np.unravel_index(np.argmax(brute), brute.shape)
    assert entry["worst_case"]["amplitude"] == pytest.approx(brute[i, k], rel=SUPERPOSITION_REL_TOL)
    assert entry["worst_case"]["rpm"] == pytest.approx(result.track.rpm[k])
    assert entry["worst_case"]["delta_change_deg"] == PHASE_SHIFTS_DEG[i]
    peak = brute.max(axis=1)
    assert entry["peak_db"] == pytest.approx(to_db([peak.min() / peak[0], peak.max() / peak[0]]),
                                             abs=1e-9)
    assert summary["disturbance"]["dynamic_phase_deg"] == pytest.approx([delta])
    table = np.genfromtxt(tmp_path / CSV_FILE, delimiter=",", names=True)
    np.testing.assert_allclose(table["leg_force_linear_max_over_dynamic_phase_amp"],
                               brute.max(axis=0), rtol=1e-8)
    np.testing.assert_allclose(table["leg_force_linear_min_over_dynamic_phase_amp"],
                               brute.min(axis=0), rtol=1e-8)


def test_shipped_runup_sweep_is_quasi_steady():
    crossings = sweep_crossings(load_scenario(SCENARIOS / "isolator_runup.yaml"))
    assert crossings, "the order-1 line crosses modes in 1000-8000 rpm"
    assert all(c.ratio >= QUASI_STEADY_MIN_RATIO for c in crossings), crossings


def test_fast_sweep_is_flagged():
    fast = isolator_scenario({}, duration_s=2.0)
    assert not all(c.quasi_steady for c in sweep_crossings(fast))


@pytest.mark.parametrize("overrides,message", [
    (["excitation.kind=unit_force"],
     "excitation.kind: 'unit_force' cannot drive a run-up; allowed: 'imbalance'"),
    (["analysis.timestep_s=5e-4"],
     ("analysis.timestep_s: order 1 at 8000 rpm is 133.333 Hz, which timestep_s = 0.0005 "
      "cannot resolve: allowed frequencies are <= 1/(20 * timestep_s) = 100 Hz; lower the "
      "timestep, the speed or the orders")),
    (["analysis.run_up.profile.duration_s=0.2"],
     ("analysis.run_up.profile.duration_s: 0.2 s leaves no 4-revolution order-tracking window "
      "after settling (0.5 s, analysis.settle): the wheel turns 0 revolutions after it; "
      "allowed: at least 6 (windows start every 2); lengthen duration_s or shorten "
      "analysis.settle")),
    (["analysis.run_up.profile={kind: stepped, steps: 50, duration_s: 1.0}"],
     ("analysis.settle: settling time 0.5 s is longer than a plateau's steady part (0.02 s); "
      "lengthen analysis.run_up.profile.duration_s, lower analysis.run_up.profile.steps or "
      "shorten analysis.settle.min_time_s")),
    (["analysis.run_up.profile={kind: stepped, steps: 4, duration_s: 2.0}",
      "analysis.settle={cycles: 0, min_time_s: 0.4}", "analysis.run_up.profile.start_rpm=10"],
     ("analysis.run_up.profile.duration_s: the plateau at 10 rpm turns the wheel 0.0167 "
      "revolutions after settling; allowed: at least 1; lengthen duration_s, lower "
      "analysis.run_up.profile.steps or shorten analysis.settle")),
    (["study={parameter: model.isolator.leg_damping, values: [50.0, 100.0]}"],
     ("study: a scenario's own study section is not supported with analysis.method 'run_up' "
      "(one run per scenario); allowed with 'sine_dwell', 'frequency_domain' or 'multisine'")),
])
@pytest.mark.parametrize("command", ["validate", "run", "generate"])
def test_runup_rejects_bad_scenarios(tmp_path, capsys, command, overrides, message):
    """What a run-up refuses, validate and generate refuse too: before any step, exit 2."""
    out = tmp_path / "out" / ("model.xml" if command == "generate" else "run")
    args = [command, str(SCENARIOS / "isolator_runup.yaml"),
            *[a for o in overrides for a in ("--set", o)]]
    args += {"validate": [], "run": ["--out", str(out), "--quiet"],
             "generate": ["--out", str(out)]}[command]
    assert main(args) == 2
    assert capsys.readouterr().err == f"satsim {command}: error: {message}\n"
    assert not (tmp_path / "out").exists()


def test_two_problems_two_lines(capsys):
    assert main(["validate", str(SCENARIOS / "isolator_runup.yaml"),
                 "--set", "excitation.kind=unit_force", "--set", "analysis.timestep_s=5e-4"]) == 2
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 2
    assert lines[0].startswith("satsim validate: error: excitation.kind: 'unit_force' ")
    assert lines[1].startswith("analysis.timestep_s: order 1 at 8000 rpm ")


def test_runup_needs_no_frequency_grid():
    """The FRF methods' frequencies_hz is not a run-up field; an FRF method needs it."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    assert "frequencies_hz" not in raw["analysis"]
    validate(raw)
    raw["analysis"]["method"] = "sine_dwell"
    raw["excitation"]["kind"] = "unit_force"
    with pytest.raises(ScenarioError) as err:
        validate(raw)
    assert err.value.problems == [
        "analysis.frequencies_hz: required field is missing for analysis.method 'sine_dwell'; "
        "allowed: a list of frequencies in Hz or a grid {spacing: linear|log, start_hz, "
        "stop_hz, count}"]


def test_physical_imbalance_needs_spin():
    with pytest.raises(ScenarioError, match=r"^excitation.imbalance.method: 'physical' "):
        run_runup(short_runup(method="physical"), spin=False)


@pytest.mark.parametrize("mount", ["isolator", "rigid"])
@pytest.mark.parametrize("method", ["applied", "physical"])
def test_runup_models_step_without_warnings(mount, method):
    """Every run-up model variant compiles and steps with its drives on, warning-free."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["excitation"]["imbalance"]["method"] = method
    m = mujoco.MjModel.from_xml_string(runup_model(validate(raw), mount=mount).generated.xml)
    d = mujoco.MjData(m)
    d.qvel[spinning.hinge_dof(m)] = 800.0
    d.ctrl[:] = 1.0
    mujoco.mj_step(m, d, 500)
    assert np.all(np.isfinite(d.qpos))
    warned = [mujoco.mjtWarning(i).name for i in range(len(d.warning)) if d.warning[i].number]
    assert not warned, warned
