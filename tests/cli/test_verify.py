"""``satsim verify`` (issue 30): the quick run passes and writes its report; a broken input of one
case (its model, not its reference) fails that case and the command exits non-zero naming it;
every check's tolerance is the figure its claim's page states."""

from __future__ import annotations

import json
import re

import pytest
from conftest import ROOT

from satsim.cli import main
from satsim.verify import cases
from satsim.verify.cases import CASES

UNIT_TEXT = {"%": "{:g} %", "dB": "{:g} dB", "points": "{:g} points", "deg": "{:g}°"}


@pytest.fixture(scope="module")
def quick_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify") / "report"
    assert main(["verify", "--quick", "--out", str(out)]) == 0
    return out, json.loads((out / "verification.json").read_text())


def test_quick_run_passes_every_quick_case_and_writes_the_report(quick_report):
    out, report = quick_report
    assert report["passed"] and report["quick"]
    assert [c["case"] for c in report["cases"]] == [c.name for c in CASES if c.quick]
    for c in report["cases"]:
        assert c["checks"] and all(k["passed"] for k in c["checks"]), c
        assert (out / c["figure"]).stat().st_size > 10_000
    text = (out / "verification.md").read_text()
    assert "every check passed" in text and text.count("| pass |") == sum(
        len(c["checks"]) for c in report["cases"])


def test_a_broken_model_input_fails_its_case_and_names_it(tmp_path, capsys):
    """The plate 4 % heavier on the model side only: its modes fall ~2 %, past the 1 %."""
    out = tmp_path / "report"
    assert main(["verify", "--case", "plate_ss", "--set", "plate_ss:model.plate.mass=52.0",
                 "--out", str(out)]) == 1
    assert "satsim verify: failed: plate_ss" in capsys.readouterr().err
    report = json.loads((out / "verification.json").read_text())
    assert report["failed_cases"] == ["plate_ss"]
    measured = report["cases"][0]["checks"][0]["measured"]
    assert 2.0 < measured < 3.5  # sqrt(52 / 50) - 1 = 1.98 %, on top of the model's -0.8 %


def test_every_tolerance_is_the_figure_its_claim_states(quick_report):
    """Every check of this quick run and of the committed full report (every case): its
    tolerance appears, with its unit, on the page its claim names."""
    full = json.loads(REPORT.read_text())
    assert {c["case"] for c in full["cases"]} == {c.name for c in CASES}
    checks = [(k["name"], k["tolerance"], k["unit"], k["claim"])
              for report in (quick_report[1], full) for c in report["cases"]
              for k in c["checks"]]
    for name, tol, unit, claim in checks:
        page = (ROOT / claim.split(" (")[0]).read_text()
        assert UNIT_TEXT[unit].format(tol) in page, (name, tol, unit, claim)


REPORT = ROOT / "docs" / "verification" / "verification.json"
ROW = re.compile(r"^\| (top|side) plate centre \| ([0-9.]+) / ([0-9.]+) \| ([0-9.]+) / ([0-9.]+) "
                 r"\| −([0-9.]+) % / −([0-9.]+) % / −[0-9.]+ % \|$", re.MULTILINE)


def _agrees(printed: str, value: float) -> bool:
    """``printed`` is ``value`` rounded to the digits it shows."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    return abs(float(printed) - value) <= 0.5 * 10 ** -decimals + 1e-12


@pytest.mark.parametrize("page", ["README.md", "docs/results.md"])
def test_results_tables_are_the_committed_full_verification(page):
    """Every satsim and reference number of the results table is the committed full report's
    (docs/verification/, `satsim verify --out docs/verification`), whose every check passed,
    made with the installed MuJoCo."""
    import mujoco

    report = json.loads(REPORT.read_text())
    assert not report["quick"] and report["passed"]
    assert report["versions"]["mujoco"] == mujoco.__version__, "re-run the full verification"
    values = {v["name"]: v["value"] for c in report["cases"] for v in c["values"]}
    rows = ROW.findall((ROOT / page).read_text())
    assert [r[0] for r in rows] == ["top", "side"], page
    for s, rig, rig_ref, ela, ela_ref, red, red_ref in rows:
        pairs = [(rig, f"rigid {s} mean, satsim"), (rig_ref, f"rigid {s} mean, reference"),
                 (ela, f"elastic {s} mean, satsim"), (ela_ref, f"elastic {s} mean, reference"),
                 (red, f"{s} change elastic vs rigid, satsim"),
                 (red_ref, f"{s} change elastic vs rigid, reference")]
        for printed, name in pairs:
            value = abs(values[name])
            assert _agrees(printed, value), (page, name, printed, value)


MESH_ROW = re.compile(r"^\| (bare box, first 30 modes, (?:rigid|elastic) bottom|the four means "
                      r"above, with the wheel units) \| ([0-9.]+) % \| ([0-9.]+) % \| "
                      r"([0-9.]+) % \| ([0-9.]+) % \|$", re.MULTILINE)


def test_mesh_table_is_the_committed_full_verification():
    """README's table against the mesh (8 / 10 / 12 / 16 cells) is the committed report's."""
    report = json.loads(REPORT.read_text())
    values = {v["name"]: v["value"] for c in report["cases"] for v in c["values"]}
    rows = MESH_ROW.findall((ROOT / "README.md").read_text())
    assert len(rows) == 3, rows
    for label, *cells in rows:
        for c, printed in zip(cases.MESH_CELLS, cells):
            if label.startswith("bare box"):
                joint = "rigid" if "rigid" in label else "elastic"
                name = f"bare box, first 30 modes, {joint} bottom, {c} cells"
            else:
                name = f"the four means, {c} cells"
            assert _agrees(printed, values[name]), (name, printed, values[name])


JITTER_ROW = re.compile(
    r"^\| (top plate centre acceleration|side plate centre acceleration|payload acceleration|"
    r"payload line of sight) \| ([0-9.]+) (mm/s²|µrad)(?: \([0-9.]+″\))? at ([0-9]+) rpm \| "
    r"([0-9.]+) (?:mm/s²|µrad)(?: \([0-9.]+″\))? at ([0-9]+) rpm \| ([−+]?[0-9]+) % / "
    r"([−+]?[0-9]+) % \|$", re.MULTILINE)


def _signed(text: str) -> str:
    return text.replace("−", "-")


def test_jitter_table_is_the_committed_full_verification():
    """README's jitter-map table (worst case and its speed per bottom, the elastic-vs-rigid
    changes) is the committed report's."""
    report = json.loads(REPORT.read_text())
    values = {v["name"]: v["value"] for c in report["cases"] for v in c["values"]}
    rows = JITTER_ROW.findall((ROOT / "README.md").read_text())
    assert len(rows) == 4, rows
    for label, rig, unit, rig_rpm, ela, ela_rpm, worst, mean in rows:
        scale = 1e3 if unit == "mm/s²" else 1e6  # the table's mm/s^2 and urad, the report's SI
        pairs = [(rig, f"{label}, rigid bottom, worst case", scale),
                 (ela, f"{label}, elastic bottom, worst case", scale),
                 (rig_rpm, f"{label}, rigid bottom, worst speed", 1.0),
                 (ela_rpm, f"{label}, elastic bottom, worst speed", 1.0),
                 (_signed(worst), f"{label}, elastic vs rigid, worst", 1.0),
                 (_signed(mean), f"{label}, elastic vs rigid, mean over speed", 1.0)]
        for printed, name, factor in pairs:
            assert _agrees(printed, factor * values[name]), (name, printed, values[name])


PLATE_ROW = re.compile(r"^\| (X|Y|Z)(?: \(plate normal\))? \| (−[0-9.]+) dB \| (−[0-9.]+) dB \| "
                       r"(−[0-9.]+) dB \|$", re.MULTILINE)


def test_plate_isolator_table_is_the_committed_full_verification():
    report = json.loads(REPORT.read_text())
    values = {v["name"]: v["value"] for c in report["cases"] for v in c["values"]}
    rows = PLATE_ROW.findall((ROOT / "docs" / "results.md").read_text())
    assert [r[0] for r in rows] == ["Y", "X", "Z"], rows
    for axis, restrained, elastic, change in rows:
        for printed, name in ((restrained, f"{axis} mean transmissibility 30-200 Hz, restrained"),
                              (elastic, f"{axis} mean transmissibility 30-200 Hz, elastic"),
                              (change, f"{axis} change elastic vs restrained")):
            assert _agrees(_signed(printed), values[name]), (name, printed, values[name])
