"""Every shipped scenario runs end to end (shortened) and writes the promised files."""

from __future__ import annotations

import csv
import json

import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import TRUST_THRESHOLD_DB
from satsim.cli import main
from satsim.scenario import load_scenario

ALL = sorted(SCENARIOS.glob("*.yaml"))


RUNUP_FILES = ("model.xml", "runup.csv", "summary.json", "scenario.yaml")
SPEED_MAP_FILES = ("model.xml", "speed_map.csv", "summary.json", "scenario.yaml")


def shortened(path):
    """Overrides that keep a run short: two frequencies, short settle and dwell (a run-up:
    a 0.6 s profile, 0.1 s settling)."""
    scenario = load_scenario(path)
    extra = []
    if scenario.model.kind == "cube":
        extra = ["--set", "model.cube.cells=5"]  # the shipped cells are for the main job
    elif getattr(scenario.model, "plate", None) is not None:  # the shipped 12-24 cells are for the FRFs
        extra = ["--set", "model.plate.cells=6", "--set", "model.plate.mesh=null"]
    if scenario.analysis.method == "run_up":
        return ["--set", "analysis.run_up.profile.duration_s=0.6",
                "--set", "analysis.settle.min_time_s=0.1", *extra]
    if scenario.analysis.method == "speed_map":
        return ["--set", "analysis.speed_map.count=4", *extra]
    hi = min(150.0, 1.0 / (25 * scenario.analysis.timestep_s))
    # 40 Hz keeps the longest dwell at 0.125 s (the plate scenarios step at 8e-6 s).
    return ["--set", f"analysis.frequencies_hz=[40.0, {hi}]",
            "--set", "analysis.settle={cycles: 2, min_time_s: 0.0}",
            "--set", "analysis.dwell={cycles: 3, min_time_s: 0.0}",
            "--set", "analysis.multisine={resolution_hz: 10.0, periods: 2}", *extra]


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_shortened_run(tmp_path, path, capsys):
    out = tmp_path / "run"
    assert main(["run", str(path), "--out", str(out), "--quiet", *shortened(path)]) == 0
    # `generate` writes the model the run stepped, byte for byte (run-ups: motor, servo
    # and load actuators included; studies: the first case).
    generated = tmp_path / "generated" / "model.xml"
    assert main(["generate", str(path), "--out", str(generated), *shortened(path)]) == 0
    assert generated.read_bytes() == (out / "model.xml").read_bytes()
    scenario = load_scenario(path)
    if scenario.analysis.method == "run_up":
        for name in RUNUP_FILES:
            assert (out / name).is_file(), name
        summary = json.loads((out / "summary.json").read_text())
        assert summary["scenario"] == scenario.name and summary["method"] == "run_up"
        header = (out / "runup.csv").read_text().splitlines()[0].split(",")
        assert set(header) <= set(summary["units"])
        if scenario.outputs.plot:
            assert (out / "runup_orders.png").stat().st_size > 1000
        log = scenario.outputs.log
        assert (out / "log.mcap").is_file() == log.mcap
        assert (out / "recording.rrd").is_file() == log.rerun
        assert not list(tmp_path.glob(".run.*")), "scratch folder left behind"
        return
    if scenario.analysis.method == "speed_map":
        for name in SPEED_MAP_FILES:
            assert (out / name).is_file(), name
        summary = json.loads((out / "summary.json").read_text())
        assert summary["scenario"] == scenario.name and summary["method"] == "speed_map"
        header = (out / "speed_map.csv").read_text().splitlines()[0].split(",")
        assert set(header) <= set(summary["units"])
        for name in summary["files"]["plots"] if scenario.outputs.plot else ():
            assert (out / name).stat().st_size > 1000
        assert not list(tmp_path.glob(".run.*")), "scratch folder left behind"
        return
    for name in ("model.xml", "frf.csv", "summary.json", "scenario.yaml"):
        assert (out / name).is_file(), name
    if scenario.outputs.plot:
        assert (out / "frf.png").stat().st_size > 1000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == scenario.name
    with (out / "frf.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    header = list(rows[0])
    assert header[0] == "frequency_hz"
    ncases = 1 if scenario.study is None else len(scenario.study.values)
    assert len(rows) == 2 * ncases
    for col in header[1:]:
        if col.endswith(("_mag", "_db", "_phase_deg")):
            assert col in summary["units"], col
    if scenario.study is None:
        assert "natural_frequencies_hz" in summary and "peaks" in summary
    else:
        assert header[-1] == scenario.study.parameter
        assert len(summary["cases"]) == ncases
    if scenario.model.kind == "lumped":
        assert "max_abs_error_db_vs_exact" in summary
        assert "transmissibility_exact_db" in header
    assert not list(tmp_path.glob(".run.*")), "scratch folder left behind"


def test_summary_of_full_2stage_run(tmp_path):
    """The acceptance run: peaks near the two modes, error vs exact reported and small."""
    out = tmp_path / "run"
    assert main(["run", str(SCENARIOS / "lumped_2stage.yaml"), "--out", str(out), "--quiet",
                 "--set", "analysis.frequencies_hz={spacing: log, start_hz: 5, stop_hz: 100, "
                 "count: 40}"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["max_abs_error_db_vs_exact"]["transmissibility"] < 0.1
    peaks = [p["frequency_hz"] for p in summary["peaks"]["transmissibility"]]
    # Exact peak frequencies of this chain lie within one grid step of the modes.
    assert any(abs(p - 52.4) < 52.4 * 0.08 for p in peaks), peaks
    transient = summary["residual_transient"]
    assert transient["threshold_db_re_response"] == TRUST_THRESHOLD_DB
    assert transient["untrusted_lines"] == {}
    assert transient["worst_db_re_response"]["transmissibility"] < TRUST_THRESHOLD_DB


def test_frequency_domain_method(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(SCENARIOS / "lumped_3stage_y.yaml"), "--out", str(out), "--quiet",
                 "--set", "analysis.method=frequency_domain"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["method"] == "frequency_domain"
    assert summary["max_abs_error_db_vs_exact"]["transmissibility"] < 1e-6
