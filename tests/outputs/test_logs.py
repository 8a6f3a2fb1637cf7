"""MCAP and Rerun logs of time-domain runs: read back with each format's own reader and
compared with the simulation arrays (``CaseResult.traces``) and a plain-MuJoCo recomputation."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import mujoco
import numpy as np
import pyarrow as pa
import pytest
from conftest import SCENARIOS
from mcap.reader import make_reader
from rerun.chunk import RrdReader

from satsim.cli import main
from satsim.errors import SatsimError
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm
from satsim.outputs import logs, replay
from satsim.outputs.logs.common import AUTO_MAGNIFY_FRACTION, require
from satsim.outputs.logs.kinematics import scaled_qpos
from satsim.outputs.logs.model import model_info, value_unit
from satsim.outputs.logs.rerun_shapes import vertex_normals
from satsim.pipeline import frf as pipeline
from satsim.scenario import load_raw, study_cases, validate
from satsim.simulation.plant import compile_plant

#: Two frequencies, short settling and dwell: runs of a few seconds.
SHORT = ["analysis.frequencies_hz=[10.0, 50.0]",
         "analysis.settle={cycles: 2, min_time_s: 0.0}",
         "analysis.dwell={cycles: 3, min_time_s: 0.0}"]
#: Rerun stores positions, translations and quaternions as float32 (7 significant digits).
FLOAT32_REL = 2e-6
#: The magnified displacement is linear in the joint coordinates for slide joints; what is
#: left is float64 round-off of x0 + a (x - x0).
LINEAR_MAGNIFY_ABS = 1e-12


def run(name: str, *overrides: str, generate=None, monkeypatch=None):
    """(scenario text, scenario, results) of a shortened run of scenarios/<name>."""
    raw = load_raw(SCENARIOS / name, [*SHORT, *overrides])
    scenario = validate(raw, source=name)
    if generate is not None:
        monkeypatch.setattr(pipeline, "generate", generate)
    results = [pipeline.run_case(case, study_value=value)
               for value, case in study_cases(raw, scenario)]
    import yaml

    return yaml.safe_dump(raw, sort_keys=False), scenario, results


def read_mcap(path: Path):
    """(messages by topic [(log_time, decoded JSON)], channels by topic, schemas by topic,
    metadata by name, attachments by name)."""
    msgs, channels, schemas = defaultdict(list), {}, {}
    with open(path, "rb") as fh:
        reader = make_reader(fh)
        for schema, channel, message in reader.iter_messages():
            msgs[channel.topic].append((message.log_time, json.loads(message.data)))
            channels[channel.topic] = channel
            schemas[channel.topic] = schema
        fh.seek(0)
        meta = {m.name: m.metadata for m in make_reader(fh).iter_metadata()}
        fh.seek(0)
        attach = {a.name: a for a in make_reader(fh).iter_attachments()}
    return msgs, channels, schemas, meta, attach


def read_rrd(path: Path) -> dict[tuple[str, bool], list[pa.RecordBatch]]:
    """Record batches of every chunk, by (entity path, static)."""
    out = defaultdict(list)
    for chunk in RrdReader(path).stream():
        out[(chunk.entity_path, chunk.is_static)].append(chunk.to_record_batch())
    return out


def temporal(rrd, entity: str, component: str) -> tuple[np.ndarray, list]:
    """(time (ns), values) of one component on the 'time' timeline, in time order."""
    times, values = [], []
    for rb in rrd[(entity, False)]:
        if component in rb.schema.names and "time" in rb.schema.names:
            times += rb.column("time").cast(pa.int64()).to_pylist()
            values += rb.column(component).to_pylist()
    order = np.argsort(times, kind="stable")
    return np.array(times)[order], [values[i] for i in order]


def all_traces(results):
    return [(c, tr) for c, r in enumerate(results) for tr in r.traces]


def cat(results, attr: str) -> np.ndarray:
    return np.concatenate([np.asarray(getattr(tr, attr)) for _, tr in all_traces(results)])


# ------------------------------------------------------------------------------ isolator


@pytest.fixture(scope="module")
def iso(tmp_path_factory):
    """Shortened isolator run (three drive inputs x two frequencies), both logs written."""
    mp = pytest.MonkeyPatch()
    text, scenario, results = run("isolator_rigid.yaml", monkeypatch=mp)
    folder = tmp_path_factory.mktemp("iso")
    summary = logs.write_logs(folder, scenario_text=text, scenario=scenario, results=results)
    mp.undo()
    return text, scenario, results, folder, summary


def test_mcap_channels_and_counts(iso):
    _, _, results, folder, summary = iso
    msgs, channels, schemas, _, _ = read_mcap(folder / logs.MCAP_FILE)
    topics = {"/drive", "/accel/wheel_acc", "/outputs", "/hinge/wheel_spin", "/bodies"}
    assert set(msgs) == topics
    frames = sum(len(tr.time_s) for _, tr in all_traces(results))
    assert len(all_traces(results)) == 6  # drive_x, drive_y, drive_z at 10 and 50 Hz
    assert summary.frames == frames
    for topic in topics:
        assert len(msgs[topic]) == frames, topic
        assert summary.messages[topic] == frames
        assert channels[topic].message_encoding == "json"
        assert schemas[topic].encoding == "jsonschema"
        schema = json.loads(schemas[topic].data)
        assert schema["description"]
        for key in ("t_s", "freq_hz", "input", "case"):
            assert key in schema["properties"] and key in msgs[topic][0][1]
        assert any(k in channels[topic].metadata for k in ("unit", "units")), topic
    # Decimation: frames_per_period frames per period over the last `periods` periods.
    log = iso[1].outputs.log
    for _, tr in all_traces(results):
        assert abs(len(tr.time_s) - log.frames_per_period * log.periods) <= 3


def test_mcap_reads_in_a_second_implementation(iso):
    """Rerun's own (Rust) MCAP reader sees the same summary: counts, encodings, compression."""
    from rerun.chunk import McapReader

    _, _, _, folder, summary = iso
    info = McapReader(folder / logs.MCAP_FILE).info()
    assert info.statistics_present and info.summary_source == "embedded"
    assert info.message_count == 5 * summary.frames
    assert info.metadata_count == 5 and info.attachment_count == 1
    assert {c.topic: c.message_count for c in info.channels} == summary.messages
    assert {c.message_encoding for c in info.channels} == {"json"}
    assert {c.schema.encoding for c in info.channels} == {"jsonschema"}
    assert not info.chunks.has_overlapping_time_ranges
    with open(folder / logs.MCAP_FILE, "rb") as fh:  # CRCs of every chunk check out
        assert sum(1 for _ in make_reader(fh, validate_crcs=True).iter_messages()) == \
            info.message_count


def test_mcap_values_equal_the_traces(iso):
    _, _, results, folder, _ = iso
    msgs, _, _, _, _ = read_mcap(folder / logs.MCAP_FILE)
    res = results[0]
    plant = compile_plant(res.generated)
    m = plant.model
    sens = cat(results, "sensordata")
    drive = [d for _, d in msgs["/drive"]]
    np.testing.assert_array_equal([d["force_n"] for d in drive], cat(results, "drive_n"))
    np.testing.assert_array_equal([d["t_s"] for d in drive], cat(results, "time_s"))
    expected_inputs = [tr.input_name for _, tr in all_traces(results) for _ in tr.time_s]
    assert [d["input"] for d in drive] == expected_inputs
    np.testing.assert_array_equal(
        [d["freq_hz"] for d in drive],
        [tr.freq_hz for _, tr in all_traces(results) for _ in tr.time_s])
    # The world force of drive_x is along x, of drive_y along y, ...
    for d in drive:
        axis = "xyz".index(d["input"][-1])
        assert d["force_world_n"]["xyz"[axis]] == pytest.approx(d["force_n"], abs=0)

    adr = m.sensor("wheel_acc").adr[0]
    acc = np.array([[a["acceleration_m_s2"][c] for c in "xyz"] for _, a in msgs["/accel/wheel_acc"]])
    np.testing.assert_array_equal(acc, sens[:, adr:adr + 3])

    values = np.array([[o["values"][n] for n in plant.output_names] for _, o in msgs["/outputs"]])
    # The same product, per trace in the writer and all at once here: BLAS may sum in
    # another order, so each value holds to round-off of the terms it sums (spring forces:
    # k x and the offset -k x_ref cancel to far below either; 3.6e-12 N seen on terms of
    # ~6600 N, i.e. 5e-16 of them, on a loaded 2-core machine).
    want = sens @ plant.W0.T + plant.offsets
    terms = np.abs(sens) @ np.abs(plant.W0.T) + np.abs(plant.offsets)
    assert np.all(np.abs(values - want) <= 1e-14 * terms)
    assert set(msgs["/outputs"][0][1]["values"]) == set(plant.output_names)

    hinge = m.joint("wheel_spin")
    qpos, qvel = cat(results, "qpos"), cat(results, "qvel")
    h = np.array([[x["angle_rad"], x["speed_rad_s"]] for _, x in msgs["/hinge/wheel_spin"]])
    np.testing.assert_array_equal(h[:, 0], qpos[:, hinge.qposadr[0]])
    np.testing.assert_array_equal(h[:, 1], qvel[:, hinge.dofadr[0]])
    np.testing.assert_array_equal([x["t_s"] for _, x in msgs["/hinge/wheel_spin"]],
                                  cat(results, "state_time_s"))

    # Body poses: a plain mj_kinematics loop over the trace's qpos.
    names = json.loads(read_mcap(folder / logs.MCAP_FILE)[1]["/bodies"].metadata["bodies"])
    assert names == ["platform", "wheel"]
    d = mujoco.MjData(m)
    for (_, msg), q in zip(msgs["/bodies"], qpos):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        assert msg["frame_id"] == "world"
        for name, pose in zip(names, msg["poses"]):
            b = m.body(name).id
            assert [pose["position"][c] for c in "xyz"] == d.xpos[b].tolist()
            w, x, y, z = d.xquat[b].tolist()
            assert pose["orientation"] == {"x": x, "y": y, "z": z, "w": w}


def test_mcap_time_line_is_continuous(iso):
    _, scenario, results, folder, _ = iso
    msgs, _, _, meta, _ = read_mcap(folder / logs.MCAP_FILE)
    h = scenario.analysis.timestep_s
    for topic, items in msgs.items():
        times = np.array([t for t, _ in items])
        assert np.all(np.diff(times) > 0), topic
    # Within a dwell, log time advances with the dwell's own time; between dwells by one frame.
    segments = json.loads(meta["timeline"]["segments"])
    assert len(segments) == 6
    times = np.array([t for t, _ in msgs["/drive"]]) * 1e-9
    t_s = np.array([x["t_s"] for _, x in msgs["/drive"]])
    start = 0
    for seg, (_, tr) in zip(segments, all_traces(results)):
        n = len(tr.time_s)
        np.testing.assert_allclose(times[start:start + n] - times[start],
                                   t_s[start:start + n] - t_s[start], atol=1e-9)
        assert seg["frames"] == n and seg["freq_hz"] == tr.freq_hz
        start += n
    for a, b in itertools.pairwise(segments):
        assert b["offset_s"] > a["end_s"]
    assert times[0] == 0.0
    # State channels sit one time step after the sensor samples of the same frame.
    state = np.array([t for t, _ in msgs["/bodies"]]) * 1e-9
    np.testing.assert_allclose(state - times, h, atol=1e-9)


def test_mcap_metadata(iso):
    text, scenario, results, folder, _ = iso
    _, _, _, meta, attach = read_mcap(folder / logs.MCAP_FILE)
    assert meta["scenario"]["yaml"] == text
    assert meta["scenario"]["name"] == "isolator_rigid"
    assert meta["versions"]["mujoco"] == mujoco.__version__
    assert meta["versions"]["satsim"]
    assert float(meta["simulation"]["timestep_s"]) == scenario.analysis.timestep_s
    assert meta["simulation"]["integrator"] == "RK4"
    assert meta["simulation"]["mujoco_integrator"] == "mjINT_RK4"
    assert json.loads(meta["cases"]["values"]) == [None]
    assert attach["model_case0.xml"].data.decode() == results[0].generated.xml


def test_rrd_entities_and_time_points(iso):
    _, _, results, folder, summary = iso
    rrd = read_rrd(folder / logs.RRD_FILE)
    frames = summary.frames
    for entity, component in [("/world/bodies/platform", "Transform3D:translation"),
                              ("/world/bodies/wheel", "Transform3D:quaternion"),
                              ("/world/legs", "LineStrips3D:strips"),
                              ("/world/drive", "Arrows3D:vectors"),
                              ("/series/force/drive", "Scalars:scalars"),
                              ("/series/force/leg_force_y", "Scalars:scalars"),
                              ("/series/accel/wheel_acc/x", "Scalars:scalars"),
                              ("/series/hinge/wheel_spin/angle", "Scalars:scalars"),
                              ("/series/drive_frequency_hz", "Scalars:scalars")]:
        t, _ = temporal(rrd, entity, component)
        assert len(t) == frames, entity
    t, drive = temporal(rrd, "/series/force/drive", "Scalars:scalars")
    np.testing.assert_array_equal(np.ravel(drive), cat(results, "drive_n"))
    _, legs = temporal(rrd, "/world/legs", "LineStrips3D:strips")
    assert all(len(strips) == 6 and all(len(s) == 2 for s in strips) for strips in legs)
    # Shapes of the wheel (cylinder + stripe) and the ground, and FRF curves per report.
    assert ("/world/bodies/wheel/geom2", False) in rrd and ("/world/ground/ground", False) in rrd
    for report in ("transmissibility_x", "transmissibility_y", "transmissibility_z"):
        for curve in ("sine_dwell", "linear"):
            rbs = rrd[(f"/frf/{report}/{curve}", False)]
            assert sum(rb.num_rows for rb in rbs) == 2
            assert "frequency_mHz" in rbs[0].schema.names
    db = [rb.column("Scalars:scalars").to_pylist() for rb in rrd[("/frf/transmissibility_x/sine_dwell", False)]]
    out = results[0].frf.output("transmissibility_x")
    np.testing.assert_allclose(np.ravel(db), 20 * np.log10(np.abs(out.response)), rtol=1e-12)
    # The magnification is stated in the recording's properties and its info text.
    props = rrd[("/__properties/satsim", True)][0]
    assert props.column("magnify").to_pylist()[0][0] == pytest.approx(summary.magnify)
    info = rrd[("/info/run", True)][0].column("TextDocument:text").to_pylist()[0][0]
    assert f"magnified ×{summary.magnify:.6g}" in info


def test_rrd_bodies_magnified_by_the_factor(iso):
    """Shown platform position x0 + a (x - x0); a puts the largest displacement at 5 % of the
    model size, the wheel's spin angle not counted as a displacement."""
    _, _, results, folder, summary = iso
    rrd = read_rrd(folder / logs.RRD_FILE)
    m = compile_plant(results[0].generated).model
    d = mujoco.MjData(m)
    spin = m.joint("wheel_spin").qposadr[0]
    platform = m.body("platform").id
    largest, true = 0.0, []
    for q in cat(results, "qpos"):
        ref = m.qpos0.copy()
        ref[spin] = q[spin]
        points = []
        for qq in (ref, q):
            d.qpos[:] = qq
            mujoco.mj_kinematics(m, d)
            points.append(np.concatenate([d.xpos[1:], d.site_xpos]))
        largest = max(largest, float(np.max(np.linalg.norm(points[1] - points[0], axis=1))))
        true.append(d.xpos[platform].copy())
    assert summary.magnify_auto
    assert summary.magnify * largest == pytest.approx(
        AUTO_MAGNIFY_FRACTION * m.stat.extent, rel=1e-12)
    d.qpos[:] = m.qpos0
    mujoco.mj_kinematics(m, d)
    x0 = d.xpos[platform].copy()
    _, shown = temporal(rrd, "/world/bodies/platform", "Transform3D:translation")
    expected = x0 + summary.magnify * (np.array(true) - x0)  # free joint: translation is linear
    np.testing.assert_allclose(np.array([s[0] for s in shown]), expected, rtol=0,
                               atol=FLOAT32_REL * np.max(np.abs(expected)))


# --------------------------------------------------------------------------- flex plate


def flex_plate(timestep: float, n: int = 4, spacing: float = 0.1) -> GeneratedModel:
    """A small square flex shell (x-z plane, corners pinned to the world) driven along y."""
    def idx(i, j):
        return i * n + j
    pinned = {idx(0, 0), idx(0, n - 1), idx(n - 1, 0), idx(n - 1, n - 1)}
    drive = idx(n // 2, n // 2)
    bodies, verts, owners = [], [], []
    for i in range(n):
        for j in range(n):
            k = idx(i, j)
            if k in pinned:
                owners.append("world")
                verts.append(f"{i * spacing} 0 {j * spacing}")
                continue
            owners.append(f"v{k}")
            verts.append("0 0 0")
            site = '<site name="drive_site" size="0.005"/>' if k == drive else ""
            joints = "".join(f'<joint name="v{k}_{a}" type="slide" axis="{ax}"/>'
                             for a, ax in (("x", "1 0 0"), ("y", "0 1 0"), ("z", "0 0 1")))
            bodies.append(f'<body name="v{k}" pos="{i * spacing} 0 {j * spacing}">'
                          f'<inertial pos="0 0 0" mass="0.05" diaginertia="1e-6 1e-6 1e-6"/>'
                          f"{joints}{site}</body>")
    elems = []
    for i in range(n - 1):
        for j in range(n - 1):
            a, b, c, d = idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)
            elems += [a, b, c, a, c, d]
    xml = f"""<mujoco model="flex_plate">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep!r}" integrator="RK4" gravity="0 0 0">
    <flag contact="disable"/>
  </option>
  <worldbody>{''.join(bodies)}</worldbody>
  <deformable>
    <flex name="plate" dim="2" body="{' '.join(owners)}" vertex="{' '.join(verts)}"
          element="{' '.join(map(str, elems))}" rgba="0.3 0.5 0.8 1">
      <contact contype="0" conaffinity="0"/>
      <elasticity young="2e8" poisson="0.3" thickness="0.002" damping="1e-4" elastic2d="both"/>
    </flex>
  </deformable>
  <actuator>
    <general name="drive" site="drive_site" gear="0 1 0 0 0 0" gainprm="1" biasprm="0 0 0"/>
  </actuator>
  <sensor><accelerometer name="drive_acc" site="drive_site"/></sensor>
</mujoco>
"""
    return GeneratedModel(name="flex_plate", xml=xml, inputs=("drive",), outputs=(
        OutputSpec("accel_drive", "m/s^2/N", (SensorTerm("drive_acc", 1),)),))


@pytest.fixture(scope="module")
def flex(tmp_path_factory):
    """A shortened run of the flex plate (through the pipeline, generator swapped)."""
    mp = pytest.MonkeyPatch()
    text, scenario, results = run("lumped_1stage.yaml", monkeypatch=mp,
                                  generate=lambda sc: flex_plate(sc.analysis.timestep_s))
    mp.undo()
    folder = tmp_path_factory.mktemp("flex")
    summary = logs.write_logs(folder, scenario_text=text, scenario=scenario, results=results)
    return scenario, results, folder, summary


def flex_vertices(model: mujoco.MjModel, qpos: np.ndarray) -> np.ndarray:
    d = mujoco.MjData(model)
    out = []
    for q in qpos:
        d.qpos[:] = q
        mujoco.mj_kinematics(model, d)
        mujoco.mj_flex(model, d)
        out.append(d.flexvert_xpos.copy())
    return np.array(out)


def test_mcap_flex_vertices(flex):
    _, results, folder, summary = flex
    msgs, _, schemas, meta, _ = read_mcap(folder / logs.MCAP_FILE)
    assert set(msgs) == {"/drive", "/accel/drive_acc", "/outputs", "/flex/plate"}
    assert schemas["/flex/plate"].name == "foxglove.PointCloud"
    m = compile_plant(results[0].generated).model
    expected = flex_vertices(m, cat(results, "qpos"))
    got = np.array([logs.read_flex_points(x) for _, x in msgs["/flex/plate"]])
    assert len(got) == summary.frames
    np.testing.assert_array_equal(got, expected)
    cells = np.array(json.loads(meta["flex/plate/case0"]["cells"]))
    np.testing.assert_array_equal(cells.ravel(), m.flex_elem)


def test_rrd_flex_mesh_moves_magnified(flex):
    _, results, folder, summary = flex
    rrd = read_rrd(folder / logs.RRD_FILE)
    t, pos = temporal(rrd, "/world/flex/plate", "Mesh3D:vertex_positions")
    assert len(t) == summary.frames
    m = compile_plant(results[0].generated).model
    assert all(len(p) == m.nflexvert for p in pos)
    tri = [rb.column("Mesh3D:triangle_indices").to_pylist()[0]
           for rb in rrd[("/world/flex/plate", False)] if "Mesh3D:triangle_indices" in rb.schema.names]
    np.testing.assert_array_equal(np.ravel(tri), m.flex_elem)
    ref = flex_vertices(m, m.qpos0[None, :])[0]
    true = flex_vertices(m, cat(results, "qpos"))
    expected = ref + summary.magnify * (true - ref)
    np.testing.assert_allclose(np.array(pos), expected, rtol=FLOAT32_REL, atol=FLOAT32_REL * 0.3)
    # Automatic magnification: the largest vertex displacement is shown as 5 % of the size.
    shown = np.max(np.linalg.norm(expected - ref, axis=-1))
    assert shown == pytest.approx(AUTO_MAGNIFY_FRACTION * m.stat.extent, rel=1e-9)
    # The time series of the plate's acceleration output.
    t, _ = temporal(rrd, "/series/output/accel_drive", "Scalars:scalars")
    assert len(t) == summary.frames


def test_scaled_qpos_is_exact_for_slide_joints(flex):
    _, results, _, _ = flex
    info = model_info(results[0].generated)
    q = cat(results, "qpos")
    q0 = info.model.qpos0
    np.testing.assert_allclose(scaled_qpos(info, q, 7.0), q0 + 7.0 * (q - q0),
                               rtol=0, atol=LINEAR_MAGNIFY_ABS)


def test_vertex_normals_match_a_plain_loop(flex):
    """Area-weighted vertex normals vs a per-triangle loop; a flat x-z plate has normals +-y."""
    _, results, _, _ = flex
    m = compile_plant(results[0].generated).model
    pos = flex_vertices(m, cat(results, "qpos")[:5])
    tri = m.flex_elem.reshape(-1, 3)
    got = vertex_normals(pos, tri)
    for k in range(len(pos)):
        acc = np.zeros((m.nflexvert, 3))
        for a, b, c in tri:
            acc[[a, b, c]] += np.cross(pos[k, b] - pos[k, a], pos[k, c] - pos[k, a])
        expected = acc / np.linalg.norm(acc, axis=1, keepdims=True)
        np.testing.assert_allclose(got[k], expected, atol=FLOAT32_REL * 10)
    flat = vertex_normals(flex_vertices(m, m.qpos0[None, :]), tri)[0]
    np.testing.assert_allclose(np.abs(flat[:, 1]), 1.0, rtol=FLOAT32_REL)


# ------------------------------------------------------------------ settings and variants


def test_fixed_magnify_and_rerun_only(tmp_path, monkeypatch):
    text, scenario, results = run("lumped_2stage.yaml", "outputs.log.mcap=false",
                                  "outputs.log.magnify=250.0")
    summary = logs.write_logs(tmp_path, scenario_text=text, scenario=scenario, results=results)
    assert not (tmp_path / logs.MCAP_FILE).exists()
    assert summary.magnify == 250.0 and not summary.magnify_auto
    rrd = read_rrd(tmp_path / logs.RRD_FILE)
    m = compile_plant(results[0].generated).model
    _, shown = temporal(rrd, "/world/bodies/flywheel", "Transform3D:translation")
    qpos = cat(results, "qpos")
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)
    x0 = d.xpos[m.body("flywheel").id].copy()
    # Chain bodies are nested slides: flywheel y = y0 + q_plate + q_flywheel, magnified 250x.
    expected = x0[1] + 250.0 * (qpos[:, 0] + qpos[:, 1])
    np.testing.assert_allclose([s[0][1] for s in shown], expected, rtol=FLOAT32_REL)


def test_study_cases_continue_the_time_line(tmp_path):
    text, scenario, results = run("fig05a_2stage_cplate.yaml", "study.values=[10.0, 1000.0]",
                                  "outputs.log.rerun=false")
    logs.write_logs(tmp_path, scenario_text=text, scenario=scenario, results=results)
    msgs, _, _, meta, attach = read_mcap(tmp_path / logs.MCAP_FILE)
    cases = [x["case"] for _, x in msgs["/drive"]]
    n0 = sum(len(tr.time_s) for tr in results[0].traces)
    assert cases == [0] * n0 + [1] * (len(cases) - n0)
    assert np.all(np.diff([t for t, _ in msgs["/drive"]]) > 0)
    assert json.loads(meta["cases"]["values"]) == [10.0, 1000.0]
    assert meta["cases"]["parameter"] == "model.chain.0.damping"
    assert set(attach) == {"model_case0.xml", "model_case1.xml"}
    # Lumped chain: the base reaction (transmissibility's sensor part) is the base spring force.
    plant = compile_plant(results[1].generated)
    sens = np.concatenate([tr.sensordata for tr in results[1].traces])
    k = plant.model.jnt_stiffness[0]
    c = plant.model.dof_damping[0]
    pos, vel = sens[:, 0], sens[:, 1]  # plate_slide_pos, plate_slide_vel
    got = [x["values"]["transmissibility"] for _, x in msgs["/outputs"][n0:]]
    np.testing.assert_allclose(got, k * pos + c * vel, rtol=1e-12, atol=1e-12)


def test_frequency_domain_run_logs_frf_only(tmp_path):
    text, scenario, results = run("lumped_1stage.yaml", "analysis.method=frequency_domain")
    summary = logs.write_logs(tmp_path, scenario_text=text, scenario=scenario, results=results)
    assert summary.frames == 0 and summary.messages == {}
    msgs, _, _, meta, _ = read_mcap(tmp_path / logs.MCAP_FILE)
    assert not msgs and meta["simulation"]["method"] == "frequency_domain"
    rrd = read_rrd(tmp_path / logs.RRD_FILE)
    assert sum(rb.num_rows for rb in rrd[("/frf/transmissibility/frequency_domain", False)]) == 2


def test_cli_run_writes_both_logs_or_none(tmp_path):
    args = ["run", str(SCENARIOS / "lumped_2stage.yaml"), "--quiet"]
    for s in SHORT:
        args += ["--set", s]
    assert main([*args, "--out", str(tmp_path / "on")]) == 0
    assert (tmp_path / "on" / logs.MCAP_FILE).stat().st_size > 0
    assert (tmp_path / "on" / logs.RRD_FILE).stat().st_size > 0
    assert main([*args, "--out", str(tmp_path / "off"), "--set", "outputs.log.mcap=false",
                 "--set", "outputs.log.rerun=false"]) == 0
    assert not (tmp_path / "off" / logs.MCAP_FILE).exists()
    assert not (tmp_path / "off" / logs.RRD_FILE).exists()


def test_physics_and_log_modules_import_without_mcap_or_rerun():
    code = ("import sys, satsim.pipeline.frf, satsim.outputs.logs, satsim.outputs.replay, "
            "satsim.outputs.logs.runup, satsim.pipeline.runup, satsim.cli; "
            "print(sorted(m for m in ('mcap', 'rerun') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_missing_logger_package_message():
    with pytest.raises(SatsimError) as err:
        require("satsim_no_such_module", "rerun", "rerun-sdk")
    assert str(err.value) == (
        "outputs.log.rerun: true needs the Python package 'rerun-sdk' (No module named "
        "'satsim_no_such_module'); install it or set outputs.log.rerun: false")


def test_value_units():
    assert value_unit("N/N") == "N"
    assert value_unit("m/s^2/N") == "m/s^2"
    assert value_unit("m/s") == "m/s*N"


# -------------------------------------------------------------------------------- replay


def test_replay_missing_folder_and_file(tmp_path, capsys):
    assert replay.replay(tmp_path / "nope") == 2
    assert capsys.readouterr().err == (
        f"satsim replay: error: {tmp_path / 'nope'} is not a folder; give a run folder written "
        "by `satsim run`\n")
    assert replay.replay(tmp_path) == 2
    assert capsys.readouterr().err == (
        f"satsim replay: error: {tmp_path} has no recording.rrd; write one with `satsim run "
        f"SCENARIO --out {tmp_path}` (outputs.log.rerun: true, the default)\n")
    assert main(["replay", str(tmp_path)]) == 2


def test_replay_without_display_prints_what_to_do(tmp_path, capsys):
    (tmp_path / logs.RRD_FILE).write_bytes(b"")
    launched = []
    assert replay.replay(tmp_path, env={}, launch=launched.append) == 0
    out = capsys.readouterr().out
    assert not launched
    assert out.startswith("satsim replay: no display here")
    assert f"rerun --web-viewer {tmp_path / logs.RRD_FILE}" in out
    assert "rerun recording.rrd" in out


def test_replay_with_display_starts_the_viewer(tmp_path, capsys):
    (tmp_path / logs.RRD_FILE).write_bytes(b"")
    launched = []
    assert replay.replay(tmp_path, env={"DISPLAY": ":0"}, launch=launched.append) == 0
    command = replay.viewer_command()
    assert launched == [[*command, str(tmp_path / logs.RRD_FILE)]]
    assert Path(command[0]).name.startswith("rerun")
    assert capsys.readouterr().out.startswith("satsim replay: opening")


@pytest.mark.parametrize("platform, env, expected", [
    ("linux", {}, False), ("linux", {"DISPLAY": ":1"}, True),
    ("linux", {"WAYLAND_DISPLAY": "wayland-0"}, True), ("darwin", {}, True), ("win32", {}, True)])
def test_has_display(platform, env, expected):
    assert replay.has_display(env, platform) is expected


def test_a_shells_rotation_joints_are_not_hinge_channels():
    """With core shear every shell vertex has rotation hinges (thousands on the cube); they
    are the shell's deformation (in /flex, drawn magnified), not /hinge channels: the wheels'
    spin hinges are all that is left."""
    from satsim.modelgen import generate

    sc = validate(load_raw("scenarios/cube_elastic.yaml", [
        "model.cube.shear=first_order", "model.cube.cells=4"]))
    generated = generate(sc)
    plant = compile_plant(generated)
    info = model_info(generated, plant=plant)
    m = plant.model
    shell_hinges = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
                    and m.jnt_bodyid[j] in set(m.flex_vertbodyid.tolist())]
    assert len(shell_hinges) > 100
    assert len(info.hinges) == len(sc.model.wheels)
    assert all("wheel_spin" in name for name, _, _ in info.hinges)
    assert not info.keep_dofs[[m.jnt_dofadr[j] for j in shell_hinges]].any()
