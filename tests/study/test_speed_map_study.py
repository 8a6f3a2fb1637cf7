"""Speed maps in studies: a speed_map output against the map's own table (computed here from
run_speed_map on the same case), a study run end to end through the CLI beside an FRF
scenario, and the refusals."""

from __future__ import annotations

import copy
import csv
import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ROOT, SCENARIOS

from satsim.analysis.speed_map import SpeedMapTable
from satsim.cli import main
from satsim.outputs.speed_map.files import COMBINATIONS
from satsim.pipeline.speed_map import run_speed_map
from satsim.scenario import load_raw, validate
from satsim.scenario.load import set_path
from satsim.study.spec import MapCombination

#: The same speed map run twice (the study's worker at one BLAS thread, the test at the
#: default): equal to rounding, which the peak refinement's bisection can carry to a
#: neighbouring point of a flat peak top (measured 4e-9).
SAME_MAP_RTOL = 1e-7
#: A tiny cube speed map: ~1-2 s a case.
TINY = {"model.cube.cells": 4, "analysis.speed_map.count": 5, "outputs.plot": False}
K_N = [2.0e5, 6.0e5]  # the cases' total plate-normal boundary stiffness (N/m)


def scenario_file(tmp_path: Path, name: str, base: str, changes: dict) -> str:
    raw = copy.deepcopy(load_raw(SCENARIOS / base))
    for key, value in changes.items():
        raw = set_path(raw, key, value)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return str(path)


def study(tmp_path: Path) -> dict:
    """Two cases of the tiny cube's speed map, with the 3-stage chain's FRF beside it (one
    parameter on both: keeps and overlays the chain's FRFs, the map has none)."""
    return {
        "name": "t_map",
        "scenarios": {
            "cube": scenario_file(tmp_path, "cube", "cube_elastic_speedmap.yaml", TINY),
            "y": scenario_file(tmp_path, "y", "lumped_3stage_y.yaml", {
                "analysis.method": "frequency_domain",
                "analysis.frequencies_hz": {"spacing": "linear", "start_hz": 1.0,
                                            "stop_hz": 200.0, "count": 50}}),
        },
        "parameters": [{"name": "k_n", "values": K_N,
                        "path": {"cube": "model.cube.elastic.normal_stiffness",
                                 "y": "model.chain.0.stiffness"}}],
        "outputs": [
            {"name": "worst", "kind": "speed_map", "scenario": "cube", "output": "accel_top"},
            {"name": "worst_mean", "kind": "speed_map", "scenario": "cube",
             "output": "accel_top", "over_speed": "mean"},
            {"name": "side_rss_phase_max", "kind": "speed_map", "scenario": "cube",
             "output": "accel_side", "combination": "rss_phase_max"},
            {"name": "larger", "kind": "combine", "of": ["worst", "side_rss_phase_max"],
             "how": "max"},
            {"name": "mean_t_db", "kind": "band_mean_db", "scenario": "y",
             "output": "transmissibility", "band_hz": [20.0, 200.0]},
        ],
        "objective": {"output": "worst"},
        "constraints": [{"output": "worst_mean", "max": 1.0}],
        "execution": {"workers": 1},
        "plot": True,
    }


def write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def mean_over_rpm(rpm: np.ndarray, values: np.ndarray) -> float:
    """Trapezoid mean over the speed range, written out."""
    return float(np.sum((values[1:] + values[:-1]) / 2 * np.diff(rpm)) / (rpm[-1] - rpm[0]))


def test_speed_map_outputs_equal_the_maps_own_tables(tmp_path, capsys):
    data = study(tmp_path)
    path = write(tmp_path, data)
    out = tmp_path / "run"
    assert main(["study", str(path), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    with (out / "results.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["case", "k_n", "worst", "worst_mean", "side_rss_phase_max",
                             "larger", "mean_t_db", "error"]
    base = load_raw(data["scenarios"]["cube"])
    for row, k_n in zip(rows, K_N):
        assert row["error"] == "" and float(row["k_n"]) == k_n
        smap = run_speed_map(validate(set_path(base, "model.cube.elastic.normal_stiffness",
                                               k_n)))
        rpm = smap.speeds_rpm[:, 0]
        top, side = smap.tables["accel_top"], smap.tables["accel_side"]
        expect = {"worst": top.worst.max(), "worst_mean": mean_over_rpm(rpm, top.worst),
                  "side_rss_phase_max": side.rss_phase_max.max()}
        expect["larger"] = max(expect["worst"], expect["side_rss_phase_max"])
        for name, value in expect.items():
            assert float(row[name]) == pytest.approx(value, rel=SAME_MAP_RTOL), name
    summary = json.loads((out / "summary.json").read_text())
    assert summary["units"] == {"worst": "m/s^2", "worst_mean": "m/s^2",
                                "side_rss_phase_max": "m/s^2", "larger": "m/s^2",
                                "mean_t_db": "dB re 1 N/N"}
    first = summary["outputs"][0]
    assert (first["combination"], first["over_speed"], first["unit"]) == ("worst", "max", "m/s^2")
    best = min(range(2), key=lambda i: float(rows[i]["worst"]))
    assert summary["best_feasible_case"]["case"] == best
    assert (out / "outputs.png").stat().st_size > 1000
    assert (out / "frf_y.png").exists() and not (out / "frf_cube.png").exists()


def test_optimize_the_shipped_study_on_a_tiny_cube(tmp_path, capsys):
    """studies/cube_speedmap_boundary.yaml on the tiny cube, one generation and a short
    polish: optimum.json and evaluations.csv carry the speed-map outputs and their unit, and
    the optimum is the best case the search ran."""
    data = yaml.safe_load((ROOT / "studies" / "cube_speedmap_boundary.yaml").read_text())
    data["scenarios"]["cube"] = str(SCENARIOS / "cube_elastic_speedmap.yaml")
    data["set"].update(TINY)
    data["optimizer"].update({"popsize": 2, "maxiter": 1, "polish_maxiter": 4})
    data["execution"] = {"workers": 1}
    data["plot"] = False
    out = tmp_path / "opt"
    assert main(["optimize", str(write(tmp_path, data)), "--out", str(out), "--quiet"]) == 0
    capsys.readouterr()
    result = json.loads((out / "optimum.json").read_text())
    assert result["units"] == {"worst": "rad", "worst_mean": "rad"}  # los_payload
    with (out / "evaluations.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["evaluation", "k_n", "c_n", "worst", "worst_mean", "error",
                             "feasible"]
    assert len(rows) == result["search"]["evaluations"] and not any(r["error"] for r in rows)
    # the CSV's text keeps 15 significant digits
    assert result["optimum"]["outputs"]["worst"] == pytest.approx(
        min(float(r["worst"]) for r in rows), rel=1e-13)
    # the optimum's outputs are the speed map's at its values, run here without the study
    raw = load_raw(data["scenarios"]["cube"])
    for path, value in {**data["set"],
                        "model.cube.elastic.normal_stiffness": result["optimum"]["values"]["k_n"],
                        "model.cube.elastic.normal_damping": result["optimum"]["values"]["c_n"],
                        }.items():
        raw = set_path(raw, path, value)
    smap = run_speed_map(validate(raw))
    los, rpm = smap.tables["los_payload"], smap.speeds_rpm[:, 0]
    assert result["optimum"]["outputs"]["worst"] == pytest.approx(los.worst.max(),
                                                                  rel=SAME_MAP_RTOL)
    assert result["optimum"]["outputs"]["worst_mean"] == pytest.approx(
        mean_over_rpm(rpm, los.worst), rel=SAME_MAP_RTOL)
    assert result["reference"]["values"] == {"k_n": 340000.0, "c_n": 2000.0}


def test_combinations_are_the_tables_columns():
    fields = {f.name for f in dataclasses.fields(SpeedMapTable)}
    assert [c.value for c in MapCombination] == list(COMBINATIONS)
    assert set(COMBINATIONS) <= fields


def _bad(tmp_path: Path, output: dict, scenario: str = "cube") -> dict:
    data = study(tmp_path)
    data["scenarios"] = {scenario: data["scenarios"][scenario]}
    data["parameters"][0]["path"] = data["parameters"][0]["path"][scenario]
    data["outputs"] = [{"name": "o", "kind": "speed_map", "output": "accel_top", **output}]
    data.pop("objective")
    data.pop("constraints")
    return data


BAD = [
    # (scenario, output fields, first line of the message)
    ("y", {}, ("outputs[0].kind: 'speed_map' needs a speed-map scenario (analysis.method: "
               "speed_map); scenario y is analysis.method: frequency_domain; allowed for it: "
               "band_mean_db, band_mean, peak_db, peak_hz, mode_hz, support_hz, combine")),
    ("cube", {"kind": "band_mean_db", "band_hz": [20.0, 200.0]},
     ("outputs[0].kind: 'band_mean_db' needs an FRF scenario (analysis.method: sine_dwell, "
      "frequency_domain, multisine); scenario cube is analysis.method: speed_map; allowed for "
      "it: speed_map, combine")),
    ("cube", {"kind": "mode_hz", "mode": 1, "output": None},
     ("outputs[0].kind: 'mode_hz' needs an FRF scenario (analysis.method: sine_dwell, "
      "frequency_domain, multisine); scenario cube is analysis.method: speed_map; allowed for "
      "it: speed_map, combine")),
    ("cube", {"output": "accel_tip"},
     ("outputs[0].output: 'accel_tip' is not a speed-map quantity of scenario cube; allowed: "
      "accel_top, accel_top_x, accel_top_y, accel_top_z, accel_side, accel_side_x, "
      "accel_side_y, accel_side_z, accel_payload, accel_payload_x, accel_payload_y, "
      "accel_payload_z, rate_payload_x, rate_payload_y, rate_payload_z, rot_payload, "
      "rot_payload_x, rot_payload_y, rot_payload_z, los_payload")),
    ("cube", {"combination": "worse"},
     ("outputs[0].combination: 'worse' is not allowed; allowed: 'worst', 'rss', "
      "'worst_any_phase', 'rss_phase_min' or 'rss_phase_max'")),
    ("cube", {"over_speed": "median"},
     "outputs[0].over_speed: 'median' is not allowed; allowed: 'max' or 'mean'"),
    ("cube", {"band_hz": [20.0, 200.0]},
     ("outputs[0].band_hz: not used by kind: speed_map; keys for this kind: name, kind, "
      "output, scenario, combination, over_speed")),
    ("cube", {"output": None}, "outputs[0].output: required field is missing (kind: speed_map)"),
]


@pytest.mark.parametrize("scenario,output,message", BAD,
                         ids=[f"{s}-{'-'.join(o) or 'kind'}" for s, o, _ in BAD])
def test_bad_speed_map_output_fails_before_any_case(tmp_path, capsys, scenario, output,
                                                    message):
    data = _bad(tmp_path, output, scenario)
    data["outputs"][0] = {k: v for k, v in data["outputs"][0].items() if v is not None}
    out = tmp_path / "runs" / "x"
    assert main(["study", str(write(tmp_path, data)), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"satsim study: error: {message}\n"), err
    assert not (tmp_path / "runs").exists()
