"""UFF exports: frf.uff and modes.uff read back with pyuff, the node table against MuJoCo, and
the Rerun mode-shape recording.

References are independent of the writers: frf.csv (written from the FRF records), MuJoCo's
site positions and sensor/actuator definitions, the scenario's axis and output names, mode
shapes mapped to points by finite differences of MuJoCo's kinematics, and the chain's
relative slide coordinates.
"""

from __future__ import annotations

import csv
from collections import defaultdict
from pathlib import Path

import mujoco
import numpy as np
import pytest
import pyuff
from rerun.chunk import RrdReader

from satsim.analysis.nodes import (
    GROUND_NODE,
    PATTERN_BASE,
    POINT_BASE,
    SITE_BASE,
    WORLD_VERTEX_BASE,
    Dof,
    channels,
)
from satsim.cli import main
from satsim.errors import OutputError
from satsim.modelgen import generate
from satsim.modelgen.types import SensorTerm
from satsim.outputs import replay
from satsim.outputs.frf.uff import UFF_KINDS_BY_UNIT, FrfKind, dataset_58
from satsim.outputs.modes import recording as mode_recording
from satsim.pipeline.frf import build
from satsim.scenario import load_raw, validate
from satsim.simulation.linear import modes as linear_modes
from satsim.simulation.plant import compile_plant

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"
#: frf.uff stores the FRF as E20.12 (13 digits); frf.csv as 10 significant digits.
FRF_RTOL = 1e-6
#: UFF 58's abscissa (and 15's coordinates, 55's frequencies, damping and shapes) are E13.5:
#: 6 significant digits, i.e. up to half a unit of the 6th digit = 5e-6 relative (an even
#: grid: min + i * increment, each rounded so, stays within it too).
E13_RTOL = 5.1e-6
NO_LOGS = ("--set", "outputs.log.mcap=false", "--set", "outputs.log.rerun=false",
           "--set", "outputs.plot=false")
AXIS_CODE = {"x": 1, "y": 2, "z": 3}


def read_uff(path: Path) -> list[dict]:
    sets = pyuff.UFF(str(path)).read_sets()
    return [sets] if isinstance(sets, dict) else sets


def run(tmp: Path, scenario: str, *overrides: str) -> Path:
    out = tmp / Path(scenario).stem
    assert main(["run", str(SCENARIOS / scenario), "--out", str(out), "--quiet", *NO_LOGS,
                 *[a for o in overrides for a in ("--set", o)]]) == 0
    return out


def read_csv(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def scenario_of(run_dir: Path):
    return validate(load_raw(run_dir / "scenario.yaml", []), source="scenario.yaml")


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    tmp = tmp_path_factory.mktemp("uff")
    return {
        # time domain (multisine), log grid -> uneven abscissa; plate-normal axis y
        "lumped": run(tmp, "lumped_2stage.yaml", "analysis.method=multisine"),
        # in-plane axis x, frequency domain
        "lumped_x": run(tmp, "lumped_3stage_x.yaml", "analysis.method=frequency_domain"),
        # three drive inputs, resultant reports, even grid
        "isolator": run(tmp, "isolator_rigid.yaml", "analysis.method=frequency_domain",
                        "analysis.frequencies_hz={spacing: linear, start_hz: 2.0, "
                        "stop_hz: 100.0, count: 50}"),
        # a study: one dataset per case, output and input
        "study": run(tmp, "fig05a_2stage_cplate.yaml", "analysis.method=frequency_domain",
                     "study.values=[10.0, 1000.0]"),
    }


def uff_frfs(run_dir: Path) -> dict[tuple[int, str, str], dict]:
    """(case, output, input) -> dataset 58, through frf_channels.csv (file order)."""
    sets = [s for s in read_uff(run_dir / "frf.uff") if s["type"] == 58]
    rows = read_csv(run_dir / "frf_channels.csv")
    assert [int(r["dataset"]) for r in rows] == list(range(1, len(sets) + 1))
    return {(int(r["case"]), r["output"], r["input"]): s for r, s in zip(rows, sets)}


# ------------------------------------------------------------------------------ frf.uff


@pytest.mark.parametrize("name", ["lumped", "lumped_x", "isolator", "study"])
def test_frf_uff_reads_back_as_frf_csv(runs, name):
    run_dir = runs[name]
    scenario = scenario_of(run_dir)
    generated = generate(scenario)
    frfs = uff_frfs(run_dir)
    rows = read_csv(run_dir / "frf.csv")
    study = scenario.study.parameter if scenario.study else None
    cases = ([[r for r in rows if float(r[study]) == v] for v in scenario.study.values]
             if study else [rows])
    n_out = len(generated.outputs)
    n_in = len({r.input for r in generated.report_list()})
    assert len(frfs) == len(cases) * n_out * n_in
    for c, case_rows in enumerate(cases, start=1):
        f = np.array([float(r["frequency_hz"]) for r in case_rows])
        for rep in generated.report_list():
            comps = [frfs[(c, out, rep.input)] for out in rep.components]
            for s in comps:
                np.testing.assert_allclose(s["x"], f, rtol=E13_RTOL)
            h = np.array([s["data"] for s in comps])
            want = (np.array([float(r[f"{rep.name}_mag"]) for r in case_rows])
                    * np.exp(1j * np.radians([float(r[f"{rep.name}_phase_deg"])
                                              for r in case_rows])))
            got = np.sqrt(np.sum(np.abs(h) ** 2, axis=0)) * np.exp(1j * np.angle(h[0]))
            np.testing.assert_allclose(got, want, rtol=FRF_RTOL, atol=0)
    for (c, out, inp), s in frfs.items():
        unit = next(o.unit for o in generated.outputs if o.name == out)
        kind = UFF_KINDS_BY_UNIT[unit]
        assert (s["func_type"], s["ord_data_type"], s["abscissa_spec_data_type"]) == (4, 6, 18)
        assert s["ordinate_spec_data_type"] == (12 if unit == "m/s^2/N" else 9)
        assert s["orddenom_spec_data_type"] == 13
        assert (s["ordinate_axis_units_lab"], s["orddenom_axis_units_lab"]) == (kind.unit, "N")
        assert s["id1"] == f"{kind.function} {out} / {inp}"
        assert s["ver_num"] == c and s["load_case_id"] == 0
        if study:
            assert s["id4"] == f"case {c}: {study} = {scenario.study.values[c - 1]}"


def test_even_grid_is_flagged(runs):
    frfs = uff_frfs(runs["isolator"])
    for s in frfs.values():
        assert (s["abscissa_spacing"], s["abscissa_min"], s["abscissa_inc"]) == (1, 2.0, 2.0)
    for s in uff_frfs(runs["lumped"]).values():  # multisine lines near a log grid
        assert s["abscissa_spacing"] == 0


def _site_of_sensor(m: mujoco.MjModel, sensor: str) -> int:
    s = m.sensor(sensor).id
    assert m.sensor_objtype[s] == mujoco.mjtObj.mjOBJ_SITE
    return int(m.sensor_objid[s])


@pytest.mark.parametrize("name", ["lumped", "lumped_x", "isolator"])
def test_node_and_direction_codes_match_the_sensors(runs, name):
    """Response/reference nodes sit where MuJoCo puts the sensor / actuator site, directions
    are the scenario's axis (lumped) or the output's and input's axis suffix (isolator)."""
    run_dir = runs[name]
    scenario = scenario_of(run_dir)
    generated = generate(scenario)
    m = mujoco.MjModel.from_xml_path(str(run_dir / "model.xml"))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    nodes = {int(r["node"]): r for r in read_csv(run_dir / "frf_nodes.csv")}
    node15 = next(s for s in read_uff(run_dir / "frf.uff") if s["type"] == 15)
    assert sorted(np.asarray(node15["node_nums"]).astype(int)) == sorted(nodes)
    xyz15 = dict(zip(np.asarray(node15["node_nums"]).astype(int),
                     np.column_stack([node15["x"], node15["y"], node15["z"]])))

    def position(node: int) -> np.ndarray:
        r = nodes[node]
        p = np.array([float(r["x_m"]), float(r["y_m"]), float(r["z_m"])])
        np.testing.assert_allclose(xyz15[node], p, rtol=E13_RTOL, atol=1e-12)
        return p

    axis = getattr(getattr(scenario.model, "axis", None), "value", None)
    for (_, out, inp), s in uff_frfs(run_dir).items():
        spec = next(o for o in generated.outputs if o.name == out)
        out_axis = axis or out.rsplit("_", 1)[1]
        assert s["rsp_dir"] == AXIS_CODE[out_axis]
        if isinstance(spec.terms[0], SensorTerm):
            site = _site_of_sensor(m, spec.terms[0].sensor)
            assert s["rsp_node"] == SITE_BASE + site
            np.testing.assert_allclose(position(s["rsp_node"]), d.site_xpos[site], atol=1e-12)
            assert nodes[s["rsp_node"]]["role"] == "site"
        else:
            assert s["rsp_node"] == GROUND_NODE and nodes[GROUND_NODE]["role"] == "ground"
        act = m.actuator(inp)
        site = int(act.trnid[0])
        assert s["ref_node"] == SITE_BASE + site
        np.testing.assert_allclose(position(s["ref_node"]), d.site_xpos[site], atol=1e-12)
        assert s["ref_dir"] == AXIS_CODE[axis or inp.rsplit("_", 1)[1]]


def test_driving_point_is_one_node(runs):
    """The lumped drive acts at the flywheel's sensor site: its accelerance is a driving-point
    FRF (response node = reference node, same direction)."""
    s = uff_frfs(runs["lumped"])[(1, "accel_flywheel", "drive")]
    assert (s["rsp_node"], s["rsp_dir"]) == (s["ref_node"], s["ref_dir"])


def test_cube_pattern_reference_and_plate_centre_nodes():
    """all_wheels (1 N in x, y and z at every wheel): node 300000 at the force-weighted
    centroid of its actuators' sites, direction 0 (scalar: the total force is not along one
    axis). The accelerations are at the top and +x side plate centres: a site, or an
    interpolated point (500000 + lowest site) where the centre falls inside a triangle."""
    scenario = validate(load_raw(SCENARIOS / "cube_rigid.yaml", ["model.cube.cells=5"]),
                        source="cube_rigid.yaml")
    generated = generate(scenario)
    plant = compile_plant(generated)
    ch = channels(plant)
    m = plant.model
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    pattern = generated.input_patterns["all_wheels"]
    sites = [int(m.actuator(a).trnid[0]) for a in pattern]
    assert ch.inputs["all_wheels"] == Dof(PATTERN_BASE, 0)
    node = ch.node(PATTERN_BASE)
    np.testing.assert_allclose(node.position, d.site_xpos[sites].mean(axis=0), atol=1e-12)
    assert node.description.startswith(f"drive pattern: {len(pattern)} site forces")
    L = scenario.model.cube.size
    centre = {"top": [L / 2, L, L / 2], "side": [L, L / 2, L / 2]}
    for out in generated.outputs:  # accel_<top|side>_<axis>
        _, where, axis = out.name.split("_")
        used = sorted({_site_of_sensor(m, t.sensor) for t in out.terms})
        number = SITE_BASE + used[0] if len(used) == 1 else POINT_BASE + used[0]
        assert ch.outputs[out.name] == Dof(number, AXIS_CODE[axis])
        np.testing.assert_allclose(ch.node(number).position, centre[where], atol=1e-9)


def test_nan_is_refused():
    f = np.array([1.0, 2.0, 3.0])
    kind = FrfKind("accelerance", "acceleration", "m/s^2", 1, 0, "motion")
    with pytest.raises(OutputError) as err:
        dataset_58(f, np.array([1.0, np.nan, 2.0]), kind=kind, response=Dof(1, 2),
                   reference=Dof(2, 2), ids=("accelerance a / drive",) + ("x",) * 4, number=1)
    assert str(err.value) == (
        "frf.uff: accelerance a / drive: 1 non-finite value(s), first at 2 Hz; UFF files "
        "cannot hold NaN or inf (pyuff would write 0), so satsim refuses to write them")


def test_single_line_run(tmp_path):
    out = run(tmp_path, "lumped_1stage.yaml", "analysis.method=frequency_domain",
              "analysis.frequencies_hz=[12.5]")
    sets = [s for s in read_uff(out / "frf.uff") if s["type"] == 58]
    assert sets and all(s["num_pts"] == 1 and list(s["x"]) == [12.5] for s in sets)


# ----------------------------------------------------------------------------- modes.uff


def modes_file(tmp: Path, scenario: str, *overrides: str, count: int | None = None):
    """Write modes.uff and modes.rrd through the CLI; return (files, plant, modes)."""
    uff, rrd = tmp / "modes.uff", tmp / "modes.rrd"
    sets = [a for o in overrides for a in ("--set", o)]
    extra = ["--count", str(count)] if count else []
    assert main(["modes", str(SCENARIOS / scenario), "--json", *sets, *extra,
                 "--uff", str(uff), "--rerun", str(rrd)]) == 0
    sc = validate(load_raw(SCENARIOS / scenario, list(overrides)), source=scenario)
    _, plant, lin = build(sc)
    return uff, rrd, plant, linear_modes(lin, count)


def positions(m: mujoco.MjModel, d: mujoco.MjData, nodes: np.ndarray) -> np.ndarray:
    """(n x 3) world positions of node numbers from MuJoCo's own arrays (d after kinematics
    and mj_flex): bodies d.xpos, pinned vertices d.flexvert_xpos, sites d.site_xpos."""
    rows = []
    for n in nodes:
        if n >= SITE_BASE:
            rows.append(d.site_xpos[n - SITE_BASE])
        elif n >= WORLD_VERTEX_BASE:
            rows.append(d.flexvert_xpos[n - WORLD_VERTEX_BASE])
        else:
            rows.append(d.xpos[n])
    return np.array(rows)


def fd_displacements(m: mujoco.MjModel, shapes: np.ndarray, nodes: np.ndarray) -> np.ndarray:
    """(n_modes x n_nodes x 3) node translations by centred differences of the kinematics
    along each shape (mj_integratePos), independent of the Jacobian route."""
    d = mujoco.MjData(m)
    eps = 1e-6
    out = np.zeros((shapes.shape[1], len(nodes), 3))

    def points(q):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_flex(m, d)
        return positions(m, d, nodes)

    for k in range(shapes.shape[1]):
        qp, qm = m.qpos0.copy(), m.qpos0.copy()
        mujoco.mj_integratePos(m, qp, shapes[:, k], eps)
        mujoco.mj_integratePos(m, qm, shapes[:, k], -eps)
        out[k] = (points(qp) - points(qm)) / (2 * eps)
    return out


def split(sets: list[dict]):
    by = defaultdict(list)
    for s in sets:
        by[s["type"]].append(s)
    return by


def check_modes(sets: dict, m: mujoco.MjModel, md) -> np.ndarray:
    """Frequencies, damping, node positions and shapes (vs finite differences); returns the
    node numbers."""
    n15 = sets[15][0]
    nodes = np.asarray(n15["node_nums"]).astype(int)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    xyz = np.column_stack([n15["x"], n15["y"], n15["z"]])
    np.testing.assert_allclose(xyz, positions(m, d, nodes), rtol=E13_RTOL, atol=1e-12)
    modes55 = sets[55]
    assert [s["mode_n"] for s in modes55] == list(range(1, len(md.frequencies_hz) + 1))
    fd = fd_displacements(m, md.shapes, nodes)
    # Round-off floor: centred differences of the kinematics are exact to ~1e-10 of the
    # largest displacement (a free spin moves no node: its values are round-off).
    floor = 1e-7 * np.abs(fd).max()
    for k, s in enumerate(modes55):
        assert s["freq"] == pytest.approx(md.frequencies_hz[k], rel=E13_RTOL, abs=1e-9)
        z = md.damping_ratios[k]
        if np.isfinite(z):
            assert s["modal_damp_vis"] == pytest.approx(z, rel=E13_RTOL, abs=1e-12)
        else:
            assert s["modal_damp_vis"] == 0.0 and s["id4"].startswith("damping undefined")
        assert list(np.asarray(s["node_nums"]).astype(int)) == list(nodes)
        got = np.column_stack([s["r1"], s["r2"], s["r3"]])
        np.testing.assert_allclose(got, fd[k], rtol=E13_RTOL, atol=floor)
    return nodes


def test_modes_uff_lumped_chain(tmp_path):
    uff, _, plant, md = modes_file(tmp_path, "lumped_2stage.yaml")
    sets = split(read_uff(uff))
    m = plant.model
    nodes = check_modes(sets, m, md)
    assert list(nodes) == [1, 2, SITE_BASE, SITE_BASE + 1]
    # Chain coordinates are relative slides: the flywheel moves by phi_plate + phi_flywheel.
    for k, s in enumerate(sets[55]):
        phi = md.shapes[:, k]
        np.testing.assert_allclose(s["r2"][:2], [phi[0], phi[0] + phi[1]], rtol=E13_RTOL)
        assert not np.any(s["r1"]) and not np.any(s["r3"])
    # One trace: the link plate -> flywheel.
    assert [list(np.asarray(t["nodes"]).astype(int)) for t in sets[82]] == [[1, 2]]


def test_modes_uff_isolator(tmp_path):
    uff, _, plant, md = modes_file(tmp_path, "isolator_rigid.yaml")
    sets = split(read_uff(uff))
    m = plant.model
    check_modes(sets, m, md)
    legs = np.asarray(next(t for t in sets[82] if t["id"] == "legs")["nodes"]).astype(int)
    strokes = [s for s in np.split(legs, np.flatnonzero(legs == 0)) if len(s[s != 0])]
    assert len(strokes) == m.ntendon
    for s in strokes:
        base, top = s[s != 0]
        assert m.site_bodyid[base - SITE_BASE] == 0 and m.site_bodyid[top - SITE_BASE] != 0


@pytest.fixture(scope="module")
def plate_modes(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("plate_modes")
    return modes_file(tmp, "plate_modes_ss.yaml", "model.plate.mesh=[7, 8]", count=6)


def test_modes_uff_plate_outline_and_shapes(plate_modes):
    """A short plate mesh: the trace is the closed outline through every edge vertex, shapes
    match finite differences; nothing here depends on the plate's frequencies."""
    uff, _, plant, md = plate_modes
    sets = split(read_uff(uff))
    m = plant.model
    nodes = check_modes(sets, m, md)
    xyz = dict(zip(nodes, np.column_stack([sets[15][0][c] for c in "xyz"])))
    (outline,) = [t for t in sets[82] if t["id"].endswith("outline")]
    loop = np.asarray(outline["nodes"]).astype(int)
    assert loop[0] == loop[-1] and 0 not in loop  # one closed stroke
    p = np.array([xyz[n] for n in loop])
    a, b = (float(v) for v in (p[:, 0].max(), p[:, 2].max()))
    on_edge = np.isclose(p[:, 0], 0) | np.isclose(p[:, 0], a) | np.isclose(p[:, 2], 0) \
        | np.isclose(p[:, 2], b)
    assert on_edge.all()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    v = d.flexvert_xpos
    edge = (np.isclose(v[:, 0], v[:, 0].min()) | np.isclose(v[:, 0], v[:, 0].max())
            | np.isclose(v[:, 2], v[:, 2].min()) | np.isclose(v[:, 2], v[:, 2].max()))
    assert len(set(loop)) == int(edge.sum())
    # Pinned (simply supported) edge vertices are nodes of their own and never move.
    pinned = [i for i, n in enumerate(nodes) if WORLD_VERTEX_BASE <= n < SITE_BASE]
    assert pinned and all(not np.any([s[r][pinned] for r in ("r1", "r2", "r3")])
                          for s in sets[55])


# ------------------------------------------------------------------------- Rerun modes


def read_rrd(path: Path) -> dict[tuple[str, bool], list]:
    out = defaultdict(list)
    for chunk in RrdReader(path).stream():
        out[(chunk.entity_path, chunk.is_static)].append(chunk.to_record_batch())
    return out


def test_mode_recording_one_timeline_per_mode(plate_modes):
    _, rrd_path, plant, md = plate_modes
    m = plant.model
    rrd = read_rrd(rrd_path)
    n_modes = len(md.frequencies_hz)
    frames = mode_recording.MODE_FRAMES
    phase = np.sin(2 * np.pi * np.arange(frames) / frames)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    x0 = d.flexvert_xpos.copy()
    verts = np.array([int(m.flex_vertbodyid[i]) or WORLD_VERTEX_BASE + i
                      for i in range(m.nflexvert)])
    fd = fd_displacements(m, md.shapes, verts)  # (modes x vertices x 3)
    for k in range(1, n_modes + 1):
        tl = mode_recording.timeline(k)
        mesh = rrd[(f"/{mode_recording.entity(k)}/plate", False)]
        assert mesh, k
        seq, pos = [], []
        for rb in mesh:
            names = rb.schema.names
            assert not [c for c in names if c.startswith("mode_") and c != tl]
            if "Mesh3D:vertex_positions" in names:
                seq += rb.column(tl).to_pylist()
                pos += rb.column("Mesh3D:vertex_positions").to_pylist()
        assert seq == list(range(frames))
        pos = np.array(pos, dtype=float).reshape(frames, m.nflexvert, 3)
        moved = pos - x0[None]
        # Drawn: x0 + a sin(2 pi i / F) u, a = MODE_MAGNIFY_FRACTION * extent / max |u|.
        u = fd[k - 1]
        a = mode_recording.MODE_MAGNIFY_FRACTION * m.stat.extent / np.linalg.norm(u, axis=1).max()
        np.testing.assert_allclose(moved, a * phase[:, None, None] * u[None],
                                   atol=1e-6 * m.stat.extent)
    text = rrd[("/info/modes", True)][0].column("TextDocument:text").to_pylist()[0][0]
    assert all(f"`{mode_recording.timeline(k)}`" in text for k in range(1, n_modes + 1))
    assert ("/reference", True) in rrd


def test_replay_opens_a_mode_recording(plate_modes, capsys):
    rrd_path = plate_modes[1]
    launched = []
    assert replay.replay(rrd_path, env={"DISPLAY": ":0"}, launch=launched.append) == 0
    assert launched == [[*replay.viewer_command(), str(rrd_path)]]
    assert capsys.readouterr().out.startswith("satsim replay: opening")


def test_modes_json_stays_parseable_with_exports(tmp_path, capsys):
    import json

    assert main(["modes", str(SCENARIOS / "lumped_1stage.yaml"), "--json",
                 "--uff", str(tmp_path / "m.uff")]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["scenario"] == "lumped_1stage"
    assert captured.err == f"wrote {tmp_path / 'm.uff'} (1 modes)\n"


def test_payload_rotations_are_rotation_directions(tmp_path):
    """The payload's rotations and angular rates (framequat and gyro on its site) are written
    as rotational responses: direction codes 4-6 (about world x, y, z; the payload's axes are
    the cube's at rest), the payload site's node, and UFF's angular units over N."""
    run_dir = run(tmp_path, "cube_elastic_payload.yaml", "model.cube.cells=4",
                  "analysis.method=frequency_domain",
                  "analysis.frequencies_hz={spacing: linear, start_hz: 2.0, stop_hz: 60.0, "
                  "count: 30}")
    m = mujoco.MjModel.from_xml_path(str(run_dir / "model.xml"))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    site = int(m.sensor_objid[m.sensor("payload_quat").id])  # the site both sensors sit on
    assert site == int(m.sensor_objid[m.sensor("payload_gyro").id])
    nodes = {int(r["node"]): r for r in read_csv(run_dir / "frf_nodes.csv")}
    seen = set()
    for (_, out, _), s in uff_frfs(run_dir).items():
        kind, _, axis = out.partition("_payload_")
        if kind not in ("rot", "rate"):
            continue
        seen.add(out)
        assert s["rsp_dir"] == 3 + AXIS_CODE[axis], out
        assert s["rsp_node"] == SITE_BASE + site
        p = [float(nodes[s["rsp_node"]][k]) for k in ("x_m", "y_m", "z_m")]
        np.testing.assert_allclose(p, d.site_xpos[site], atol=1e-12)
        assert (s["ordinate_axis_units_lab"], s["orddenom_axis_units_lab"]) == (
            "rad" if kind == "rot" else "rad/s", "N"), out
    assert seen == {f"{k}_payload_{a}" for k in ("rot", "rate") for a in "xyz"}
