"""Studies and optimisation: optimiser vs brute-force grid, local vs Dask tables, bad files."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import ROOT, SCENARIOS

from satsim.analysis.frf import band_mean_db
from satsim.cli import main
from satsim.study import load_study
from satsim.study.backends import LocalBackend
from satsim.study.evaluate import Evaluator
from satsim.theory.chain import chain_natural_frequencies, chain_response

STUDIES = ROOT / "studies"

#: The test problem: 3-stage Y chain, minimise the 20-200 Hz mean transmissibility with the
#: boundary carrying plate and wheel at >= 12 Hz and the 5-20 Hz mean (the isolator
#: resonance band) at most +5 dB. Both constraints are smooth in the parameters, so the
#: problem has one optimum that a grid can resolve (a peak limit on the FRF grid makes a thin
#: feasible sliver instead: docs/study.md).
PROBLEM = {
    "name": "t_opt",
    "scenarios": {"y": str(SCENARIOS / "lumped_3stage_y.yaml")},
    "set": {"analysis.method": "frequency_domain",
            "analysis.frequencies_hz": {"spacing": "linear", "start_hz": 1.0,
                                        "stop_hz": 200.0, "count": 100}},
    "parameters": [
        {"name": "k_b", "path": "model.chain.0.stiffness",
         "range": {"start": 1.0e5, "stop": 1.0e6, "spacing": "log", "count": 21}},
        {"name": "c_b", "path": "model.chain.0.damping",
         "range": {"start": 500.0, "stop": 1.0e4, "spacing": "log", "count": 21}},
    ],
    "outputs": [
        {"name": "mean_t_db", "kind": "band_mean_db", "output": "transmissibility",
         "band_hz": [20.0, 200.0]},
        {"name": "low_t_db", "kind": "band_mean_db", "output": "transmissibility",
         "band_hz": [5.0, 20.0]},
        {"name": "peak_t_db", "kind": "peak_db", "output": "transmissibility"},
        {"name": "support_hz", "kind": "support_hz", "stage": "boundary"},
        {"name": "first_mode_hz", "kind": "mode_hz", "mode": 1},
    ],
    "objective": {"output": "mean_t_db"},
    "constraints": [{"output": "support_hz", "min": 12.0}, {"output": "low_t_db", "max": 5.0}],
    "optimizer": {"seed": 0, "popsize": 10, "maxiter": 60, "tol": 1.0e-3},
    "execution": {"workers": 1},
    "plot": False,
}


def write(tmp_path: Path, data: dict, name: str = "study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def test_outputs_match_the_chain_oracle():
    """One case's outputs against the closed-form chain (theory/chain.py) and the formulas."""
    study = load_study(STUDIES / "boundary_optimize_3stage_y.yaml")
    ev = Evaluator(scenarios={k: v.raw for k, v in study.scenarios.items()},
                   paths=study.paths(), outputs=tuple(study.spec.outputs))
    k, c = 250_000.0, 3000.0
    [case] = LocalBackend(1).run(ev, [(0, {"k_b": k, "c_b": c})])
    m, ks, cs = [18.3, 31.7, 8.0], [k, 3378239.0, 56321.0], [c, 10.0, 600.0]
    f = np.linspace(1.0, 200.0, 200)
    exact = chain_response(m, ks, cs, f)["transmissibility"]
    assert case.outputs["mean_t_db"] == pytest.approx(band_mean_db(f, exact, 20, 200), abs=1e-6)
    assert case.outputs["peak_t_db"] == pytest.approx(20 * np.log10(np.abs(exact).max()), abs=1e-6)
    modes = chain_natural_frequencies(m, ks)
    assert case.outputs["first_mode_hz"] == pytest.approx(modes[0], rel=1e-6)
    assert np.min(np.abs(modes - case.outputs["boundary_mode_hz"])) < 1e-6 * modes[0]
    assert case.outputs["support_hz"] == pytest.approx(math.sqrt(k / 58.0) / (2 * math.pi))


#: How far (in grid steps per parameter) the grid's best case may lie from the optimum. The
#: optimum sits on both constraints; the grid's best is the nearest grid point on their
#: feasible side: up to one step away in K_b, and in C_b one step plus the shift of the
#: constrained C_b over that K_b step (about one more: d log C / d log K ~ 1.2 here).
GRID_STEPS = 2.0


def test_optimum_matches_brute_force_grid(tmp_path, capsys):
    """The optimiser's answer vs the best feasible case of a 21 x 21 grid of the same
    objective and constraints: within the grid's resolution in place and value, no worse."""
    path = write(tmp_path, PROBLEM)
    assert main(["optimize", str(path), "--out", str(tmp_path / "opt"), "--quiet"]) == 0
    assert main(["study", str(path), "--out", str(tmp_path / "grid"), "--quiet"]) == 0
    capsys.readouterr()
    opt = json.loads((tmp_path / "opt" / "optimum.json").read_text())["optimum"]
    summary = json.loads((tmp_path / "grid" / "summary.json").read_text())
    grid = summary["best_feasible_case"]
    assert opt["feasible"] and grid is not None and summary["cases"] == 21 * 21
    for p in PROBLEM["parameters"]:
        r = p["range"]
        step = math.log10(r["stop"] / r["start"]) / (r["count"] - 1)  # decades
        off = abs(math.log10(opt["values"][p["name"]] / grid["values"][p["name"]]))
        assert off <= GRID_STEPS * step, (p["name"], opt["values"], grid["values"])
    # both constraints active at the optimum (without them K_b and C_b run to their lower ends)
    assert opt["outputs"]["support_hz"] == pytest.approx(12.0, abs=0.05)
    assert opt["outputs"]["low_t_db"] == pytest.approx(5.0, abs=0.05)
    # no worse than any grid case, and better by no more than the objective changes over
    # GRID_STEPS steps around the grid's best
    gap = grid["outputs"]["mean_t_db"] - opt["outputs"]["mean_t_db"]
    rows = (tmp_path / "grid" / "results.csv").read_text().splitlines()
    col = rows[0].split(",").index("mean_t_db")
    obj = np.array([float(r.split(",")[col]) for r in rows[1:]]).reshape(21, 21)
    i, j = divmod(grid["case"], 21)
    n = int(GRID_STEPS)
    near = obj[max(i - n, 0):i + n + 1, max(j - n, 0):j + n + 1]
    assert 0.0 <= gap <= np.max(np.abs(near - obj[i, j])), gap


def test_local_and_dask_give_identical_tables(tmp_path, capsys):
    """120 seeded random cases: the same table from the local process pool and from a Dask
    cluster on loopback that this test starts (cases are pure; rows ordered by case)."""
    distributed = pytest.importorskip("distributed")
    data = copy.deepcopy(PROBLEM)
    data["name"] = "t_random"
    data["set"]["analysis.frequencies_hz"]["count"] = 30
    data["parameters"].append({"name": "c_plate", "path": "model.chain.1.damping",
                               "range": {"start": 1.0, "stop": 100.0, "spacing": "log"}})
    data["sampling"] = {"kind": "random", "samples": 120, "seed": 3}
    data["execution"] = {"backend": "local", "workers": 2}
    data["plot"] = True
    path = write(tmp_path, data)
    assert main(["study", str(path), "--out", str(tmp_path / "local"), "--quiet"]) == 0
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        assert main(["study", str(path), "--out", str(tmp_path / "dask"), "--quiet",
                     "--address", cluster.scheduler_address]) == 0
    capsys.readouterr()
    local = (tmp_path / "local" / "results.csv").read_text()
    dask = (tmp_path / "dask" / "results.csv").read_text()
    assert local == dask
    assert len(local.splitlines()) == 121
    assert [r.split(",")[0] for r in local.splitlines()[1:]] == [str(i) for i in range(120)]
    pq = pytest.importorskip("pyarrow.parquet")
    assert pq.read_table(tmp_path / "local" / "results.parquet").equals(
        pq.read_table(tmp_path / "dask" / "results.parquet"))
    s_local, s_dask = (json.loads((tmp_path / d / "summary.json").read_text())
                       for d in ("local", "dask"))
    assert s_local["execution"]["backend"] == "local"
    assert s_dask["execution"] == {"backend": "dask", "address": cluster.scheduler_address,
                                   "workers": 2}
    assert (tmp_path / "local" / "scatter_mean_t_db.png").stat().st_size > 1000


def _set(data: dict, path: str, value) -> dict:
    data = copy.deepcopy(data)
    node = data
    parts = [int(p) if p.isdigit() else p for p in path.split("/")]
    for p in parts[:-1]:
        node = node[p]
    if value is _DELETE:
        del node[parts[-1]]
    else:
        node[parts[-1]] = value
    return data


_DELETE = object()

BAD_STUDIES = [
    # (command, change (key path with / separators, value), first line of the message)
    ("study", ("parameters/0/path", "model.chain.0.stifness"),
     ("parameters[0].path: 'model.chain.0.stifness' is not a field of scenario y: "
     "model.chain[0].stifness: unknown key; allowed keys here: name, mass, stiffness, damping")),
    ("study", ("parameters/0/path", "model.chain.7.stiffness"),
     ("parameters[0].path: 'model.chain.7.stiffness' is not a field of scenario y: "
     "model.chain is a list of 3 items; 7 is not an index into it")),
    ("study", ("parameters/0/path", {"q": "model.chain.0.stiffness"}),
     "parameters[0].path.q: 'q' is not a scenario of this study; allowed: y"),
    ("study", ("parameters/0/range", {"start": 1.0e6, "stop": 1.0e5, "count": 3}),
     "parameters[0].range.stop: empty range: stop (100000) must be > start (1e+06)"),
    ("study", ("parameters/0/range", _DELETE),
     "parameters[0].range: required field is missing (give range or values)"),
    ("study", ("parameters/0/range/count", _DELETE),
     "parameters[0].range.count: required field is missing (sampling.kind: grid)"),
    ("study", ("parameters/1", {"name": "c_b", "path": "model.chain.0.damping", "values": []}),
     "parameters[1].values: must have at least 1 item(s), got 0"),
    ("study", ("parameters/0/range", {"start": -1.0, "stop": 1.0e5, "count": 3}),
     ("parameters[0].range.start (k_b = -1.0): scenario y: model.chain[0].stiffness: -1.0 is "
     "out of range; allowed: > 0.0 (N/m)")),
    ("study", ("objective/output", "mean_tx"),
     ("objective.output: 'mean_tx' is not among the outputs; allowed: mean_t_db, low_t_db, "
     "peak_t_db, support_hz, first_mode_hz")),
    ("study", ("constraints/1/output", "peak"),
     ("constraints[1].output: 'peak' is not among the outputs; allowed: mean_t_db, low_t_db, "
     "peak_t_db, support_hz, first_mode_hz")),
    ("study", ("outputs/0/output", "transmisibility"),
     ("outputs[0].output: 'transmisibility' is not an output of scenario y; allowed: "
     "transmissibility, accel_boundary, accel_plate, accel_flywheel")),
    ("study", ("outputs/0/band_hz", [300.0, 400.0]),
     ("outputs[0].band_hz: [300, 400] Hz holds 0 of the frequencies of scenario y (1-200 Hz, "
     "100 lines); at least 2 needed")),
    ("study", ("outputs/0/kind", "band_mean_dB"),
     ("outputs[0].kind: 'band_mean_dB' is not allowed; allowed: 'band_mean_db', 'band_mean', "
     "'peak_db', 'peak_hz', 'mode_hz', 'support_hz', 'speed_map', 'value' or 'combine'")),
    ("study", ("outputs/3/stage", "boundry"),
     ("outputs[3].stage: 'boundry' is not a stage of scenario y; allowed: boundary, plate, "
     "flywheel")),
    ("study", ("outputs/2/mode", 2),
     ("outputs[2].mode: not used by kind: peak_db; keys for this kind: name, kind, output, "
     "scenario, band_hz")),
    ("study", ("paramters", []),
     ("paramters: unknown key; allowed keys here: name, description, scenarios, set, "
     "parameters, sampling, outputs, objective, constraints, optimizer, reference, verify, "
     "execution, plot")),
    ("study", ("sampling", {"kind": "random"}),
     "sampling.samples: required field is missing (sampling.kind: random)"),
    ("study", ("scenarios/y", "nope.yaml"),
     "scenarios.y: {tmp}/nope.yaml: cannot read scenario file (No such file or directory)"),
    ("study", ("set/analysis.method", "run_up"),
     ("scenarios.y: analysis.method: 'run_up' is not supported in studies; allowed: "
     "'sine_dwell', 'frequency_domain', 'multisine' or 'speed_map'")),
    ("study", ("execution", {"backend": "ray"}),
     "execution.backend: 'ray' is not allowed; allowed: 'local' or 'dask'"),
    ("study", ("execution", {"backend": "local", "address": "tcp://127.0.0.1:8786"}),
     "execution.address: only used with backend: dask"),
    ("study", ("execution", {"workers": 0}),
     "execution.workers: 0 is out of range; allowed: >= 1"),
    ("study", ("outputs/4", {"name": "worst", "kind": "combine", "of": ["nope"], "how": "max"}),
     ("outputs[4].of: 'nope' not among the outputs before it; allowed: mean_t_db, low_t_db, "
     "peak_t_db, support_hz")),
    ("optimize", ("objective", _DELETE),
     "objective: required field is missing (satsim optimize needs one)"),
    ("optimize", ("parameters/1", {"name": "c_b", "path": "model.chain.0.damping",
                                   "values": [100.0, 1000.0]}),
     ("parameters[1].range: required field is missing (satsim optimize searches a range "
     "{start, stop, spacing}, not values)")),
    ("optimize", ("reference", {"values": {"k_b": 340000.0}}),
     "reference.values: missing parameter(s) c_b"),
]


@pytest.mark.parametrize("command,change,message", BAD_STUDIES,
                         ids=[f"{c}-{ch[0]}" for c, ch, _ in BAD_STUDIES])
def test_bad_study_fails_before_any_case(tmp_path, capsys, command, change, message):
    path = write(tmp_path, _set(PROBLEM, *change))
    out = tmp_path / "runs" / "x"
    assert main([command, str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    message = message.replace("{tmp}", str(tmp_path))
    assert err.startswith(f"satsim {command}: error: {message}\n"), err
    assert not (tmp_path / "runs").exists()


@pytest.mark.parametrize("path", sorted(STUDIES.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_study_files_check(path):
    raw = yaml.safe_load(path.read_text())
    study = load_study(path, purpose="optimize" if "objective" in raw else "study")
    assert study.spec.name == path.stem
