"""Run a checked study or optimisation and write its output folder (atomically)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from satsim.errors import ScenarioError
from satsim.outputs.provenance import version_keys
from satsim.outputs.run_folder import atomic_directory
from satsim.study import plots
from satsim.study.backends import open_backend
from satsim.study.evaluate import Evaluator, Outcome
from satsim.study.load import Study, case_problems
from satsim.study.optimize import (
    FEASIBILITY_TOL,
    Optimum,
    best_outcome,
    evaluate_at,
    feasible,
    optimize,
)
from satsim.study.sampling import make_cases
from satsim.study.tables import case_rows, finite_or_none, write_tables

Progress = Callable[[int], None] | None


def prepare_cases(study: Study) -> list[dict[str, Any]]:
    """The study's cases, each validated on every scenario (ScenarioError naming the case)."""
    cases = make_cases(study.spec)
    paths = study.paths()
    for i, values in enumerate(cases):
        bad = case_problems(study.scenarios, paths, values)
        if bad:
            text = ", ".join(f"{k} = {v!r}" for k, v in values.items())
            raise ScenarioError([f"case {i} ({text}): {b}" for b in bad])
    return cases


def _common(study: Study, backend, wall_time_s: float) -> dict[str, Any]:
    spec = study.spec
    return {
        "study": spec.name,
        "description": spec.description,
        "source": str(study.source),
        "scenarios": {k: v.scenario.name for k, v in study.scenarios.items()},
        "parameters": [p.model_dump(exclude_none=True) for p in spec.parameters],
        "outputs": [{**o.model_dump(mode="json", exclude_none=True),
                     "unit": study.units[o.name]} for o in spec.outputs],
        "units": dict(study.units),
        "execution": backend.description,
        **version_keys(),
        "wall_time_s": round(wall_time_s, 3),
    }


def _outputs_json(outputs: dict[str, float]) -> dict[str, float | None]:
    return {k: finite_or_none(v) for k, v in outputs.items()}


def _goal(study: Study) -> dict[str, Any]:
    spec = study.spec
    return {"objective": spec.objective.model_dump(mode="json") if spec.objective else None,
            "constraints": [c.model_dump(exclude_none=True) for c in spec.constraints]}


def run_study(study: Study, cases: list[dict[str, Any]], out: Path, *,
              progress: Progress = None) -> dict[str, Any]:
    """Run every case and write ``out``: results.csv (.parquet), summary.json, study.yaml,
    plots. Returns the summary."""
    spec = study.spec
    keep = spec.plot and len(spec.parameters) == 1 and len(cases) <= plots.MAX_OVERLAY_CASES
    ev = Evaluator(scenarios={k: v.raw for k, v in study.scenarios.items()},
                   paths=study.paths(), outputs=tuple(spec.outputs), keep_frf=keep)
    t0 = time.perf_counter()
    with open_backend(study.spec.execution) as backend, atomic_directory(out) as tmp:
        outcomes = backend.run(ev, list(enumerate(cases)), progress)
        files = write_tables(tmp, "results", case_rows(outcomes))
        best = best_outcome(spec, outcomes) if spec.objective else None
        if best is not None and not feasible(spec.constraints, best):
            best = None  # no feasible case
        if spec.plot:
            files += plots.study_plots(tmp, study, outcomes, best)
        (tmp / "study.yaml").write_text(yaml.safe_dump(study.raw, sort_keys=False))
        summary = _common(study, backend, time.perf_counter() - t0)
        summary.update({
            "sampling": spec.sampling.model_dump(exclude_none=True),
            "cases": len(outcomes),
            "failed_cases": [o.index for o in outcomes if o.error],
            **(_goal(study) if spec.objective else {}),
            "best_feasible_case": None if best is None else {
                "case": best.index, "values": best.values, "outputs": _outputs_json(best.outputs)},
            "files": ["study.yaml", "summary.json", *files],
        })
        (tmp / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def _constraint_report(study: Study, outputs: dict[str, float]) -> list[dict[str, Any]]:
    return [{**c.model_dump(exclude_none=True), "value": finite_or_none(outputs[c.output]),
             "met": c.violation(outputs[c.output]) <= FEASIBILITY_TOL}
            for c in study.spec.constraints]


def _verify(study: Study, backend, points: dict[str, dict[str, Any]],
            progress: Progress = None) -> dict[str, Any]:
    """Run each verify scenario at the named points: {name: {point: outcome}}."""
    out: dict[str, Any] = {}
    for v in study.spec.verify:
        info = study.verify[v.name]
        ev = Evaluator(scenarios={v.name: info.raw},
                       paths={p: {v.name: path} for p, path in v.paths.items()},
                       outputs=tuple(v.outputs), keep_frf=True)
        labels = list(points)
        items = [(i, {p: points[lab][p] for p in v.paths}) for i, lab in enumerate(labels)]
        out[v.name] = dict(zip(labels, backend.run(ev, items, progress)))
    return out


def run_optimize(study: Study, out: Path, *, progress: Progress = None) -> dict[str, Any]:
    """Optimise and write ``out``: optimum.json, evaluations.csv (.parquet), study.yaml, plots.
    Returns the content of optimum.json."""
    spec = study.spec
    t0 = time.perf_counter()
    with open_backend(study.spec.execution) as backend, atomic_directory(out) as tmp:
        opt: Optimum = optimize(study, backend, progress)
        ref = spec.reference
        points = {"optimum": opt.values, **({"reference": dict(ref.values)} if ref else {})}
        at = dict(zip(points, evaluate_at(study, backend, list(points.values()), progress)))
        checks = _verify(study, backend, points, progress)
        hist_rows = case_rows(list(opt.history), index="evaluation")
        flags = [feasible(spec.constraints, o) for o in opt.history]
        for row, f in zip(hist_rows, flags):
            row["feasible"] = f
        files = write_tables(tmp, "evaluations", hist_rows)
        if spec.plot:
            best = opt.history[opt.best_index]
            if len(spec.parameters) >= 2:
                plots.search_plot(tmp / "search.png", study, opt.history, best, flags)
                files.append("search.png")
            files += _pair_plots(tmp, study, at, checks)
        (tmp / "study.yaml").write_text(yaml.safe_dump(study.raw, sort_keys=False))
        result = _common(study, backend, time.perf_counter() - t0)
        result.update({
            **_goal(study),
            "optimum": _point_json(study, at["optimum"]) | {"evaluation": opt.best_index},
            "reference": (_point_json(study, at["reference"]) | {"label": ref.label})
            if ref else None,
            "verify": {name: {
                "scenario": next(v.scenario for v in spec.verify if v.name == name),
                "units": dict(study.verify[name].units),
                **{lab: {"values": o.values, "outputs": _outputs_json(o.outputs),
                         **({"error": o.error} if o.error else {})} for lab, o in res.items()},
            } for name, res in checks.items()},
            "search": {"method": spec.optimizer.method, "seed": spec.optimizer.seed,
                       "evaluations": len(opt.history), "generations": opt.generations,
                       "de_message": opt.de_message, "polish_message": opt.polish_message},
            "files": ["study.yaml", "optimum.json", *files],
        })
        (tmp / "optimum.json").write_text(json.dumps(result, indent=2) + "\n")
    return result


def _point_json(study: Study, o: Outcome) -> dict[str, Any]:
    return {"values": o.values, "outputs": _outputs_json(o.outputs),
            "feasible": feasible(study.spec.constraints, o),
            "constraints": _constraint_report(study, o.outputs),
            **({"error": o.error} if o.error else {})}


def _pair_plots(folder: Path, study: Study, at: dict[str, Outcome],
                checks: dict[str, dict[str, Outcome]]) -> list[str]:
    """frf_<scenario>.png (and verify_<name>.png): optimum beside the reference."""
    ref_label = study.spec.reference.label if study.spec.reference else "reference"
    names = []

    def label(point: str) -> str:
        return "optimum" if point == "optimum" else ref_label

    groups = [(f"frf_{scen}.png", scen, at) for scen in study.spec.scenarios]
    groups += [(f"verify_{name}.png", name, res) for name, res in checks.items()]
    for file, scen, res in groups:
        curves = [(label(p), o.frf[scen]) for p, o in res.items()
                  if o.frf and scen in o.frf and o.frf[scen].outputs]
        if curves:
            plots.frf_pair(folder / file, curves, title=f"{study.spec.name}: {scen}")
            names.append(file)
    return names
