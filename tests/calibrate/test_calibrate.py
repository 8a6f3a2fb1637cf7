"""satsim calibrate against twin experiments: "measured" FRFs made by satsim from scenarios
with known, perturbed values, then 3 % multiplicative complex noise on every line. The
reference is the perturbed value itself: the fit must find it inside its 95 % interval, the
interval must be tight, and a pair the data cannot separate must be reported as such."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
import yaml
from conftest import ROOT

from satsim.cli import main
from satsim.pipeline.frf import run_case
from satsim.scenario import load_scenario

NOISE = 0.03  # |1 + eps| with eps complex normal, E|eps|^2 = NOISE^2


def measure(path, sets, out, *, noise=NOISE, seed=0, columns=None, only=None):
    """A measured FRF file (frf.csv layout): the scenario with ``sets``, frequency domain,
    times (1 + eps) on every line of every output (``only``: of these outputs)."""
    case = run_case(load_scenario(path, ["analysis.method=frequency_domain", *sets]))
    f = case.frf.freqs_hz
    rng = np.random.default_rng(seed)
    cols = {"frequency_hz": f}
    for o in case.frf.outputs:
        if only is not None and o.name not in only:
            continue
        eps = noise * (rng.standard_normal(len(f)) + 1j * rng.standard_normal(len(f))) / 2**0.5
        h = o.response * (1 + eps)
        name = (columns or {}).get(o.name, o.name)
        cols[f"{name}_mag"], cols[f"{name}_phase_deg"] = np.abs(h), np.degrees(np.angle(h))
    with open(out, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(list(cols))
        w.writerows([[f"{cols[c][i]:.12g}" for c in cols] for i in range(len(f))])
    return out


def calibrate(tmp_path, scenario, measured, params, *extra):
    out = tmp_path / "cal"
    args = ["calibrate", str(scenario), str(measured), "--out", str(out), "--quiet", *extra]
    for p in params:
        args += ["--param", p]
    assert main(args) == 0
    return json.loads((out / "summary.json").read_text()), out


def recovered(summary, truth, max_half_width=0.15):
    for key, value in truth.items():
        row = summary["parameters"][key]
        lo, hi = row["ci95"]
        assert lo <= value <= hi, (key, value, row)
        assert (hi - lo) / 2 < max_half_width * row["value"], (key, row)
        assert row["identifiable"], (key, summary["non_identifiable"])


LUMPED = ROOT / "scenarios" / "lumped_3stage_y.yaml"


def test_lumped_boundary_recovered_with_every_file(tmp_path):
    truth = {"model.chain.0.stiffness": 1.5 * 337800.0, "model.chain.0.damping": 0.6 * 2000.0}
    meas = measure(LUMPED, [f"{k}={v}" for k, v in truth.items()], tmp_path / "m.csv")
    summary, out = calibrate(tmp_path, LUMPED, meas, ["model.chain.0.stiffness=1e5:1e6",
                                                      "model.chain.0.damping=500:5000"])
    recovered(summary, truth, 0.02)
    assert summary["parameters"]["model.chain.0.stiffness"]["scale"] == "log10"
    assert summary["objective"]["after"] < 0.05 * summary["objective"]["before"]
    for ch in summary["channels"]:  # the fit improves every channel as compare measures it
        assert ch["after"]["mean_abs_db_difference"] < ch["before"]["mean_abs_db_difference"]
        assert ch["after"]["frac"] > 0.99
    calibrated = yaml.safe_load((out / "scenario.yaml").read_text())
    got = calibrated["model"]["chain"][0]
    assert got["stiffness"] == summary["parameters"]["model.chain.0.stiffness"]["value"]
    assert calibrated["analysis"]["method"] == "sine_dwell"  # the scenario's own method
    assert main(["validate", str(out / "scenario.yaml")]) == 0
    assert (out / "calibration.png").stat().st_size > 1000
    with open(out / "evaluations.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == summary["search"]["evaluations"]


def test_plate_isolator_edges_and_damping_recovered(tmp_path):
    """The acceptance twin: edge K x1.5, C x0.6, plate damping x2, on a measured grid that
    resolves the modes (400 log-spaced lines; docs/calibrate.md on coarse grids)."""
    scen = ROOT / "scenarios" / "plate_elastic.yaml"
    grid = ["analysis.frequencies_hz={spacing: log, start_hz: 2.0, stop_hz: 200.0, count: 400}"]
    truth = {"model.plate.elastic.normal_stiffness": 1.5 * 340000.0,
             "model.plate.elastic.normal_damping": 0.6 * 2000.0,
             "model.plate.damping.ratio": 2 * 0.005}
    meas = measure(scen, [*grid, *(f"{k}={v}" for k, v in truth.items())], tmp_path / "m.csv")
    summary, _ = calibrate(tmp_path, scen, meas,
                           ["model.plate.elastic.normal_stiffness=1e5:1e6",
                            "model.plate.elastic.normal_damping=500:5000",
                            "model.plate.damping.ratio=0.001:0.05"], "--starts", "6")
    recovered(summary, truth)
    assert not summary["non_identifiable"]


def test_springs_in_series_are_reported_not_identifiable(tmp_path):
    """A 1 g link between two spring-dashpots of one time constant c / k, measured at the
    ground and the mass only: below the link's own mode (kHz) the data fix the series
    stiffness k1 k2 / (k1 + k2), not k1 and k2."""
    raw = {"name": "series", "model": {"kind": "lumped", "axis": "y", "chain": [
        {"name": "link", "mass": 0.001, "stiffness": 2.0e5, "damping": 100.0},
        {"name": "mass", "mass": 10.0, "stiffness": 1.0e5, "damping": 50.0}]},
        "analysis": {"method": "frequency_domain",
                     "frequencies_hz": {"spacing": "log", "start_hz": 1.0, "stop_hz": 100.0,
                                        "count": 200}}}
    scen = tmp_path / "series.yaml"
    scen.write_text(yaml.safe_dump(raw))
    meas = measure(scen, ["model.chain.0.stiffness=3.0e5", "model.chain.1.stiffness=1.5e5",
                          "model.chain.0.damping=150.0", "model.chain.1.damping=75.0"],
                   tmp_path / "m.csv", only={"transmissibility", "accel_mass"})
    summary, _ = calibrate(tmp_path, scen, meas, ["model.chain.0.stiffness=5e4:1e6",
                                                  "model.chain.1.stiffness=5e4:1e6"])
    names = {n for item in summary["non_identifiable"] for n in item["parameters"]}
    assert names == {"model.chain.0.stiffness", "model.chain.1.stiffness"}
    assert not any(row["identifiable"] for row in summary["parameters"].values())
    corr = summary["correlation"]["matrix"][0][1]
    assert corr < -0.95
    k1, k2 = (summary["parameters"][f"model.chain.{i}.stiffness"]["value"] for i in (0, 1))
    assert k1 * k2 / (k1 + k2) == pytest.approx(1.0e5, rel=0.01)  # what the data do fix


@pytest.mark.parametrize("objective", ["complex", "frac", "peak"])
def test_other_objectives_recover_a_stiffness(tmp_path, objective):
    scen = ROOT / "scenarios" / "lumped_1stage.yaml"
    meas = measure(scen, ["model.chain.0.stiffness=80000.0",
                          "analysis.frequencies_hz.count=300"], tmp_path / "m.csv")
    summary, _ = calibrate(tmp_path, scen, meas, ["model.chain.0.stiffness=2e4:2e5"],
                           "--objective", objective)
    assert summary["objective"]["kind"] == objective
    assert summary["parameters"]["model.chain.0.stiffness"]["value"] == \
        pytest.approx(80000.0, rel=0.02)


BAD = [
    # (what to change, message start)
    ("columns", "satsim calibrate: error: MEASURED "),
    ("band", "satsim calibrate: error: --band 300:400: holds fewer than 3 measured lines"),
    ("path", "satsim calibrate: error: --param model.chain.0.stifness=1e4:1e6: "
             "'model.chain.0.stifness' is not a field of the scenario"),
    ("outside", "satsim calibrate: error: --param model.chain.0.stiffness=1e3:1e4: the "
                "scenario's model.chain[0].stiffness = 56321 lies outside 1000:10000"),
    ("phase", "satsim calibrate: error: --objective complex: the measurement has no phase"),
    ("method", "satsim calibrate: error: analysis.method: 'run_up': calibrate fits"),
]


@pytest.mark.parametrize("what,message", BAD, ids=[b[0] for b in BAD])
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, capsys, what, message):
    scen = ROOT / "scenarios" / "lumped_1stage.yaml"
    meas = measure(scen, [], tmp_path / "m.csv",
                   columns={"transmissibility": "elsewhere", "accel_flywheel": "nowhere"}
                   if what == "columns" else None)
    if what == "phase":
        text = meas.read_text().splitlines()
        head = text[0].split(",")
        keep = [i for i, c in enumerate(head) if not c.endswith("_phase_deg")]
        meas.write_text("\n".join(",".join(r.split(",")[i] for i in keep) for r in text) + "\n")
    param = {"path": "model.chain.0.stifness=1e4:1e6",
             "outside": "model.chain.0.stiffness=1e3:1e4"}.get(what,
                                                               "model.chain.0.stiffness=1e4:1e6")
    if what == "method":
        scen = ROOT / "scenarios" / "isolator_runup.yaml"
    args = ["calibrate", str(scen), str(meas), "--param", param, "--out", str(tmp_path / "o"),
            "--quiet"]
    args += {"band": ["--band", "300:400"], "phase": ["--objective", "complex"]}.get(what, [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith(message), err
    assert len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "o").exists()


def test_an_evaluation_is_satsim_run_s_frf(tmp_path):
    """The fit's lean evaluation (build + linearised FRF at the lines) gives frf.csv's
    columns: the frequency-domain case of the same scenario, to round-off."""
    from satsim.calibrate.model import Objective, Problem
    from satsim.calibrate.params import parse_param
    from satsim.calibrate.targets import lines, match
    from satsim.modelgen import generate
    from satsim.scenario import load_raw, validate
    from satsim.simulation.plant import compile_plant

    meas = measure(LUMPED, [], tmp_path / "m.csv")
    raw = load_raw(LUMPED)
    plant = compile_plant(generate(validate(raw)))
    _, targets, _ = match(meas, plant, [r.name for r in plant.source.report_list()], None)
    problem = Problem.of(raw, [parse_param("model.chain.0.stiffness=1e5:1e6", raw)], targets,
                         lines(targets), Objective.LOG_MAGNITUDE)
    curves = problem.curves(problem.case(np.array([337800.0])))
    case = run_case(load_scenario(LUMPED, ["analysis.method=frequency_domain"]))
    for t, h in zip(targets, curves):
        want = case.frf.output(t.report).response
        np.testing.assert_allclose(h, want, rtol=1e-9, atol=0)


def test_stationary_is_a_step_under_a_tenth_of_the_standard_error():
    """On a linear least-squares problem (exact Jacobian A), the refinement's stop holds at
    the solution and within 0.1 standard error of it, not one standard error away, and
    leaves out a parameter pressed against its bound."""
    from satsim.calibrate.fit import STEP_OF_ERROR, stationary

    rng = np.random.default_rng(1)
    A = rng.standard_normal((200, 3))
    b = A @ np.array([0.4, 0.5, 0.6]) + 0.1 * rng.standard_normal(200)
    u = np.linalg.lstsq(A, b, rcond=None)[0]
    r = A @ u - b
    se = np.sqrt(np.diag(np.linalg.inv(A.T @ A)) * (r @ r) / (200 - 3))
    for j in range(3):
        for size, holds in ((0.5 * STEP_OF_ERROR, True), (2 * STEP_OF_ERROR, False),
                            (1.0, False)):
            x = u + size * se[j] * np.eye(3)[j]
            assert stationary(A, A @ x - b, x) is holds, (j, size)
    assert stationary(A, A @ u - b, u)
    # The least-squares point lies below 0 in its first coordinate: at the bound u = 0 the
    # step pushes outward and is left out, the others being at their optimum given it.
    b2 = A @ np.array([-0.3, 0.5, 0.6])
    u_b = np.concatenate([[0.0], np.linalg.lstsq(A[:, 1:], b2, rcond=None)[0]])
    assert stationary(A, A @ u_b - b2, u_b)


def test_an_evaluation_from_a_basis_of_another_size_starts_afresh(tmp_path):
    """A Krylov basis from a model with other DOFs (a parameter that changed the mesh) is
    not used: the evaluation equals the one made without it."""
    from satsim.calibrate.model import _RECENT, Objective, Problem
    from satsim.calibrate.params import parse_param
    from satsim.calibrate.targets import lines, match
    from satsim.modelgen import generate
    from satsim.scenario import load_raw, validate
    from satsim.simulation.plant import compile_plant

    scen = ROOT / "scenarios" / "plate_elastic.yaml"
    meas = measure(scen, [], tmp_path / "m.csv")
    raw = load_raw(scen)
    plant = compile_plant(generate(validate(raw)))
    _, targets, _ = match(meas, plant, [r.name for r in plant.source.report_list()], None)
    problem = Problem.of(raw, [parse_param("model.plate.damping.ratio=0.001:0.05", raw)],
                         targets, lines(targets), Objective.LOG_MAGNITUDE)
    fresh = problem.case(np.array([0.005])).h
    _RECENT.clear()
    other = np.linalg.qr(np.random.default_rng(0).standard_normal((plant.model.nv + 6, 4)))[0]
    np.testing.assert_array_equal(problem.case(np.array([0.005]), other).h, fresh)


def test_a_noise_free_measurement_gives_back_the_truth(tmp_path):
    """Without noise the fit does not stop short: the perturbed value to 1e-6 (its interval
    is then as wide as the file's 12 printed digits and least squares' own stop, and is not
    asked to hold it)."""
    meas = measure(LUMPED, ["model.chain.0.stiffness=510000"], tmp_path / "m.csv", noise=0.0)
    summary, _ = calibrate(tmp_path, LUMPED, meas, ["model.chain.0.stiffness=1e5:1e6"])
    row = summary["parameters"]["model.chain.0.stiffness"]
    assert row["value"] == pytest.approx(510000.0, rel=1e-6)
