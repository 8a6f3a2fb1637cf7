"""Run what validates: mutated shipped scenarios either fail validation with one line per
problem naming its key path (exit 2, nothing written), or run shortened to a result or a
one-line error (exit 3), never a traceback (issue 14, item 10).

The mutations (deleted keys, extreme, scaled and wrong-typed values, unknown keys) are a seeded
sample of every (scenario, key path, mutation) there is: QUOTAS of each kind, 50 in all, the
same on every run. A mutated scenario that validates is run shorter still than in
test_scenarios_run (``quick``: one line, two-cycle dwells, a 0.5 s run-up, the coarsest cube),
so its run takes seconds.
"""

from __future__ import annotations

import copy
import json
import math
import re
import signal
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from conftest import SCENARIOS

from satsim.cli import main
from satsim.scenario import load_scenario

#: How many mutations of each kind are tried (a seeded sample of each; 50 in all, sized to
#: keep the test within about 2 min on CI's 2-core machine).
QUOTAS = {"delete": 12, "extreme": 12, "scaled": 10, "wrong type": 10, "unknown key": 6}
SEED = 14
#: A mutated run still stepping after this long (an extreme but valid value, e.g. a huge
#: mesh) is stopped and counted as "ran" (it produced no error so far).
RUN_LIMIT_S = 5.0
#: Values tried on numeric leaves: zero, negative, huge, tiny, not finite.
EXTREMES = (0, -1, -1e-3, 1e12, 1e-12, math.inf, math.nan)
#: Factors tried on numeric leaves: far from the shipped value, often still valid.
SCALES = (1e-3, 1e3)
#: Values of the wrong type, tried on any leaf or section.
WRONG_TYPES = ("x", [1, 2], {"k": 1}, None, True)
UNKNOWN_KEY = "mutant_key"
#: A problem line: "<key path>: <message>", the key path a dotted YAML path with [i] indices
#: (a study case: "study.values[i] (<parameter> = <value>): <key path>: <message>").
PROBLEM = re.compile(r"^(?P<path>[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*|\[\d+\])*)"
                     r"( \([^)]*\))?: (?P<message>.+)$")


def _paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path in a parsed YAML mapping (sections and leaves)."""
    out = []
    items = node.items() if isinstance(node, dict) else (
        enumerate(node) if isinstance(node, list) else ())
    for key, value in items:
        out.append(prefix + (key,))
        out.extend(_paths(value, prefix + (key,)))
    return out


def _get(node: Any, path: tuple) -> Any:
    for key in path:
        node = node[key]
    return node


def _mutations(raw: dict) -> list[tuple[str, tuple, Any]]:
    """(kind, key path, new value) of every mutation of one scenario."""
    out = []
    for path in _paths(raw):
        value = _get(raw, path)
        if not isinstance(path[-1], int):
            out.append(("delete", path, None))
        if isinstance(value, bool) or not isinstance(value, int | float):
            pass
        else:
            out += [("extreme", path, v) for v in EXTREMES]
            out += [("scaled", path, type(value)(value * f)) for f in SCALES
                    if value * f != value]
        out += [("wrong type", path, v) for v in WRONG_TYPES if type(v) is not type(value)]
        if isinstance(value, dict):
            out.append(("unknown key", path + (UNKNOWN_KEY,), 1))
    out.append(("unknown key", (UNKNOWN_KEY,), 1))
    return out


def _apply(raw: dict, kind: str, path: tuple, value: Any) -> dict:
    data = copy.deepcopy(raw)
    parent = _get(data, path[:-1])
    if kind == "delete":
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    return data


def _sample() -> list[tuple[str, str, tuple, Any]]:
    """QUOTAS seeded picks of each kind among every (scenario, mutation)."""
    every: dict[str, list] = {kind: [] for kind in QUOTAS}
    for file in sorted(SCENARIOS.glob("*.yaml")):
        raw = yaml.safe_load(file.read_text())
        for kind, path, value in _mutations(raw):
            every[kind].append((file.name, kind, path, value))
    rng = np.random.default_rng(SEED)
    out = []
    for kind, quota in QUOTAS.items():
        picks = rng.choice(len(every[kind]), size=min(quota, len(every[kind])), replace=False)
        out += [every[kind][i] for i in sorted(picks)]
    return out


def quick(path: Path) -> list[str]:
    """Overrides for a run of seconds: one 40 Hz line, one settling and two fitted cycles (a
    multisine of 50 ms periods), a 0.5 s run-up after 0.1 s settling, a 4-cell cube."""
    scenario = load_scenario(path)
    sets = ["model.cube.cells=4"] if scenario.model.kind == "cube" else []
    if scenario.analysis.method == "run_up":
        sets += ["analysis.run_up.profile.duration_s=0.5", "analysis.settle.min_time_s=0.1"]
    else:
        sets += ["analysis.frequencies_hz=[40.0]",
                 "analysis.settle={cycles: 1, min_time_s: 0.0}",
                 "analysis.dwell={cycles: 2, min_time_s: 0.0}",
                 "analysis.multisine={resolution_hz: 20.0, periods: 2}"]
    return [a for s in sets for a in ("--set", s)]


def _label(case) -> str:
    name, kind, path, value = case
    where = ".".join(str(p) for p in path)
    return f"{Path(name).stem}:{kind}:{where}" + ("" if kind == "delete" else f"={value!r}")


class _TooLong(BaseException):
    """The run-time limit. Not an Exception: libraries that catch Exception and warn (rerun's
    logging did: "RerunWarning: Converting data ...: _TooLong()") must not swallow it and
    let a mutated run outlive the limit."""


def _alarm(_signum, _frame):
    raise _TooLong


def _one_line_errors(err: str, command: str) -> list[str]:
    """The problem lines of a refused command's stderr (the first after its prefix)."""
    lines = err.strip().splitlines()
    prefix = f"satsim {command}: error: "
    assert lines and lines[0].startswith(prefix), err
    return [lines[0].removeprefix(prefix), *lines[1:]]


CASES = _sample()


@pytest.mark.parametrize("case", CASES, ids=[_label(c) for c in CASES])
def test_mutated_scenario_is_refused_or_runs(tmp_path, capsys, record_property, case):
    name, kind, path, value = case
    raw = yaml.safe_load((SCENARIOS / name).read_text())
    file = tmp_path / name
    file.write_text(yaml.safe_dump(_apply(raw, kind, path, value), sort_keys=False))
    out = tmp_path / "out" / "run"
    code = main(["validate", str(file)])
    err = capsys.readouterr().err
    assert code in (0, 2), err
    if code == 2:
        for line in _one_line_errors(err, "validate"):
            m = PROBLEM.match(line) or re.match(rf"^{re.escape(str(file))}: .+$", line)
            assert m, f"problem line names no key path: {line!r}"
            if "out of range" in line:
                assert "allowed: " in line, line
        assert not (tmp_path / "out").exists()
        record_property("outcome", "refused by validate")
        return
    short = quick(file)
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.setitimer(signal.ITIMER_REAL, RUN_LIMIT_S)
    try:
        code = main(["run", str(file), "--out", str(out), "--quiet", *short])
    except _TooLong:  # still going, no error so far: an extreme but valid value
        # stopped from outside: nothing half-written is left (no run folder, no staging one)
        assert not out.exists(), f"an interrupted run left {out}"
        assert not (out.parent.exists() and list(out.parent.glob(".run.*"))), (
            "an interrupted run left its staging folder")
        record_property("outcome", f"stopped after {RUN_LIMIT_S:g} s, nothing written")
        return
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    err = capsys.readouterr().err
    assert code in (0, 2, 3), err
    assert not list(out.parent.glob(".run.*")) if out.parent.exists() else True
    if code == 2:  # refused: validate must say so too for the same arguments (item 1)
        assert main(["validate", str(file), *short]) == 2, (
            f"run refused what validate accepted: {err}")
        assert not (tmp_path / "out").exists()
        record_property("outcome", "refused by run and validate (quick overrides)")
        return
    if code == 3:  # diverged: one line naming the DOF and the step
        assert len(_one_line_errors(err, "run")) == 1, err
        assert not (tmp_path / "out").exists()
        record_property("outcome", "diverged")
        return
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"]
    record_property("outcome", "ran")
