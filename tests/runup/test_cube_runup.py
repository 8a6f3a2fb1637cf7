"""Run-up of all six wheels of the cube: order-1 plate-centre accelerations against an
independent linear prediction (sum over wheels of each wheel's load-channel FRF times its
rotating imbalance loads, with its phase), the wheels' phases matter, the elastic bottom
lowers the response, applied vs physical imbalance, run folder files, bad input.

Coarse cube (4 cells, Euler 5e-5 s, within the explicit limit there) so the whole file stays
fast; the Kirchhoff option (``shear: kirchhoff``), whose sparse modes leave this short sweep
windows away from resonance (these check the run-up, not the plate model: the default cube
with the core's shear is checked against its reference in tests/validation/test_cube_shear.py;
one test here runs it, on nine plateaus).
"""

from __future__ import annotations

import copy
import json

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import resultant, to_db
from satsim.analysis.imbalance_phase import PHASE_SHIFTS_DEG, over_dynamic_phase, shifted
from satsim.analysis.runup import resultant_groups
from satsim.cli import main
from satsim.errors import ScenarioError
from satsim.excitation.imbalance import WHEEL_PHASE_STREAM, wheel_phases
from satsim.modelgen import runup_model
from satsim.outputs.runup.files import CSV_FILE, PLOTS, phase_spread_summary, write_runup
from satsim.pipeline.runup import run_runup
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant

#: Issue acceptance: order-1 run-up response vs the linear prediction, away from resonance.
RUNUP_VS_LINEAR_TOL_DB = 1.0
#: Components smaller than this fraction of their sensor's resultant are not held to the dB
#: tolerance (a near-zero component's dB error says nothing).
COMPONENT_MIN_FRACTION = 0.1
#: The phases must matter for the phase check to prove anything: equal and seeded phases
#: give responses this far apart somewhere (measured: see docs/runup.md).
PHASE_EFFECT_MIN_DB = 3.0
#: Applied vs physical imbalance on the cube: same run, two load paths.
APPLIED_VS_PHYSICAL_DB = 0.05
APPLIED_VS_PHYSICAL_DEG = 0.5

#: The run's linear prediction (blended spinning linearisation) vs the independent one
#: (measured 1e-7: see docs/runup.md).
OWN_VS_INDEPENDENT_REL = 1e-4
#: A different dynamic-imbalance phase on every wheel (deg), for the checks at delta != 0.
DYNAMIC_PHASES_DEG = [0.0, 75.0, -140.0, 200.0, 310.0, -30.0]

CELLS, TIMESTEP = 4, 5e-5
SENSORS = ("accel_top", "accel_side")
STEPPED = {"kind": "stepped", "start_rpm": 1500.0, "stop_rpm": 6000.0, "steps": 4,
           "duration_s": 2.4, "control": "prescribed"}
SWEEP = {"kind": "linear", "start_rpm": 1000.0, "stop_rpm": 6000.0, "duration_s": 3.0,
         "control": "prescribed"}


def coarse(joint: str, profile: dict, *, phases=None, method="applied", settle_s=0.25,
           dynamic_phases=None, shear="kirchhoff"):
    raw = copy.deepcopy(load_raw(SCENARIOS / f"cube_{joint}_runup.yaml"))
    raw["model"]["cube"]["cells"] = CELLS
    raw["model"]["cube"]["shear"] = shear
    a = raw["analysis"]
    a["timestep_s"] = TIMESTEP
    a["settle"] = {"initial_state": "linear_steady_state", "cycles": 0.0, "min_time_s": settle_s}
    a["run_up"]["profile"] = dict(profile)
    imb = raw["excitation"]["imbalance"]
    imb["method"] = method
    if phases is not None:
        imb["phases_deg"] = list(phases)
    if dynamic_phases is not None:
        imb["dynamic_phase_deg"] = list(dynamic_phases)
    return validate(raw)


def independent_frfs(scenario, speeds: np.ndarray) -> list[np.ndarray]:
    """Per speed, (n_outputs x 6 n_wheels) H: the FRF of every wheel's six load channels
    (force e1, e2, a; torque e1, e2, a at its mass centre) at the order-1 frequency, of
    MuJoCo's model linearised with every wheel spinning at the speed (servos at their
    operating point)."""
    model = runup_model(scenario, balanced=True)
    plant = compile_plant(model.generated)
    m = plant.model
    out = []
    for w in speeds:
        qvel, ctrl = np.zeros(m.nv), np.zeros(m.nu)
        for wheel in model.wheels:
            qvel[m.jnt_dofadr[m.joint(wheel.names.hinge).id]] = w
            ctrl[m.actuator(wheel.names.servo_speed).id] = w  # angle reference 0 = qpos0
        lin = linear.linearize(plant, qvel=qvel, ctrl=ctrl)
        out.append(linear.frf_all(lin, np.array([w / (2 * np.pi)]))[0])
    return out


def independent_loads(scenario, w: float, phases_rad: np.ndarray, deltas_rad) -> np.ndarray:
    """(6 n_wheels,) order-1 load phasors, y = Im(A e^{i phi}): force U_s Omega^2 (cos, sin)
    (phi + theta_w) and torque U_d Omega^2 (-sin, cos)(phi + theta_w + delta_w) along
    (e1, e2), i.e. U_s Omega^2 (i, 1) e^{i theta_w} and U_d Omega^2 (-1, i)
    e^{i (theta_w + delta_w)} (cos x = Im(i e^{ix}), sin x = Im(e^{ix}))."""
    us, ud = scenario.excitation.imbalance.static, scenario.excitation.imbalance.dynamic
    deltas = np.broadcast_to(np.asarray(deltas_rad, dtype=float), np.shape(phases_rad))
    return np.concatenate([np.array([1j * us, us, 0.0, -ud * np.exp(1j * d),
                                     1j * ud * np.exp(1j * d), 0.0]) * w**2 * np.exp(1j * th)
                           for th, d in zip(phases_rad, deltas)])


def independent_order1(scenario, speeds: np.ndarray, phases_rad: np.ndarray,
                       deltas_rad=0.0) -> np.ndarray:
    """(n_speeds x n_outputs) complex order-1 amplitudes: sum_w H_w(f) F_w
    (independent_frfs times independent_loads)."""
    return np.array([H @ independent_loads(scenario, w, phases_rad, deltas_rad)
                     for H, w in zip(independent_frfs(scenario, speeds), speeds)])


def groups(result):
    """Each sensor's x, y, z output columns, found by name (the run's resultant grouping,
    analysis.runup.resultant_groups, must agree)."""
    g = {s: tuple(result.output_names.index(f"{s}_{a}") for a in "xyz") for s in SENSORS}
    assert {s: resultant_groups(result.generated.report_list(), result.output_names)[s]
            for s in SENSORS} == g
    return g


def compare(result, want: np.ndarray) -> dict[str, float]:
    """Largest |dB(measured) - dB(want)| per sensor over windows away from resonance: the
    resultant and every component that carries COMPONENT_MIN_FRACTION of it."""
    far = ~result.near_resonance[:, 0]
    got = result.track.amplitude[:, 0]
    errs = {}
    for sensor, cols in groups(result).items():
        res_w = resultant(want, cols)
        e = [np.abs(to_db(resultant(got, cols)) - to_db(res_w))[far]]
        for c in cols:
            big = far & (np.abs(want[:, c]) >= COMPONENT_MIN_FRACTION * res_w)
            e.append(np.abs(to_db(got[big, c]) - to_db(want[big, c])))
        errs[sensor] = float(np.max(np.concatenate(e)))
    return errs


@pytest.fixture(scope="module")
def stepped():
    """Rigid bottom, stepped 1500/3000/4500/6000 rpm: seeded phases and all six equal."""
    seeded = run_runup(coarse("rigid", STEPPED))
    equal = run_runup(coarse("rigid", STEPPED, phases=[0.0] * 6))
    return seeded, equal


def test_default_phases_are_seeded_and_wheel_zero_is_the_reference(stepped):
    seeded, equal = stepped
    rng = np.random.default_rng([0, WHEEL_PHASE_STREAM])
    np.testing.assert_allclose(seeded.phases_rad[1:], rng.uniform(0, 2 * np.pi, 5))
    assert seeded.phases_rad[0] == 0.0
    np.testing.assert_array_equal(equal.phases_rad, np.zeros(6))
    assert len(set(np.round(seeded.phases_rad, 6))) == 6


#: Nine plateaus for the cube with the core's shear (its denser modes leave two of them away
#: from resonance on the coarse cube).
SHEAR_STEPPED = {"kind": "stepped", "start_rpm": 1200.0, "stop_rpm": 6000.0, "steps": 9,
                 "duration_s": 4.5, "control": "prescribed"}


def test_shear_cube_order1_matches_sum_of_wheel_frfs_times_loads():
    """The default cube (the core's shear): order 1 at the plate centres on the plateaus away
    from resonance vs the independent prediction, within 1 dB (measured 0.74 top, 0.27 side;
    the run's own spinning linearisation: within 0.19 dB)."""
    result = run_runup(coarse("rigid", SHEAR_STEPPED, shear="first_order"))
    assert (~result.near_resonance[:, 0]).sum() >= 2, result.near_resonance
    want = independent_order1(result.scenario, result.track.speed, result.phases_rad)
    errs = compare(result, want)
    assert max(errs.values()) < RUNUP_VS_LINEAR_TOL_DB, errs


@pytest.mark.parametrize("case", ["seeded", "equal"])
def test_order1_matches_sum_of_wheel_frfs_times_loads(stepped, case):
    """Order 1 at the top and side plate centres on every plateau away from resonance vs the
    independent prediction, within 1 dB."""
    result = stepped[0] if case == "seeded" else stepped[1]
    # 2 of the 4 plateaus (25 and 75 Hz) sit near modes of the coarse cube: 2 remain
    assert (~result.near_resonance[:, 0]).sum() >= 2, result.near_resonance
    want = independent_order1(result.scenario, result.track.speed, result.phases_rad)
    errs = compare(result, want)
    assert max(errs.values()) < RUNUP_VS_LINEAR_TOL_DB, errs
    # The run's own prediction (spinning linearisation, blended) is the same linear model.
    np.testing.assert_allclose(result.linear[:, 0], want, rtol=OWN_VS_INDEPENDENT_REL,
                               atol=1e-6 * np.abs(want).max())


def test_phases_matter_and_the_prediction_follows(stepped):
    """Equal vs seeded phases: the order-1 components at the plate centres change by several
    dB, and the prediction changes by the same amount (within the tolerance)."""
    seeded, equal = stepped
    far = ~(seeded.near_resonance[:, 0] | equal.near_resonance[:, 0])
    gap_meas, gap_pred = [], []
    for cols in groups(seeded).values():
        for c in cols:
            big = far & (np.abs(seeded.linear[:, 0, c]) >= COMPONENT_MIN_FRACTION
                         * resultant(seeded.linear[:, 0], cols))
            big &= np.abs(equal.linear[:, 0, c]) >= COMPONENT_MIN_FRACTION * resultant(
                equal.linear[:, 0], cols)
            gap_meas.append(to_db(seeded.track.amplitude[big, 0, c])
                            - to_db(equal.track.amplitude[big, 0, c]))
            gap_pred.append(to_db(seeded.linear[big, 0, c]) - to_db(equal.linear[big, 0, c]))
    gap_meas, gap_pred = np.concatenate(gap_meas), np.concatenate(gap_pred)
    assert np.max(np.abs(gap_meas)) > PHASE_EFFECT_MIN_DB, gap_meas
    assert np.max(np.abs(gap_meas - gap_pred)) < RUNUP_VS_LINEAR_TOL_DB, (gap_meas, gap_pred)


def test_spread_over_dynamic_phase_equals_brute_force(stepped):
    """Superposition (linear + (e^{i Delta} - 1) linear_dynamic, analysis.imbalance_phase)
    against the independent prediction recomputed with every wheel's dynamic imbalance
    turned by Delta, on the 5-degree grid, at the four plateau speeds: the amplitude of the
    resultants at every Delta, their largest over Delta (where and how large) and the
    summary's worst case and spread."""
    result = stepped[0]
    speeds = result.track.speed
    frfs = independent_frfs(result.scenario, speeds)
    summary = phase_spread_summary(result)
    for base, cols in groups(result).items():
        spread = over_dynamic_phase(result.linear[:, 0], result.linear_dynamic[:, 0], cols)
        brute = np.array([[resultant(H @ independent_loads(result.scenario, w,
                                                           result.phases_rad, np.radians(d)),
                                     cols) for H, w in zip(frfs, speeds)]
                          for d in PHASE_SHIFTS_DEG])  # (n_shift x n_speeds)
        np.testing.assert_allclose(spread.amplitude, brute, rtol=OWN_VS_INDEPENDENT_REL)
        entry = summary[f"{base}@1"]
        k = int(np.argmax(brute.max(axis=0)))
        assert entry["worst_case"]["amplitude"] == pytest.approx(brute.max(),
                                                                 rel=OWN_VS_INDEPENDENT_REL)
        assert entry["worst_case"]["rpm"] == pytest.approx(result.track.rpm[k])
        peak = brute.max(axis=1)
        lo, hi = entry["peak_db"]
        assert lo == pytest.approx(20 * np.log10(peak.min() / peak[0]), abs=1e-3)
        assert hi == pytest.approx(20 * np.log10(peak.max() / peak[0]), abs=1e-3)


@pytest.fixture(scope="module")
def sweeps():
    return {joint: run_runup(coarse(joint, SWEEP, settle_s=0.2)) for joint in ("rigid", "elastic")}


def test_elastic_bottom_lowers_mean_order1_response(sweeps, tmp_path):
    """Mean over speed of the order-1 resultant at the top and side plate centres: elastic
    below rigid, in the time domain and in the linear prediction (the FRF means of README:
    -71 % top, -44 % side at 1-100 Hz)."""
    means = {}
    for joint, result in sweeps.items():
        (tmp_path / joint).mkdir()
        summary = write_runup(tmp_path / joint, result, plot=False)
        means[joint] = summary["order_resultants"]
    for sensor in SENSORS:
        key = f"{sensor}@1"
        rigid, elastic = means["rigid"][key], means["elastic"][key]
        assert elastic["mean_over_speed"] < rigid["mean_over_speed"], (key, rigid, elastic)
        assert elastic["mean_over_speed_linear"] < rigid["mean_over_speed_linear"]


def test_cube_run_folder_files(sweeps, tmp_path):
    result = sweeps["elastic"]
    summary = write_runup(tmp_path, result)
    for name in [CSV_FILE, *PLOTS.values()]:
        assert (tmp_path / name).stat().st_size > 1000, name
    header = (tmp_path / CSV_FILE).read_text().splitlines()[0].split(",")
    assert {"accel_top_x_amp", "accel_side_z_linear_amp", "accel_top_amp",
            "accel_side_amp"} <= set(header)
    assert set(header) <= set(summary["units"])
    assert summary["units"]["accel_top_x_amp"] == "m/s^2"
    assert len(summary["disturbance"]["wheel_phases_deg"]) == 6
    assert summary["run_up"]["wheels"] == "6"
    assert summary["run_up"]["campbell"].startswith("at rest")
    assert summary["run_up"]["motor_reaction"] == "inertial"
    assert summary["quasi_steady"]["crossings"], "order 1 crosses plate and wheel-unit modes"
    json.dumps(summary)


def test_applied_and_physical_imbalance_agree_on_the_cube():
    """Seeded wheel angles and a different dynamic-imbalance phase on every wheel
    (DYNAMIC_PHASES_DEG): the applied loads and the physical rotors' products of inertia
    agree."""
    # Settling 0.3 s: after 0.15 s the two runs' start transients still differed by 0.5 % of
    # the resultant (0.06 dB on a component 16 dB below it); after 0.3 s by 0.3 %.
    plateau = {"kind": "stepped", "start_rpm": 4000.0, "stop_rpm": 4000.0, "steps": 1,
               "duration_s": 0.55, "control": "prescribed"}
    a = run_runup(coarse("rigid", plateau, settle_s=0.3, dynamic_phases=DYNAMIC_PHASES_DEG))
    b = run_runup(coarse("rigid", plateau, settle_s=0.3, method="physical",
                         dynamic_phases=DYNAMIC_PHASES_DEG))
    np.testing.assert_allclose(np.degrees(b.dynamic_phases_rad), DYNAMIC_PHASES_DEG)
    A, B = a.track.amplitude[:, 0], b.track.amplitude[:, 0]
    # resultants, and components carrying COMPONENT_MIN_FRACTION of them (a component 35 dB
    # below its resultant differs by 0.06 dB: it says nothing)
    for cols in groups(a).values():
        res_a, res_b = resultant(A, cols), resultant(B, cols)
        assert np.max(np.abs(to_db(res_a) - to_db(res_b))) < APPLIED_VS_PHYSICAL_DB
        big = [c for c in cols if np.all(np.abs(A[:, c]) >= COMPONENT_MIN_FRACTION * res_a)]
        assert big
        assert np.max(np.abs(to_db(A[:, big]) - to_db(B[:, big]))) < APPLIED_VS_PHYSICAL_DB
        assert np.max(np.abs(np.degrees(np.angle(A[:, big] / B[:, big])))) < APPLIED_VS_PHYSICAL_DEG
    # the run's prediction at the per-wheel deltas, and turned by a further Delta
    # (superposition), against the independent prediction at those deltas
    H = independent_frfs(a.scenario, a.track.speed[:1])[0]
    w = a.track.speed[0]
    for shift in (0.0, 95.0, 230.0):
        want = H @ independent_loads(a.scenario, w, a.phases_rad,
                                     np.radians(np.add(DYNAMIC_PHASES_DEG, shift)))
        got = shifted(a.linear[0, 0], a.linear_dynamic[0, 0], [shift])[0]
        np.testing.assert_allclose(got, want, rtol=OWN_VS_INDEPENDENT_REL,
                                   atol=1e-6 * np.abs(want).max())


@pytest.mark.parametrize("method", ["applied", "physical"])
def test_cube_runup_model_steps_without_warnings(method):
    scenario = coarse("elastic", SWEEP, method=method)
    m = mujoco.MjModel.from_xml_string(runup_model(scenario).generated.xml)
    d = mujoco.MjData(m)
    for i in range(m.njnt):
        if m.joint(i).name.endswith("wheel_spin"):
            d.qvel[m.jnt_dofadr[i]] = 600.0
    d.ctrl[:] = 1.0
    mujoco.mj_step(m, d, 200)
    assert np.all(np.isfinite(d.qpos))
    warned = [mujoco.mjtWarning(i).name for i in range(len(d.warning)) if d.warning[i].number]
    assert not warned, warned


def test_structure_reaction_on_the_free_cube_is_refused():
    """By the schema (``satsim validate`` already), before any model is built."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "cube_elastic_runup.yaml"))
    raw["analysis"]["run_up"]["motor_reaction"] = "structure"
    with pytest.raises(ScenarioError, match=r"^analysis.run_up.motor_reaction: 'structure' lets "
                       r"the wheels' spin-up torque turn the free-floating cube \(net wheel "
                       r"momentum 153 N m s at 8000 rpm\).*allowed for model.kind 'cube': "
                       r"'inertial'"):
        validate(raw)


@pytest.mark.parametrize("field,allowed", [
    ("phases_deg", "a list of 6 angle(s) in degrees, one per wheel in model order"),
    ("dynamic_phase_deg", "one angle in degrees for every wheel, or a list of 6, one per "
     "wheel in model order")])
def test_phases_of_the_wrong_length_are_refused(tmp_path, capsys, field, allowed):
    out = tmp_path / "run"
    code = main(["run", str(SCENARIOS / "cube_rigid_runup.yaml"), "--out", str(out), "--quiet",
                 "--set", f"excitation.imbalance.{field}=[0, 90]"])
    assert code == 2
    assert not out.exists() and not list(tmp_path.iterdir())
    assert capsys.readouterr().err.strip() == (
        f"satsim run: error: excitation.imbalance.{field}: 2 angle(s) given for the 6 "
        f"wheel(s) of model.kind 'cube'; allowed: {allowed}")


def test_explicit_phases_are_used():
    sc = coarse("rigid", STEPPED, phases=[0, 60, 120, 180, 240, 300])
    np.testing.assert_allclose(np.degrees(wheel_phases(sc)), [0, 60, 120, 180, 240, 300])
