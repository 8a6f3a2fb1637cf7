"""One case: parameter values -> scenarios -> runs (each scenario's analysis method) -> the
study's outputs (a pure function)."""

from __future__ import annotations

import dataclasses
import importlib
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from satsim.analysis.frf import SweepFrf, band_mean, band_mean_db
from satsim.analysis.runup import mean_over_speed
from satsim.errors import SatsimError
from satsim.methods import method_of
from satsim.outputs.speed_map.files import map_speed
from satsim.pipeline.frf import CaseResult
from satsim.pipeline.speed_map import SpeedMapResult
from satsim.scenario.load import set_path, validate
from satsim.scenario.schema import LumpedModel, Scenario
from satsim.simulation.threads import one_thread
from satsim.study.spec import CombineHow, MapCombination, OutputDef, OutputKind, OverSpeed

#: Modes below this (rigid-body modes, a free wheel's spin) are not counted by ``mode``.
MODE_FLOOR_HZ = 0.01


@dataclass(frozen=True)
class Evaluator:
    """Everything a worker needs to run cases; plain data, pickled to the workers (no files).

    Attributes:
      scenarios: base scenario mapping by scenario name (as a case starts from).
      paths: {parameter: {scenario: key path}}.
      outputs: the outputs to collect, in column order.
      keep_frf: also return each FRF scenario's FRF (for overlay plots; a speed map has none).
      method_modules: the modules of the scenarios' methods (default: found from the
        scenarios), imported by a worker before it validates a case, so that a method
        registered by its own module is known in a fresh worker process too.
    """

    scenarios: dict[str, dict[str, Any]]
    paths: dict[str, dict[str, str]]
    outputs: tuple[OutputDef, ...]
    keep_frf: bool = False
    method_modules: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        if not self.method_modules:
            names = {raw.get("analysis", {}).get("method", "sine_dwell")
                     for raw in self.scenarios.values()}
            modules = tuple(sorted({type(method_of(n)).__module__ for n in names}))
            object.__setattr__(self, "method_modules", modules)

    def case_scenarios(self, values: dict[str, Any]) -> dict[str, Scenario]:
        """The validated scenarios of one case."""
        for module in self.method_modules:
            importlib.import_module(module)
        return {scen: validate(case_raw(raw, self.paths, values, scen))
                for scen, raw in self.scenarios.items()}


def case_raw(base: dict[str, Any], paths: dict[str, dict[str, str]], values: dict[str, Any],
             scenario: str) -> dict[str, Any]:
    """Scenario ``scenario``'s mapping for one case: ``base`` with each parameter's value set
    at its key path ({parameter: {scenario: key path}}) in that scenario."""
    raw = base
    for name, value in values.items():
        path = paths[name].get(scenario)
        if path is not None:
            raw = set_path(raw, path, value)
    return raw


@dataclass(frozen=True)
class Outcome:
    """One case's result: outputs by name (NaN where the case failed, with ``error``)."""

    index: int
    values: dict[str, Any]
    outputs: dict[str, float]
    error: str = ""
    frf: dict[str, SweepFrf] | None = None


def _band(freqs: np.ndarray, band: list[float] | None) -> np.ndarray:
    if band is None:
        return np.ones(len(freqs), dtype=bool)
    return (freqs >= band[0] - 1e-9) & (freqs <= band[1] + 1e-9)


def _stage(model: LumpedModel, name: str) -> int:
    return [s.name for s in model.chain].index(name)


def stage_mode_hz(model: LumpedModel, case: CaseResult, stage: str) -> float:
    """Frequency of the mode that strains ``stage``'s spring most.

    In the chain's joint coordinates (each slide joint relative to the stage below) spring i
    stores k_i phi_i^2 / 2 of a mass-normalised mode's w^2 / 2 strain energy; the mode with the
    largest share k_i phi_i^2 / w^2 is the stage's mode."""
    i = _stage(model, stage)
    md = case.modes
    w2 = (2 * np.pi * md.frequencies_hz) ** 2
    share = model.chain[i].stiffness * md.shapes[i] ** 2 / w2
    return float(md.frequencies_hz[int(np.argmax(share))])


def support_hz(model: LumpedModel, stage: str) -> float:
    """sqrt(k_stage / M) / 2 pi, M = the mass the stage carries (itself and every stage above):
    the stage's stiffness as a rigid-body mode of everything on it (its static stiffness)."""
    i = _stage(model, stage)
    mass = sum(s.mass for s in model.chain[i:])
    return float(np.sqrt(model.chain[i].stiffness / mass) / (2 * np.pi))


def speed_map_value(result: SpeedMapResult, quantity: str, combination: MapCombination,
                    over_speed: OverSpeed) -> float:
    """A speed-map quantity's ``combination`` (``result.tables[quantity]``, one value per map
    point) at its largest over the map's speeds, or its mean over speed (trapezoid in rpm of
    the common speed, or wheel 0's); in the quantity's unit."""
    values = getattr(result.tables[quantity], combination.value)
    if over_speed is OverSpeed.MEAN:
        return mean_over_speed(map_speed(result), values)
    return float(np.max(values))


def run(scenario: Scenario) -> Any:
    """One scenario's run, as its analysis method runs a study case (``evaluate``)."""
    return method_of(scenario).evaluate(scenario)


def measure(out: OutputDef, scenario: Scenario, case: Any) -> float:
    """One output of one scenario's run (``case`` None for outputs that need no run)."""
    kind = out.kind
    if kind is OutputKind.SUPPORT_HZ:
        return support_hz(scenario.model, out.stage)
    if kind is OutputKind.SPEED_MAP:
        return speed_map_value(case, out.output, out.combination, out.over_speed)
    if kind is OutputKind.VALUE:
        return float(method_of(scenario).values(case)[out.output])
    if kind is OutputKind.MODE_HZ:
        if out.stage is not None:
            return stage_mode_hz(scenario.model, case, out.stage)
        f = case.modes.frequencies_hz
        f = f[f > MODE_FLOOR_HZ]
        return float(f[out.mode - 1]) if out.mode <= len(f) else float("nan")
    f = case.frf.freqs_hz
    o = case.frf.output(out.output)
    if kind is OutputKind.BAND_MEAN_DB:
        return band_mean_db(f, o.response, *out.band_hz)
    if kind is OutputKind.BAND_MEAN:
        return band_mean(f, np.abs(o.response), *out.band_hz)
    sel = _band(f, out.band_hz)
    db = o.db[sel]
    i = int(np.argmax(db))
    return float(db[i]) if kind is OutputKind.PEAK_DB else float(f[sel][i])


_COMBINE = {CombineHow.MEAN: np.mean, CombineHow.MAX: np.max, CombineHow.MIN: np.min,
            CombineHow.SUM: np.sum}


def evaluate(ev: Evaluator, values: dict[str, Any]
             ) -> tuple[dict[str, float], dict[str, SweepFrf]]:
    """Outputs of one case by name (column order), and the FRFs kept (``ev.keep_frf``)."""
    scenarios = ev.case_scenarios(values)
    only = next(iter(scenarios)) if len(scenarios) == 1 else None
    wanted = {o.scenario or only for o in ev.outputs if o.needs_case}
    results = {name: run(sc) for name, sc in scenarios.items() if name in wanted}
    got: dict[str, float] = {}
    for out in ev.outputs:
        if out.kind is OutputKind.COMBINE:
            got[out.name] = float(_COMBINE[out.how or CombineHow.MEAN]([got[n] for n in out.of]))
        else:
            scen = out.scenario or only
            got[out.name] = measure(out, scenarios[scen], results.get(scen))
    frf = {}
    if ev.keep_frf:
        for scen, res in results.items():
            if not isinstance(res, CaseResult):
                continue  # a speed map: no FRF
            used = {o.output for o in ev.outputs if (o.scenario or only) == scen and o.output}
            frf[scen] = dataclasses.replace(
                res.frf, outputs=tuple(o for o in res.frf.outputs if o.name in used))
    return got, frf


def evaluate_chunk(ev: Evaluator, chunk: list[tuple[int, dict[str, Any]]]) -> list[Outcome]:
    """Run a chunk of cases (the unit of work a backend sends to a worker), BLAS/OpenMP at
    one thread (the backend runs one case per core already)."""
    out = []
    for index, values in chunk:
        try:
            with one_thread():
                outputs, frf = evaluate(ev, values)
            out.append(Outcome(index, values, outputs, frf=frf or None))
        except SatsimError as err:
            nan = {o.name: float("nan") for o in ev.outputs}
            out.append(Outcome(index, values, nan, error=str(err).replace("\n", "; ")))
    return out
