"""Logs of run-ups (``analysis.method: run_up``): log.mcap and recording.rrd of shortened
isolator run-ups, read back with each format's own reader and compared with the simulated
state (the run's own arrays and a plain ``mj_step`` re-simulation)."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest
import yaml
from conftest import SCENARIOS
from test_logs import read_mcap, read_rrd, temporal

from satsim.cli import main
from satsim.excitation.schedule import speed_schedule
from satsim.outputs import logs, replay
from satsim.outputs.logs.runup import write_runup_logs
from satsim.pipeline.runup import run_runup
from satsim.scenario import load_raw, validate
from satsim.scenario.schema import SpeedProfile
from satsim.simulation import runup as sim
from satsim.simulation.plant import compile_plant

LOGS_ON = "outputs.log={mcap: true, rerun: true}"
#: 1000 -> 8000 rpm in 6 s: 16 frames per revolution would be ~7200 frames, so the log
#: keeps bursts (62 of 2 revolutions, 32 frames each).
SIX_SECONDS = ["analysis.run_up.profile.duration_s=6.0", LOGS_ON]
RPM = 60 / (2 * np.pi)
#: The servo holds the wheel on the profile within this fraction of its speed (the first
#: steps of a fast sweep: the feedforward torque's reaction rocks the platform).
SPEED_TRACKING_REL = 0.01


def runup(*overrides: str):
    raw = load_raw(SCENARIOS / "isolator_runup.yaml", list(overrides))
    scenario = validate(raw, source="isolator_runup.yaml")
    return yaml.safe_dump(raw, sort_keys=False), scenario, run_runup(scenario)


@pytest.fixture(scope="module")
def iso(tmp_path_factory):
    text, scenario, result = runup(*SIX_SECONDS)
    folder = tmp_path_factory.mktemp("runup")
    summary = write_runup_logs(folder, scenario_text=text, result=result)
    return scenario, result, folder, summary, read_mcap(folder / logs.MCAP_FILE)


def test_frames_follow_the_rule():
    """frames_per_period frames per period of the top order, equally spaced in wheel angle;
    above MAX_LOG_FRAMES, bursts of `periods` periods at evenly spaced start times."""
    prof = SpeedProfile(kind="linear", start_rpm=1000, stop_rpm=8000, duration_s=30.0)
    sched = speed_schedule(prof)
    h = 1e-4
    every = sim.log_steps(sched, h, top_order=1.0, frames_per_period=16, periods=2.0,
                          max_frames=10**6)
    phi = sched(every * h)[0]
    np.testing.assert_array_equal(np.floor(phi * (16 / (2 * np.pi))), np.arange(len(every)))
    kept = sim.log_steps(sched, h, top_order=1.0, frames_per_period=16, periods=2.0)
    assert len(every) == 16 * 2250 and len(kept) == 62 * 32 <= sim.MAX_LOG_FRAMES
    first = np.searchsorted(every, np.round(np.arange(62) * round(30.0 / h) / 62))
    np.testing.assert_array_equal(kept, every[(first[:, None] + np.arange(32)).ravel()])
    # 62 bursts of 2 revolutions, each starting within a frame interval (at 1000 rpm:
    # 60 ms / 16) after j T / 62.
    lag = every[first] * h - np.arange(62) * 30.0 / 62
    assert np.all((lag >= -h / 2) & (lag < 0.06 / 16 + h))
    short = SpeedProfile(kind="linear", start_rpm=1000, stop_rpm=8000, duration_s=0.6)
    few = sim.log_steps(speed_schedule(short), h, top_order=2.0, frames_per_period=16,
                        periods=2.0)
    assert few[0] == 0 and len(few) == 16 * 2 * 45  # 45 turns, order 2: all kept


def test_runup_writes_both_logs(iso):
    scenario, result, _, summary, (msgs, channels, schemas, meta, attach) = iso
    tr = result.record.trace
    h = scenario.analysis.timestep_s
    steps = sim.log_steps(speed_schedule(scenario.analysis.run_up.profile), h,
                          top_order=1.0, frames_per_period=16, periods=2.0)
    np.testing.assert_allclose(tr.time_s, steps * h, rtol=0, atol=1e-12)
    # 62 bursts of 32 frames; the first ones (2 turns at ~1000 rpm: 0.12 s) overlap.
    assert 1900 < summary.frames == len(steps) <= sim.MAX_LOG_FRAMES
    assert {p.name for p in summary.files} == {logs.MCAP_FILE, logs.RRD_FILE}
    topics = {"/accel/wheel_acc", "/outputs", "/hinge/wheel_spin", "/bodies", "/wheel_speed",
              "/loads", "/motors", "/orders"}
    assert set(msgs) == topics  # no /drive: a run-up has no single drive input
    for topic in topics:
        assert len(msgs[topic]) == (len(result.track.time_s) if topic == "/orders"
                                    else summary.frames), topic
        assert json.loads(schemas[topic].data)["description"], topic
        assert any(k in channels[topic].metadata for k in ("unit", "units")), topic
        assert np.all(np.diff([t for t, _ in msgs[topic]]) > 0), topic
    assert json.loads(channels["/outputs"].metadata["units"])["leg_force_y"] == "N"
    assert json.loads(channels["/loads"].metadata["units"])["load_torque_r1"] == "N m"
    assert meta["simulation"]["method"] == "run_up"
    assert int(meta["run_up"]["frames"]) == summary.frames
    assert json.loads(meta["timeline"]["segments"])[0]["input"] == sim.RUN_UP_INPUT
    assert attach["model_case0.xml"].data.decode() == result.generated.xml


def test_mcap_frames_hold_the_simulated_state(iso):
    """Log time is the simulation time; poses and hinge angles equal the trace, a plain
    mj_kinematics of it, and the run's own (independently decimated) hinge samples."""
    _, result, _, _, (msgs, channels, _, _, _) = iso
    tr = result.record.trace
    m = compile_plant(result.generated).model
    hinge = m.joint("wheel_spin")
    angle = np.array([x["angle_rad"] for _, x in msgs["/hinge/wheel_spin"]])
    np.testing.assert_array_equal(angle, tr.qpos[:, hinge.qposadr[0]])
    np.testing.assert_array_equal([x["speed_rad_s"] for _, x in msgs["/hinge/wheel_spin"]],
                                  tr.qvel[:, hinge.dofadr[0]])
    np.testing.assert_array_equal([t for t, _ in msgs["/bodies"]],
                                  np.round(tr.state_time_s * 1e9).astype(np.int64))
    np.testing.assert_array_equal([x["t_s"] for _, x in msgs["/accel/wheel_acc"]], tr.time_s)
    # RunUpRecord samples the hinge sensor at every decimation-th step's start, i.e. the
    # state after the step before: frames at those steps must agree bit for bit.
    rec = result.record
    step = np.round(tr.time_s / rec.timestep_s).astype(int) + 1
    hit = step % rec.decimation == 0
    assert hit.sum() > 100
    np.testing.assert_array_equal(angle[hit], rec.angle[step[hit] // rec.decimation])
    names = json.loads(channels["/bodies"].metadata["bodies"])
    assert names == ["platform", "wheel"]
    d = mujoco.MjData(m)
    for (_, msg), q in list(zip(msgs["/bodies"], tr.qpos))[::97]:
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        for name, pose in zip(names, msg["poses"]):
            assert [pose["position"][c] for c in "xyz"] == d.xpos[m.body(name).id].tolist()


def test_wheel_speed_channel_follows_the_schedule(iso):
    scenario, result, _, _, (msgs, _, _, _, _) = iso
    tr = result.record.trace
    sched = speed_schedule(scenario.analysis.run_up.profile)
    speed = [x for _, x in msgs["/wheel_speed"]]
    t = np.array([x["t_s"] for x in speed])
    np.testing.assert_array_equal(t, tr.state_time_s)
    target = sched(t)[1] * RPM
    np.testing.assert_allclose([x["schedule_rpm"] for x in speed], target, rtol=1e-14)
    measured = np.array([x["speed_rpm"]["wheel_spin"] for x in speed])
    np.testing.assert_allclose(measured, target, rtol=SPEED_TRACKING_REL)
    assert target[0] == pytest.approx(1000, rel=1e-3) and target[-1] > 7800
    np.testing.assert_allclose([x["freq_hz"] for x in speed], sched(tr.time_s)[1] / (2 * np.pi),
                               rtol=1e-14)
    # The applied loads: the static imbalance force U_s Omega^2 (radial, N), to within the
    # hold compensation (sinc of f h) and the dOmega/dt term.
    loads = np.array([[x["values"][f"load_force_r{i}"] for i in (1, 2)]
                      for _, x in msgs["/loads"]])
    omega = sched(tr.time_s + 0.5 * scenario.analysis.timestep_s)[1]
    np.testing.assert_allclose(np.hypot(*loads.T), 1.5e-6 * omega**2, rtol=2e-3)


def test_orders_channel_is_the_order_track(iso):
    _, result, _, _, (msgs, _, _, _, _) = iso
    track = result.track
    orders = [x for _, x in msgs["/orders"]]
    np.testing.assert_array_equal([x["wheel_speed_rpm"] for x in orders], track.rpm)
    np.testing.assert_array_equal([t for t, _ in msgs["/orders"]],
                                  np.round(track.time_s * 1e9).astype(np.int64))
    c = result.output_names.index("leg_force_y")
    for kind, values in (("amplitude", track.amplitude), ("linear_amplitude", result.linear),
                         ("exact_amplitude", result.exact)):
        np.testing.assert_array_equal([x["orders"][0][kind]["leg_force_y"] for x in orders],
                                      np.abs(values[:, 0, c]))
    assert "accel_wheel_x" not in orders[0]["orders"][0]["exact_amplitude"]  # no analytic one


def test_rrd_opens_with_model_series_and_order_tracks(iso):
    _, result, folder, summary, _ = iso
    rrd = read_rrd(folder / logs.RRD_FILE)
    for entity, component in [("/world/bodies/platform", "Transform3D:translation"),
                              ("/world/bodies/wheel", "Transform3D:quaternion"),
                              ("/world/legs", "LineStrips3D:strips"),
                              ("/series/wheel_speed_rpm/wheel_spin", "Scalars:scalars"),
                              ("/series/wheel_speed_rpm/schedule", "Scalars:scalars"),
                              ("/series/loads/load_force_r1", "Scalars:scalars"),
                              ("/series/motor/wheel_motor", "Scalars:scalars"),
                              ("/series/force/leg_force_y", "Scalars:scalars"),
                              ("/series/drive_frequency_hz", "Scalars:scalars")]:
        assert len(temporal(rrd, entity, component)[0]) == summary.frames, entity
    t, rpm = temporal(rrd, "/series/wheel_speed_rpm/wheel_spin", "Scalars:scalars")
    tr = result.record.trace
    np.testing.assert_allclose(np.ravel(rpm), tr.qvel[:, -1] * RPM, rtol=1e-12)
    np.testing.assert_allclose(t, tr.state_time_s * 1e9, rtol=0, atol=1.0)  # ns
    rbs = rrd[("/orders/leg_force_y/order1/tracked", False)]
    assert sum(rb.num_rows for rb in rbs) == len(result.track.time_s)
    assert {"wheel_speed_rpm", "time"} <= set(rbs[0].schema.names)
    assert ("/orders/leg_force_y/order1/exact", False) in rrd
    assert not any(e.startswith(("/frf", "/world/drive", "/series/force/drive"))
                   for e, _ in rrd)
    info = rrd[("/info/run", True)][0].column("TextDocument:text").to_pylist()[0][0]
    assert "run-up's simulation time" in info and f"×{summary.magnify:.6g}" in info


def test_frames_equal_a_plain_mujoco_re_simulation(tmp_path):
    """Frames one step apart: mj_step from one frame's state with the next frame's controls
    gives the next frame's state and sensors exactly."""
    text, _, result = runup("analysis.run_up.profile.duration_s=0.6",
                            "outputs.log={mcap: true, rerun: false, frames_per_period: 1000, "
                            "periods: 0.05}")
    tr = result.record.trace
    m = compile_plant(result.generated).model
    d = mujoco.MjData(m)
    pairs = np.flatnonzero(np.abs(tr.time_s[1:] - tr.state_time_s[:-1]) < 1e-9)
    assert len(pairs) > 1000
    for i in pairs[::7]:
        d.time, d.qpos[:], d.qvel[:], d.ctrl[:] = tr.state_time_s[i], tr.qpos[i], tr.qvel[i], \
            tr.ctrl[i + 1]
        mujoco.mj_step(m, d)
        assert d.time == tr.state_time_s[i + 1]
        np.testing.assert_array_equal(d.qpos, tr.qpos[i + 1])
        np.testing.assert_array_equal(d.qvel, tr.qvel[i + 1])
        np.testing.assert_array_equal(d.sensordata, tr.sensordata[i + 1])
    summary = write_runup_logs(tmp_path, scenario_text=text, result=result)
    assert [p.name for p in summary.files] == [logs.MCAP_FILE]
    msgs = read_mcap(tmp_path / logs.MCAP_FILE)[0]
    np.testing.assert_array_equal([x["angle_rad"] for _, x in msgs["/hinge/wheel_spin"]],
                                  tr.qpos[:, m.joint("wheel_spin").qposadr[0]])


def test_cli_runup_with_default_logs_and_replay(tmp_path, capsys):
    """A scenario without outputs.log (both logs on by default): satsim run writes them into
    the run folder (atomically) and satsim replay accepts the folder."""
    raw = yaml.safe_load((SCENARIOS / "isolator_runup.yaml").read_text())
    raw["outputs"].pop("log", None)
    raw["analysis"]["run_up"]["profile"]["duration_s"] = 0.6
    path = tmp_path / "runup.yaml"
    path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "runs" / "iso"
    assert main(["run", str(path), "--quiet", "--out", str(out)]) == 0
    assert [p.name for p in out.parent.iterdir()] == ["iso"]  # no scratch folder left
    for name in (logs.MCAP_FILE, logs.RRD_FILE, "runup.csv", "summary.json"):
        assert (out / name).stat().st_size > 0, name
    assert "/wheel_speed" in read_mcap(out / logs.MCAP_FILE)[0]
    capsys.readouterr()
    launched = []
    assert replay.replay(out, env={}, launch=launched.append) == 0
    assert not launched and "rerun recording.rrd" in capsys.readouterr().out
    assert replay.replay(out, env={"DISPLAY": ":0"}, launch=launched.append) == 0
    assert launched == [[*replay.viewer_command(), str(out / logs.RRD_FILE)]]


@pytest.mark.parametrize("method", ["physical", "applied"])
def test_rigid_mount_runup_logs(tmp_path, method):
    """Wheel on a rigid mount (stepped speeds): physical imbalance has no applied loads (no
    /loads); applied loads go in as xfrc_applied and are logged all the same."""
    raw = load_raw(SCENARIOS / "wheel_rigid_imbalance.yaml",
                   [LOGS_ON, f"excitation.imbalance.method={method}"])
    result = run_runup(validate(raw, source="wheel_rigid_imbalance.yaml"))
    summary = write_runup_logs(tmp_path, scenario_text=yaml.safe_dump(raw), result=result)
    msgs, channels, _, _, _ = read_mcap(tmp_path / logs.MCAP_FILE)
    assert ("/loads" in msgs) == (method == "applied")
    assert len(msgs["/wheel_speed"]) == summary.frames == len(result.record.trace.time_s)
    assert json.loads(channels["/motors"].metadata["units"]) == {
        "wheel_motor": "N m", "wheel_servo_angle": "rad", "wheel_servo_speed": "rad/s"}
    if method == "applied":
        loads = np.array([[x["values"][n] for n in result.record.trace.load_names]
                          for _, x in msgs["/loads"]])
        np.testing.assert_array_equal(loads, result.record.trace.loads)
        assert np.all(loads[:, :2].any(axis=1))
    assert (tmp_path / logs.RRD_FILE).stat().st_size > 0
