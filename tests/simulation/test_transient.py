"""Residual transient per line, relative to the response: it flags the lines whose time-domain
value is off, and only those (issue 14, item 7). Oracle: the closed-form chain response."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import TRUST_THRESHOLD_DB
from satsim.cli import main
from satsim.pipeline.frf import run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import transient
from satsim.theory.chain import chain_response

#: A flagged line is off by at least the threshold less this (the dwell's estimate is an
#: upper bound; measured: within 10 dB of the true error on the lumped chains).
FLAG_MARGIN_DB = 15.0


def _error_db(case) -> tuple[np.ndarray, np.ndarray]:
    """(true error of the transmissibility in dB re the exact response, its transient_db)."""
    chain = case.scenario.model.chain
    exact = chain_response([s.mass for s in chain], [s.stiffness for s in chain],
                           [s.damping for s in chain], case.frf.freqs_hz)["transmissibility"]
    o = case.frf.output("transmissibility")
    return 20 * np.log10(np.abs(o.response - exact) / np.abs(exact)), o.transient_db


def _case(name: str, **analysis):
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    raw["analysis"].update(analysis)
    return run_case(validate(raw))


def test_geometric_residual():
    Y, c = 2.0 + 1.0j, 0.3 - 0.2j
    for q in (0.5, 0.1 * np.exp(0.7j), 0.8):
        seq = Y + c * q ** np.arange(5)
        got = transient.residual(seq)
        exact = abs(c * q**4)
        assert exact <= got <= exact * abs(1 - q) / (1 - abs(q)) * (1 + 1e-9), q
    assert transient.residual(np.full(5, Y)) == 0.0  # settled: nothing left
    rotating = Y + c * np.exp(0.9j * np.arange(5))  # undamped leakage: capped, not infinite
    d = abs(rotating[-1] - rotating[-2])
    assert transient.residual(rotating) == pytest.approx(d * transient.MAX_RATIO
                                                         / (1 - transient.MAX_RATIO))
    with pytest.raises(ValueError, match="need at least 3 windows, got 2"):
        transient.residual(np.ones(2))


def test_dwell_flags_the_lines_that_have_not_settled():
    """Started from rest with no settling and a 3-cycle window, the slow lines are off."""
    case = _case("lumped_2stage", frequencies_hz={"spacing": "log", "start_hz": 2.0,
                                                  "stop_hz": 200.0, "count": 30},
                 settle={"initial_state": "rest", "cycles": 0, "min_time_s": 0.0},
                 dwell={"cycles": 3, "min_time_s": 0.0})
    err, tr = _error_db(case)
    off, flagged = err > TRUST_THRESHOLD_DB, tr > TRUST_THRESHOLD_DB
    assert off.any() and not off.all()
    assert np.all(flagged[off]), "a line that is off went unflagged"
    assert np.all(err[flagged] > TRUST_THRESHOLD_DB - FLAG_MARGIN_DB), (err[flagged], tr[flagged])


@pytest.mark.parametrize("initial_state", ["rest", "linear_steady_state"])
def test_multisine_flags_what_is_left_in_the_last_period(initial_state):
    """Two periods of 0.2 s from rest leave transients on the 3-stage chain; from the linear
    periodic steady state nothing is left to flag."""
    case = _case("lumped_3stage_y", method="multisine",
                 frequencies_hz={"spacing": "linear", "start_hz": 5.0, "stop_hz": 200.0,
                                 "count": 40},
                 multisine={"resolution_hz": 5.0, "periods": 2},
                 settle={"initial_state": initial_state})
    err, tr = _error_db(case)
    off, flagged = err > TRUST_THRESHOLD_DB, tr > TRUST_THRESHOLD_DB
    assert np.all(flagged[off]), "a line that is off went unflagged"
    if initial_state == "rest":
        assert off.sum() > 5
    else:
        assert not flagged.any(), case.frf.freqs_hz[flagged]


def test_summary_and_table_flag_only_the_untrusted_lines(tmp_path):
    out = tmp_path / "run"
    assert main(["run", str(SCENARIOS / "lumped_2stage.yaml"), "--out", str(out), "--quiet",
                 "--set", "analysis.frequencies_hz=[2.0, 5.0, 50.0, 150.0]",
                 "--set", "analysis.settle={initial_state: rest, cycles: 0, min_time_s: 0.0}",
                 "--set", "analysis.dwell={cycles: 3, min_time_s: 0.0}"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    rt = summary["residual_transient"]
    assert rt["threshold_db_re_response"] == TRUST_THRESHOLD_DB
    with (out / "frf.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    column = {float(r["frequency_hz"]): float(r["transmissibility_transient_db"]) for r in rows}
    listed = {e["frequency_hz"]: e["transient_db_re_response"]
              for e in rt["untrusted_lines"]["transmissibility"]}
    assert listed == pytest.approx({f: v for f, v in column.items() if v > TRUST_THRESHOLD_DB})
    assert 0 < len(listed) < len(column)
    assert rt["worst_db_re_response"]["transmissibility"] == pytest.approx(max(column.values()))
    assert summary["units"]["transmissibility_transient_db"] == (
        "dB re |transmissibility| (residual transient)")
    assert "max_residual_transient_db" not in summary
