"""``calibrate``: scenario + measured FRF + parameter ranges -> the fitted scenario values,
their statistics and the files of ``report`` (see docs/calibrate.md)."""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from satsim.calibrate import fit, report
from satsim.calibrate.model import OBJECTIVE_TEXT, Objective, Problem, residuals
from satsim.calibrate.params import Param, parse_band, parse_param, with_values
from satsim.calibrate.targets import lines, match
from satsim.errors import ScenarioError
from satsim.modelgen import generate
from satsim.outputs.provenance import version_keys, versions
from satsim.outputs.run_folder import atomic_directory, write_summary
from satsim.scenario.load import load_raw, validate
from satsim.simulation.plant import compile_plant

#: Latin-hypercube starts per parameter when ``starts`` is not given (at least 8).
STARTS_PER_PARAMETER = 2


def _params(texts: list[str], raw: dict) -> list[Param]:
    if not texts:
        raise ScenarioError("--param: required; give KEY=LO:HI at least once")
    params = [parse_param(t, raw) for t in texts]
    paths = [p.path for p in params]
    twice = sorted({p for p in paths if paths.count(p) > 1})
    if twice:
        raise ScenarioError(f"--param: {', '.join(twice)} given more than once")
    return params


def _base(scenario_path: Path, overrides: list[str]) -> tuple[dict, Any]:
    raw = load_raw(scenario_path, overrides)
    scenario = validate(raw, source=str(scenario_path))
    rules = scenario.analysis.rules
    if not rules.frf or rules.wheels:
        raise ScenarioError(f"analysis.method: {scenario.analysis.method!r}: calibrate fits the "
                            "unit-force FRF of the linearised model; allowed: a scenario of "
                            "'sine_dwell', 'frequency_domain' or 'multisine'")
    return raw, scenario


def _check_objective(objective: Objective, targets: list) -> None:
    if objective is Objective.COMPLEX and not all(t.has_phase for t in targets):
        missing = [t.label for t in targets if not t.has_phase]
        raise ScenarioError(f"--objective complex: the measurement has no phase for "
                            f"{', '.join(missing[:4])}; allowed without phase: logmag, frac, "
                            f"peak")


def calibrate(scenario_path: Path, measured: Path, param_texts: list[str], out: Path, *,
              band: str | None = None, objective: str = Objective.LOG_MAGNITUDE.value,
              starts: int | None = None, seed: int = 0, workers: int | None = None,
              overrides: list[str] | tuple[str, ...] = (),
              progress: Callable[[str, int | None], Callable[[int], None]] | None = None
              ) -> dict[str, Any]:
    """Fit ``param_texts`` (``KEY=LO:HI`` each) of the scenario to the measured FRF file and
    write ``out`` (atomic: nothing is written unless everything is); returns summary.json.

    ``progress(stage, total)`` -> a callback taking evaluation counts (a progress bar).

    Raises:
      ScenarioError, DataFileError: bad input, each naming its field or file, before any
        evaluation (exit 2).
    """
    t0 = time.perf_counter()
    try:
        obj = Objective(objective)
    except ValueError:
        raise ScenarioError(f"--objective {objective}: not allowed; allowed: "
                            f"{', '.join(o.value for o in Objective)}") from None
    raw, scenario = _base(Path(scenario_path), list(overrides))
    params = _params(list(param_texts), raw)
    limits = parse_band(band)
    plant = compile_plant(generate(scenario))
    fmt, targets, unmatched = match(Path(measured), plant,
                                    [r.name for r in plant.source.report_list()], limits)
    _check_objective(obj, targets)
    problem = Problem.of(raw, params, targets, lines(targets), obj)
    initial = np.array([p.initial for p in params])
    before = problem.curves(problem.case(initial))  # the scenario's own FRF: "before"
    r0 = residuals(obj, targets, before)
    if len(r0) == 0:
        raise ScenarioError("--objective peak: the measured channels have no prominent peak "
                            "in the band; allowed: logmag, complex, frac")
    n_starts = starts if starts is not None else max(8, STARTS_PER_PARAMETER * len(params))
    workers = min(workers or os.cpu_count() or 1, n_starts + 1)
    bar = (progress or (lambda stage, total: (lambda n: None)))("evaluations", None)
    ev = fit.Evaluator(problem, workers, bar)
    try:
        found = fit.search(ev, n_starts, seed, initial=r0)
    finally:
        ev.close()
    st = fit.statistics(found, problem.params)
    after = problem.curves(found.case)
    summary = {
        "scenario": scenario.name, "measured": str(measured), "format": fmt,
        **version_keys(), "versions": versions("scipy"),
        "band_hz": [float(problem.freqs_hz[0]), float(problem.freqs_hz[-1])],
        "objective": {"kind": obj.value, "residual": OBJECTIVE_TEXT[obj],
                      "before": float(r0 @ r0), "after": float(found.residuals @ found.residuals)},
        "parameters": report.parameter_table(problem.params, found, st),
        "correlation": {"parameters": [p.path for p in params],
                        "matrix": st.correlation.tolist() if st.correlation is not None
                        else None},
        "singular_values_relative": st.singular.tolist(),
        "non_identifiable": report.identifiability(problem.params, st),
        "residuals": {"count": len(found.residuals), "dof": st.dof,
                      "variance": st.sigma2},
        "channels": [{"channel": t.label, "lines": len(t.freqs_hz), "phase_used": t.has_phase,
                      "before": report.channel_metrics(t, h0),
                      "after": report.channel_metrics(t, h1)}
                     for t, h0, h1 in zip(targets, before, after)],
        "unmatched_measured": unmatched,
        "search": {"starts": n_starts, "seed": seed, "workers": workers,
                   "evaluations": len(ev.log.rows), "best_start": found.start.tolist(),
                   "refinement": found.message},
        "definitions": _DEFINITIONS,
        "files": ["summary.json", "scenario.yaml", "calibration.png", "evaluations.csv"],
    }
    calibrated = with_values(raw, params, found.values)
    with atomic_directory(Path(out)) as tmp:
        (tmp / "scenario.yaml").write_text(yaml.safe_dump(calibrated, sort_keys=False))
        report.write_evaluations(tmp / "evaluations.csv", problem.params, ev.log)
        report.plot(tmp / "calibration.png", targets, before, after,
                    f"{scenario.name} calibrated to {Path(measured).name}")
        summary["wall_time_s"] = time.perf_counter() - t0
        write_summary(tmp / "summary.json", summary)
    return summary


_DEFINITIONS = {
    "ci95": "95 % interval from the local Jacobian J at the optimum and the residual variance "
            "s^2 = sum r^2 / (residuals - parameters): cov = s^2 (J^T J)^-1 in the fitted "
            "coordinate (log10 of the value for a range spanning a decade or more, else the "
            "value), t-quantile 0.975; assumes independent residuals of equal variance",
    "correlation": "cov_ij / sqrt(cov_ii cov_jj) of the estimates",
    "singular_values_relative": "singular values of J with unit-norm columns, over the largest; "
                                f"below {fit.NEAR_ZERO_SINGULAR:g} a combination is not "
                                "determined by the data",
    "frac": "as satsim compare: |sum conj(H_model) H_measured|^2 / (sum |H_model|^2 "
            "sum |H_measured|^2) on the measured lines",
    "mean_abs_db_difference": "as satsim compare: frequency-weighted mean of "
                              "|20 log10|H_model| - 20 log10|H_measured|| (dB)",
}
