"""Speed maps (issue 17): the steady response of every wheel and order over wheel speed,
against independent references.

- Order 1 against the time-domain run-up's order track of the same cube (4 cells, a linear
  sweep), outside the run-up's flagged sweep-transient windows, within 1 dB.
- Worst case, RSS and coherent sums against a direct sum over independent per-wheel FRFs:
  MuJoCo's model linearised at each speed on its own (every wheel's hinge at the speed,
  per-DOF differences) and the imbalance loads written out here (not satsim's load code).
- The combinations over the unknown static/dynamic relative phase against brute force.
- Per-wheel speed ranges, bad input, the run folder.
"""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import resultant, to_db
from satsim.analysis.speed_map import speed_map_table
from satsim.cli import main
from satsim.errors import ScenarioError
from satsim.modelgen import runup_model
from satsim.pipeline.runup import run_runup
from satsim.pipeline.speed_map import run_speed_map
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant

#: Issue acceptance: speed map vs run-up order track outside sweep transients.
MAP_VS_RUNUP_DB = 1.0
#: Same linear model, two solves (one factorisation per speed vs the reference's dense FRF).
DIRECT_RTOL = 1e-6
CELLS, TIMESTEP = 4, 5e-5
SENSORS = ("accel_top", "accel_side")
RPM = 2 * np.pi / 60


def cube(joint: str = "elastic", **speed_map) -> dict:
    raw = copy.deepcopy(load_raw(SCENARIOS / f"cube_{joint}_speedmap.yaml"))
    raw["model"]["cube"]["cells"] = CELLS
    raw["analysis"]["timestep_s"] = TIMESTEP
    raw["analysis"]["speed_map"].update(speed_map)
    raw["outputs"]["plot"] = False
    return raw


def runup_of(raw: dict) -> dict:
    """The same cube as a run-up: a linear sweep 1000 -> 6000 rpm in 3 s."""
    r = copy.deepcopy(raw)
    r["analysis"]["method"] = "run_up"
    r["analysis"]["settle"] = {"initial_state": "linear_steady_state", "cycles": 0.0,
                               "min_time_s": 0.2}
    r["analysis"]["run_up"] = {"profile": {"kind": "linear", "start_rpm": 1000.0,
                                           "stop_rpm": 6000.0, "duration_s": 3.0,
                                           "control": "prescribed"},
                               "orders": [1.0], "motor_reaction": "inertial"}
    return r


def test_order1_matches_the_runup_order_track():
    """Without the payload: its lightly damped mount modes (24-148 Hz) put every window of
    this short sweep in a sweep transient (the run-up flags them all). The Kirchhoff option, whose
    sparser modes leave this sweep its steady windows (the speed map's check, not the plate's)."""
    raw = cube()
    raw["model"].pop("payload")
    raw["model"]["cube"]["shear"] = "kirchhoff"
    runup = run_runup(validate(runup_of(raw)))
    steady = ~runup.sweep_transient[:, 0]
    assert steady.sum() >= 15, "enough windows outside sweep transients to compare"
    speeds = np.repeat(runup.track.rpm[:, None], 6, axis=1)
    smap = run_speed_map(validate(raw), speeds_rpm=speeds)
    names = runup.output_names
    for sensor in SENSORS:
        cols = [names.index(f"{sensor}_{a}") for a in "xyz"]
        track = resultant(runup.track.amplitude[:, 0], cols)
        mapped = smap.tables[sensor].order_coherent[:, 0]
        err = np.abs(to_db(mapped) - to_db(track))[steady]
        worst_rpm = runup.track.rpm[steady][err.argmax()]
        assert err.max() < MAP_VS_RUNUP_DB, (sensor, err.max(), worst_rpm)


def independent_wheel_frfs(scenario, rpm: float) -> np.ndarray:
    """(n_outputs x 6 n_wheels) FRF of every wheel's load channels at order 1, MuJoCo's model
    linearised (per DOF) with every hinge at ``rpm`` and its speed servo at that speed."""
    plant = compile_plant(runup_model(scenario, balanced=True).generated)
    m = plant.model
    w = rpm * RPM
    qvel, ctrl = np.zeros(m.nv), np.zeros(m.nu)
    for i in range(m.njnt):
        name = m.joint(i).name
        if name.endswith("wheel_spin"):
            qvel[m.jnt_dofadr[i]] = w
            ctrl[m.actuator(name.removesuffix("wheel_spin") + "wheel_servo_speed").id] = w
    lin = linear.linearize(plant, qvel=qvel, ctrl=ctrl, coloured=False)
    return linear.frf_all(lin, np.array([w / (2 * np.pi)]))[0], plant.output_names


def test_combinations_equal_a_direct_sum_over_wheel_frfs():
    """Static imbalance U_s: force phasor U_s W^2 (i, 1) along (e1, e2); dynamic U_d: torque
    U_d W^2 (-1, i) (cos x = Im(i e^{ix}), sin x = Im(e^{ix})), turned by the wheel's
    dynamic_phase_deg delta_w: times e^{i delta_w}; wheel w turned by its angle theta_w:
    times e^{i theta_w}."""
    raw = cube(start_rpm=2500.0, stop_rpm=5500.0, count=3)
    raw["analysis"]["speed_map"]["refine_peaks"] = 0  # the grid's points only
    delta_deg = [0.0, 30.0, 95.0, 180.0, -120.0, 300.0]  # each wheel's dynamic imbalance turned
    raw["excitation"]["imbalance"]["dynamic_phase_deg"] = delta_deg
    scenario = validate(raw)
    smap = run_speed_map(scenario)
    us = scenario.excitation.imbalance.static
    ud = scenario.excitation.imbalance.dynamic
    theta = smap.phases_rad
    for k, rpm in enumerate(smap.speeds_rpm[:, 0]):
        H, names = independent_wheel_frfs(scenario, rpm)
        w2 = (rpm * RPM) ** 2
        static = np.array([1j * us, us, 0, 0, 0, 0]) * w2
        dynamic = np.array([0, 0, 0, -ud, 1j * ud, 0]) * w2
        for sensor in SENSORS:
            cols = [names.index(f"{sensor}_{a}") for a in "xyz"]
            per_wheel = [H[cols, 6 * i:6 * i + 6]
                         @ ((static + np.exp(1j * np.radians(d)) * dynamic) * np.exp(1j * th))
                         for i, (th, d) in enumerate(zip(theta, delta_deg))]
            amps = np.array([np.linalg.norm(r) for r in per_wheel])
            tb = smap.tables[sensor]
            np.testing.assert_allclose(tb.worst[k], amps.sum(), rtol=DIRECT_RTOL)
            np.testing.assert_allclose(tb.rss[k], np.sqrt(np.sum(amps**2)), rtol=DIRECT_RTOL)
            np.testing.assert_allclose(tb.order_coherent[k, 0],
                                       np.linalg.norm(sum(per_wheel)), rtol=DIRECT_RTOL)
            # every wheel at its worst relative phase: brute force over a 0.1 deg grid
            worst = sum(max(np.linalg.norm(H[cols, 6 * i:6 * i + 6]
                                           @ ((static + np.exp(1j * d) * dynamic)
                                              * np.exp(1j * th)))
                            for d in np.radians(np.arange(0, 360, 0.1)))
                        for i, th in enumerate(theta))
            np.testing.assert_allclose(tb.worst_any_phase[k], worst, rtol=1e-5)


def test_phase_combinations_against_brute_force():
    """speed_map_table on random responses: every closed form against a fine grid."""
    rng = np.random.default_rng(3)
    shape = (4, 5, 2, 3)  # speeds, wheels, orders, components
    F = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    D = rng.standard_normal(shape) + 1j * rng.standard_normal(shape)
    D[:, :, 1] = 0  # order 2: no dynamic imbalance
    delta = rng.uniform(0, 2 * np.pi, 5)
    tb = speed_map_table(F, D, delta, coherent=True)
    grid = np.radians(np.arange(0, 360, 0.05))
    r = F + np.exp(1j * delta)[None, :, None, None] * D
    amp = np.linalg.norm(r, axis=-1)
    np.testing.assert_allclose(tb.worst, amp.sum(axis=(1, 2)))
    np.testing.assert_allclose(tb.rss, np.sqrt((amp**2).sum(axis=(1, 2))))
    np.testing.assert_allclose(tb.order_rss, np.sqrt((amp**2).sum(axis=1)))
    np.testing.assert_allclose(tb.order_coherent, np.linalg.norm(r.sum(axis=1), axis=-1))
    each = np.max([np.linalg.norm(F + np.exp(1j * g) * D, axis=-1) for g in grid], axis=0)
    np.testing.assert_allclose(tb.worst_any_phase, each.sum(axis=(1, 2)), rtol=1e-6)
    shifted = np.array([np.sqrt((np.linalg.norm(
        F + np.exp(1j * (delta + s))[None, :, None, None] * D, axis=-1) ** 2).sum(axis=(1, 2)))
        for s in grid])
    np.testing.assert_allclose(tb.rss_phase_min, shifted.min(axis=0), rtol=1e-6)
    np.testing.assert_allclose(tb.rss_phase_max, shifted.max(axis=0), rtol=1e-6)
    # closed form of the extremes over a common phase shift s: RSS^2 = A + 2 Re(e^{i s} B),
    # A = sum |F|^2 + |D|^2, B = sum conj(F) e^{i delta} D, so max^2 + min^2 = 2 A and
    # max^2 - min^2 = 4 |B| (per speed)
    ed = np.exp(1j * delta)[None, :, None, None] * D
    A = (np.abs(F) ** 2 + np.abs(D) ** 2).sum(axis=(1, 2, 3))
    B = (np.conj(F) * ed).sum(axis=(1, 2, 3))
    np.testing.assert_allclose(tb.rss_phase_max**2 + tb.rss_phase_min**2, 2 * A, rtol=1e-9)
    np.testing.assert_allclose(tb.rss_phase_max**2 - tb.rss_phase_min**2, 4 * np.abs(B),
                               rtol=1e-9)


def test_per_wheel_ranges():
    """Wheels 0-2 and 3-5 on two ranges: two speed groups, each point against the direct
    per-wheel reference with every hinge at its own speed."""
    ranges = [[2000.0, 3000.0]] * 3 + [[4000.0, 6000.0]] * 3
    raw = cube(count=2, wheel_ranges_rpm=ranges)
    scenario = validate(raw)
    smap = run_speed_map(scenario)
    assert not smap.common_schedule and smap.tables["accel_top"].order_coherent is None
    np.testing.assert_allclose(smap.speeds_rpm[:, [0, 3]], [[2000, 4000], [3000, 6000]])
    plant = compile_plant(runup_model(scenario, balanced=True).generated)
    m = plant.model
    imb = scenario.excitation.imbalance
    for k in range(2):
        qvel, ctrl = np.zeros(m.nv), np.zeros(m.nu)
        for u in range(6):
            w = smap.speeds_rpm[k, u] * RPM
            qvel[m.jnt_dofadr[m.joint(f"w{u}_wheel_spin").id]] = w
            ctrl[m.actuator(f"w{u}_wheel_servo_speed").id] = w
        lin = linear.linearize(plant, qvel=qvel, ctrl=ctrl, coloured=False)
        amps = []
        for u in range(6):
            w = smap.speeds_rpm[k, u] * RPM
            H = linear.frf_all(lin, np.array([w / (2 * np.pi)]))[0]
            load = np.array([1j * imb.static, imb.static, 0, -imb.dynamic,
                             1j * imb.dynamic, 0]) * w**2 * np.exp(1j * smap.phases_rad[u])
            cols = [plant.output_names.index(f"accel_top_{a}") for a in "xyz"]
            amps.append(np.linalg.norm(H[cols, 6 * u:6 * u + 6] @ load))
        np.testing.assert_allclose(smap.tables["accel_top"].worst[k], sum(amps), rtol=1e-5)


def test_linearisation_is_affine_in_speed():
    smap = run_speed_map(validate(cube(count=2)))
    assert smap.linearity_error < 1e-6


@pytest.mark.parametrize("change, message", [
    ({"analysis.speed_map.wheel_ranges_rpm": [[1000, 2000]]},
     r"^analysis.speed_map.wheel_ranges_rpm: 1 range\(s\) given for the 6 wheel\(s\)"),
    ({"excitation.kind": "unit_force"},
     r"^excitation.kind: 'unit_force' cannot drive a speed map; allowed: 'imbalance'"),
    ({"analysis.speed_map.count": 1}, r"^analysis.speed_map.count: 1 is out of range"),
    ({"model.wheels": []}, r"^model.wheels: a speed map needs at least one wheel unit"),
    ({"excitation.imbalance.static": 0.0, "excitation.imbalance.dynamic": 0.0},
     r"^excitation.imbalance: static, dynamic and every harmonic are zero"),
])
def test_bad_input_names_the_field(change, message):
    raw = cube()
    for path, value in change.items():
        node = raw
        *head, last = path.split(".")
        for key in head:
            node = node[key]
        node[last] = value
    with pytest.raises(ScenarioError, match=message):
        validate(raw)


def test_rigid_mount_is_refused():
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["method"] = "speed_map"
    raw["model"]["mount"] = "rigid"
    with pytest.raises(ScenarioError, match=r"model.mount: 'rigid' has nothing to map"):
        validate(raw)


def test_isolator_speed_map_runs():
    """One wheel on its isolator on rigid ground: the leg forces' map is finite and its
    order-1 coherent sum is the one wheel's response."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["method"] = "speed_map"
    raw["analysis"]["speed_map"] = {"start_rpm": 1000.0, "stop_rpm": 8000.0, "count": 20}
    smap = run_speed_map(validate(raw))
    for tb in smap.tables.values():
        assert np.all(np.isfinite(tb.worst)) and np.all(tb.worst > 0)
        np.testing.assert_allclose(tb.order_coherent[:, 0], tb.worst, rtol=1e-12)


def test_run_folder(tmp_path):
    out = tmp_path / "run"
    path = tmp_path / "map.yaml"
    import yaml

    raw = cube(count=5)
    raw["outputs"]["plot"] = True
    path.write_text(yaml.safe_dump(raw))
    assert main(["run", str(path), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    header = (out / "speed_map.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "wheel_speed_rpm"
    assert {"accel_top_worst_amp", "accel_top_rss_amp", "accel_side_order1_rss_amp",
            "accel_side_order1_coherent_amp", "accel_top_rss_phase_max_amp"} <= set(header)
    assert set(header) <= set(summary["units"])
    assert summary["units"]["accel_top_worst_amp"] == "m/s^2"
    q = summary["quantities"]["accel_top"]
    # the summary's peaks are the table's: the largest value of each column, at its speed
    import csv

    rows = list(csv.DictReader((out / "speed_map.csv").open()))
    for quantity, column in (("worst", "accel_top_worst_amp"), ("rss", "accel_top_rss_amp")):
        values = np.array([float(r[column]) for r in rows])
        k = int(np.argmax(values))
        assert q[quantity]["value"] == pytest.approx(values[k], rel=1e-9)
        assert q[quantity]["rpm"] == pytest.approx(float(rows[k]["wheel_speed_rpm"]), rel=1e-9)
    for name in summary["files"]["plots"]:
        assert (out / name).stat().st_size > 1000
    assert (out / "model.xml").exists()


def test_bad_input_writes_nothing(tmp_path, capsys):
    out = tmp_path / "run"
    code = main(["run", str(SCENARIOS / "cube_elastic_speedmap.yaml"), "--out", str(out),
                 "--quiet", "--set", "analysis.speed_map.wheel_ranges_rpm=[[1000, 2000]]"])
    assert code == 2
    assert not out.exists()
    assert "analysis.speed_map.wheel_ranges_rpm" in capsys.readouterr().err


def test_a_harmonic_order_against_the_direct_reference():
    """One wheel on its isolator with a radial-force harmonic at h = 2.3: the map's order
    2.3 against the FRF at 2.3 Omega of the model linearised (per DOF) at Omega, times the
    harmonic's phasor C Omega^2 (i, 1) e^{i p} (its phase p drawn from the seed)."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["method"] = "speed_map"
    raw["analysis"]["speed_map"] = {"start_rpm": 2000.0, "stop_rpm": 6000.0, "count": 3}
    raw["excitation"]["imbalance"]["harmonics"] = [{"harmonic": 2.3, "radial_force": 2e-7}]
    scenario = validate(raw)
    smap = run_speed_map(scenario)
    assert smap.orders == (1.0, 2.3)
    p = smap.disturbance.phases[0, 0]
    plant = compile_plant(runup_model(scenario, balanced=True).generated)
    m = plant.model
    for k, rpm in enumerate(smap.speeds_rpm[:, 0]):
        w = rpm * RPM
        qvel, ctrl = np.zeros(m.nv), np.zeros(m.nu)
        qvel[m.jnt_dofadr[m.joint("wheel_spin").id]] = w
        ctrl[m.actuator("wheel_servo_speed").id] = w
        lin = linear.linearize(plant, qvel=qvel, ctrl=ctrl, coloured=False)
        H = linear.frf_all(lin, np.array([2.3 * w / (2 * np.pi)]))[0]
        y = H[:, :6] @ (np.array([1j, 1, 0, 0, 0, 0]) * 2e-7 * w**2 * np.exp(1j * p))
        for q, cols in ((r.name, [plant.output_names.index(c) for c in r.components])
                        for r in smap.generated.report_list()):
            np.testing.assert_allclose(smap.tables[q].order_rss[k, 1], np.linalg.norm(y[cols]),
                                       rtol=DIRECT_RTOL, atol=1e-12 * np.abs(y).max())
