"""Scenario loading: every bad-input class gives one pinned message, exit code 2, no output."""

from __future__ import annotations

import json

import pytest
from conftest import SCENARIOS

from satsim.cli import main
from satsim.scenario.load import parse_override, set_path, split_path

BASE = SCENARIOS / "lumped_2stage.yaml"

BAD_INPUTS = [
    # (overrides, first line of the message)
    (["model.chain.0.mass=-1"], "model.chain[0].mass: -1 is out of range; allowed: > 0.0 (kg)"),
    (["model.chain.1.stiffness=0"],
     "model.chain[1].stiffness: 0 is out of range; allowed: > 0.0 (N/m)"),
    (["model.chain.0.damping=-3"],
     "model.chain[0].damping: -3 is out of range; allowed: >= 0.0 (N s/m)"),
    (["model.chain.0.mas=1"],
     "model.chain[0].mas: unknown key; allowed keys here: name, mass, stiffness, damping"),
    (["analysis.foo=1"],
     "analysis.foo: unknown key; allowed keys here: method, frequencies_hz, timestep_s, "
     "integrator, force_amplitude_n, settle, dwell, multisine, run_up, speed_map, threads"),
    (["model.chain.0.damping=x"], "model.chain[0].damping: expected a number, got str 'x'"),
    (["model.chain.0.mass='8'"], "model.chain[0].mass: expected a number, got str '8'"),
    (["analysis.threads=1.5"], "analysis.threads: expected an integer, got float 1.5"),
    (["model={kind: lumped}"], "model.chain: required field is missing"),
    (["model.chain=[]"], "model.chain: must have at least 1 item(s), got 0"),
    (["model.kind=beam"],
     "model.kind: 'beam' is not allowed; allowed: 'lumped', 'plate', 'isolator', 'cube'"),
    (["analysis.integrator=Verlet"],
     "analysis.integrator: 'Verlet' is not allowed; allowed: 'Euler', 'RK4', 'implicit', "
     "'implicitfast' or 'discrete'"),
    (["analysis.timestep_s=1e-3"],
     "analysis.frequencies_hz: frequency 200 Hz cannot be resolved with timestep_s = 0.001: "
     "allowed frequencies are <= 1/(20 * timestep_s) = 50 Hz; lower the frequency or the "
     "timestep"),
    (["analysis.frequencies_hz=[1, -5]"],
     "analysis.frequencies_hz[1]: -5 is out of range; allowed: > 0.0 (Hz)"),
    (["analysis.frequencies_hz={spacing: log, start_hz: 50, stop_hz: 5, count: 3}"],
     "analysis.frequencies_hz.stop_hz: stop_hz (5) must be >= start_hz (50)"),
    (["analysis.frequencies_hz=7"],
     "analysis.frequencies_hz: expected a list of frequencies in Hz or a grid {spacing: "
     "linear|log, start_hz, stop_hz, count} (got 7)"),
    (["model.chain.1.name=plate"],
     "model.chain: stage names must be unique; repeated: plate"),
    (["name=null"], "name: expected a string, got NoneType None"),
    (["model.chain.0.mass=.inf"], "model.chain[0].mass: inf is not allowed; allowed: a finite "
     "number (kg)"),
    (["model.chain.1.damping=.nan"], "model.chain[1].damping: nan is not allowed; allowed: a "
     "finite number (N s/m)"),
    (["model.chain.1.mass=1e-12", "allow_implausible=true"],  # past the range on purpose
     "model: MuJoCo cannot compile the generated model: mass and inertia of moving bodies must "
     "be larger than mjMINVAL (Element name 'flywheel', id 2, line 14); allowed: values that "
     "give every moving body a mass and inertia above mjMINVAL (1e-15) and finite geometry"),
    (["analysis.frequencies_hz=null"],
     "analysis.frequencies_hz: required field is missing for analysis.method 'sine_dwell'; "
     "allowed: a list of frequencies in Hz or a grid {spacing: linear|log, start_hz, stop_hz, "
     "count}"),
    (["analysis.timestep_s=1e-9"],
     "analysis.timestep_s: 1e-09 s makes the sine_dwell run 1.84e+11 time steps (every line's "
     "settling and dwell / timestep_s); allowed: at most 5e+07; raise timestep_s, shorten "
     "analysis.settle or analysis.dwell, or take fewer or higher frequencies"),
    (["excitation.kind=imbalance"],
     "excitation.kind: 'imbalance' drives run-ups and speed maps only; analysis.method "
     "'sine_dwell' drives unit forces; allowed: 'unit_force' (or analysis.method: 'run_up' or "
     "'speed_map')"),
    (["excitation.imbalance.dynamic_phase_deg=400"],
     "excitation.imbalance.dynamic_phase_deg: 400 is out of range; allowed: <= 360.0 (deg)"),
    (["excitation.imbalance.dynamic_phase_deg=[0, -361]"],
     "excitation.imbalance.dynamic_phase_deg[1]: -361 is out of range; allowed: >= -360.0 "
     "(deg)"),
    (["excitation.imbalance.dynamic_phase_deg=north"],
     "excitation.imbalance.dynamic_phase_deg: expected an angle in degrees (every wheel) or a "
     "list of angles, one per wheel in model order (got 'north')"),
    (["excitation.imbalance.dynamic_phase_deg=[0, x]"],
     "excitation.imbalance.dynamic_phase_deg[1]: expected a number, got str 'x'"),
    # 12 cells across sqrt(ab) of a 1 m x 1 cm strip: 120 bases along a, 12 x 0.1 / (sqrt(3)/2) = 1.39 rows along b.
    (["model={kind: plate, plate: {size: [1.0, 0.01], mass: 5.0, boundary: clamped, "
      "cells: 12}}"],
     "model.plate.size: a 1 x 0.01 m plate at cells 12 needs about [120, 1.39] "
     "near-equilateral cells; allowed: 2 to 200 along each side, i.e. a / b from 0.0278 to 48 "
     "at cells 12 (or change model.plate.cells)"),
]


@pytest.mark.parametrize("overrides,message", BAD_INPUTS)
@pytest.mark.parametrize("command", ["validate", "run"])
def test_bad_input_message_exit_code_and_no_output(tmp_path, capsys, overrides, message,
                                                   command):
    out = tmp_path / "runs" / "x"
    args = [command, str(BASE)] + [a for o in overrides for a in ("--set", o)]
    if command == "run":
        args += ["--out", str(out), "--quiet"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"satsim {command}: error: {message}\n"), err
    assert not (tmp_path / "runs").exists()


def test_missing_file_and_bad_yaml(tmp_path, capsys):
    assert main(["validate", str(tmp_path / "nope.yaml")]) == 2
    assert "nope.yaml: cannot read scenario file (No such file or directory)" in \
        capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [\n")
    assert main(["validate", str(bad)]) == 2
    assert "bad.yaml: not valid YAML" in capsys.readouterr().err


def test_set_parses_values_as_yaml():
    assert parse_override("model.chain=[{mass: 8, name: a}]") == (
        "model.chain", [{"mass": 8, "name": "a"}])
    assert parse_override("analysis.timestep_s=5e-5") == ("analysis.timestep_s", 5e-5)
    assert split_path("model.chain[0].mass") == ["model", "chain", 0, "mass"]
    assert set_path({"a": [{"b": 1}]}, "a.0.b", 2) == {"a": [{"b": 2}]}


def test_set_replaces_whole_chain(tmp_path, capsys):
    chain = "[{name: m, mass: 8, stiffness: 56321, damping: 600}]"
    assert main(["modes", str(BASE), "--json", "--set", f"model.chain={chain}"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert len(out["frequencies_hz"]) == 1
    assert out["frequencies_hz"][0] == pytest.approx(13.354, rel=1e-4)


def test_bad_study_value_names_the_case(capsys):
    scenario = SCENARIOS / "fig08b_3stage_cboundary.yaml"
    assert main(["validate", str(scenario), "--set", "study.values=[100, -1]"]) == 2
    assert ("study.values[1] (model.chain.0.damping = -1): model.chain[0].damping: -1 is out "
            "of range; allowed: >= 0.0 (N s/m)") in capsys.readouterr().err


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.name)
def test_every_shipped_scenario_validates(path, capsys):
    assert main(["validate", str(path)]) == 0
