"""A new analysis method is one module plus its registry line (``toy_static``): ``satsim
validate``, ``run``, ``generate`` and ``study`` accept it with no other file changed, and its
numbers are the closed form of a lumped chain under a static force at its top: every spring
carries the whole force, so each slide joint (relative to the stage below) moves F / k_i."""

from __future__ import annotations

import csv
import json

import pytest
import yaml
from conftest import ROOT

from satsim.cli import main
from satsim.methods import method_of, register, unregister

CHAIN = [{"name": "plate", "mass": 31.7, "stiffness": 3.2e6, "damping": 10.0},
         {"name": "flywheel", "mass": 8.0, "stiffness": 5.0e4, "damping": 600.0}]
FORCE_N = 7.5


@pytest.fixture
def toy():
    import toy_static

    register(toy_static.METHOD)
    yield toy_static
    unregister("static_deflection")


def _scenario(tmp_path, **analysis):
    raw = {"name": "toy_static", "model": {"kind": "lumped", "axis": "y", "chain": CHAIN},
           "analysis": {"method": "static_deflection", "static_deflection":
                        {"force_n": FORCE_N}, **analysis}}
    path = tmp_path / "toy.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    return path


def test_validate_and_generate_accept_the_toy_method(toy, tmp_path, capsys):
    path = _scenario(tmp_path)
    assert main(["validate", str(path)]) == 0
    assert f"static deflection under {FORCE_N:g} N per input" in capsys.readouterr().out
    assert main(["generate", str(path), "--out", str(tmp_path / "m.xml")]) == 0
    assert (tmp_path / "m.xml").read_text().startswith("<mujoco")


def test_the_toy_method_s_own_section_is_checked(toy, tmp_path, capsys):
    path = _scenario(tmp_path)
    assert main(["validate", str(path), "--set",
                 "analysis.static_deflection.force_n=-1"]) == 2
    err = capsys.readouterr().err
    assert "analysis.static_deflection.force_n: Input should be greater than 0" in err, err
    assert main(["validate", str(path), "--set", "analysis.static_deflectio.force_n=1"]) == 2
    err = capsys.readouterr().err
    assert "analysis.static_deflectio: unknown key; allowed keys here:" in err, err
    assert "static_deflection" in err


def test_without_its_registry_line_the_method_is_unknown(tmp_path, capsys):
    path = _scenario(tmp_path)
    assert main(["validate", str(path)]) == 2
    assert "analysis.method: 'static_deflection' is not allowed; allowed: 'sine_dwell'" \
        in capsys.readouterr().err


def test_run_writes_the_toy_products_with_the_closed_form(toy, tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(_scenario(tmp_path)), "--out", str(out), "--quiet"]) == 0
    assert {p.name for p in out.iterdir()} >= {"scenario.yaml", "model.xml", "summary.json",
                                                "deflection.csv"}
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "deflection.csv") as fh:
        rows = {r["quantity"]: float(r["deflection_m"]) for r in csv.DictReader(fh)}
    for stage in CHAIN:  # independent reference: F / k_i, to the linearisation's differencing
        key = f"deflection_{stage['name']}_slide"
        assert rows[key] == pytest.approx(FORCE_N / stage["stiffness"], rel=1e-6)
        assert summary["deflection_m"][key] == rows[key]


def test_study_runs_the_toy_method_on_its_workers(toy, tmp_path):
    scenario = _scenario(tmp_path)
    values = [2.0e4, 8.0e4]
    study = {"name": "toy_study", "scenarios": {"toy": str(scenario)},
             "parameters": [{"name": "k_top", "path": "model.chain.1.stiffness",
                             "values": values}],
             "outputs": [{"name": "x_top", "kind": "value",
                          "output": "deflection_flywheel_slide"},
                         {"name": "x_plate", "kind": "value",
                          "output": "deflection_plate_slide"}],
             "execution": {"workers": 2}}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    out = tmp_path / "study"
    assert main(["study", str(path), "--out", str(out), "--quiet"]) == 0
    with open(out / "results.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [float(r["k_top"]) for r in rows] == values
    for r, k in zip(rows, values):  # the fresh worker processes found the method too
        assert float(r["x_top"]) == pytest.approx(FORCE_N / k, rel=1e-6)
        assert float(r["x_plate"]) == pytest.approx(FORCE_N / CHAIN[0]["stiffness"], rel=1e-6)


def test_a_study_output_the_method_does_not_report_is_refused(toy, tmp_path, capsys):
    study = {"name": "toy_study", "scenarios": {"toy": str(_scenario(tmp_path))},
             "parameters": [{"name": "k_top", "path": "model.chain.1.stiffness",
                             "values": [1e4]}],
             "outputs": [{"name": "m", "kind": "band_mean_db", "output": "transmissibility",
                          "band_hz": [1.0, 10.0]}]}
    path = tmp_path / "study.yaml"
    path.write_text(yaml.safe_dump(study, sort_keys=False))
    assert main(["study", str(path), "--out", str(tmp_path / "s")]) == 2
    err = capsys.readouterr().err
    assert ("outputs[0].kind: 'band_mean_db' needs an FRF scenario (analysis.method: "
            "sine_dwell, frequency_domain, multisine); scenario toy is analysis.method: "
            "static_deflection; allowed for it: support_hz, value, combine") in err, err
    assert not (tmp_path / "s").exists()


def test_every_shipped_scenario_s_method_is_registered():
    for path in sorted((ROOT / "scenarios").glob("*.yaml")):
        name = yaml.safe_load(path.read_text())["analysis"].get("method", "sine_dwell")
        assert method_of(name).name == name
