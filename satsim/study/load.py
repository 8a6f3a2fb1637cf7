"""Read a study file, resolve its scenarios and check it whole before any case runs."""

from __future__ import annotations

import importlib.util
import itertools
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from satsim.errors import ScenarioError
from satsim.methods import method_of, registered
from satsim.preflight import prepare
from satsim.scenario import methods as declarations
from satsim.scenario.load import (
    format_path,
    load_raw,
    set_path,
    split_path,
    validate,
    validate_mapping,
)
from satsim.scenario.schema import LumpedModel, Scenario
from satsim.study.evaluate import case_raw
from satsim.study.spec import (
    KIND_FAMILY,
    LIST_SECTIONS,
    RESERVED_COLUMNS,
    SECTIONS,
    OutputDef,
    OutputKind,
    SamplingKind,
    StudySpec,
)

Purpose = Literal["study", "optimize"]

#: Most parameter-range corners validated up front for satsim optimize (2^D of them).
MAX_CORNERS = 1024


@dataclass(frozen=True)
class ScenarioInfo:
    """What the checks learnt about one base scenario."""

    raw: dict[str, Any]  # the scenario as a case starts from: study `set` applied, no study:
    scenario: Scenario
    units: dict[str, str]  # FRF output (speed map: quantity) name -> unit
    freqs_hz: tuple[float, ...]  # the frequencies its cases report (speed map: none)

    @property
    def families(self) -> frozenset[str]:
        """The kinds of study output its cases serve (``AnalysisMethod.study_outputs``)."""
        return method_of(self.scenario).study_outputs


@dataclass(frozen=True)
class Study:
    """A checked study file.

    Attributes:
      spec: the validated file.
      source: the file it came from.
      raw: the file as read, overrides applied (written into the output folder).
      scenarios: base scenario of each scenario name.
      units: unit of every output column.
      verify: base scenario of each verify entry, by its name.
    """

    spec: StudySpec
    source: Path
    raw: dict[str, Any]
    scenarios: dict[str, ScenarioInfo]
    units: dict[str, str]
    verify: dict[str, ScenarioInfo]

    def paths(self) -> dict[str, dict[str, str]]:
        """{parameter: {scenario: key path}}."""
        names = list(self.spec.scenarios)
        return {p.name: p.paths(names) for p in self.spec.parameters}


def _allowed_keys(data: Any) -> dict[tuple, list[str]]:
    table: dict[tuple, list[str]] = {}
    for section, model in SECTIONS.items():
        table[tuple(section.split(".")) if section else ()] = list(model.model_fields)
    for section, model in LIST_SECTIONS.items():
        items = data.get(section) if isinstance(data, dict) else None
        for i in range(len(items) if isinstance(items, list) else 0):
            table[(section, i)] = list(model.model_fields)
    items = data.get("parameters") if isinstance(data, dict) else None
    for i in range(len(items) if isinstance(items, list) else 0):
        table[("parameters", i, "range")] = ["start", "stop", "count", "spacing"]
    items = data.get("verify") if isinstance(data, dict) else None
    for i, v in enumerate(items if isinstance(items, list) else []):
        outs = v.get("outputs") if isinstance(v, dict) else None
        for j in range(len(outs) if isinstance(outs, list) else 0):
            table[("verify", i, "outputs", j)] = list(OutputDef.model_fields)
    return table


def validate_spec(data: Any, *, source: str = "study") -> StudySpec:
    """Validate a parsed study mapping; ScenarioError with one line per problem."""
    return validate_mapping(StudySpec, data, source, _allowed_keys)


def _resolve(source: Path, name: str) -> Path:
    p = Path(name)
    return p if p.is_absolute() else source.parent / p


def _base_scenario(where: str, file: Path, settings: dict[str, Any], set_where: str
                   ) -> tuple[ScenarioInfo | None, list[str]]:
    """Load one base scenario, apply ``settings``, validate it and read its outputs."""
    try:
        raw = load_raw(file)
    except ScenarioError as err:
        return None, [f"{where}: {p}" for p in err.problems]
    if not isinstance(raw, dict):
        return None, [f"{where}: {file}: expected a scenario mapping"]
    raw = {k: v for k, v in raw.items() if k != "study"}  # the study file makes the cases
    for key, value in settings.items():
        try:
            raw = set_path(raw, key, value)
        except ScenarioError as err:
            return None, [f"{set_where}.{key}: " + p.split(": ", 1)[-1] for p in err.problems]
    method = raw.get("analysis", {}).get("method") if isinstance(raw.get("analysis"), dict) \
        else None
    # said first: the method's own rules are beside the point
    if method in declarations.declared() and not declarations.rules_of(method).studies:
        return None, [(f"{where}: analysis.method: {method!r} is not supported in studies; "
                      f"allowed: {declarations.allowed_text(_study_methods())}")]
    try:
        scenario = validate(raw, source=str(file))
    except ScenarioError as err:
        return None, [f"{where}: {p}" for p in err.problems]
    try:
        reports = method_of(scenario).reports(scenario, prepare(scenario))
    except ScenarioError as err:
        return None, [f"{where}: {p}" for p in err.problems]
    return ScenarioInfo(raw=raw, scenario=scenario, units=reports.units,
                        freqs_hz=reports.freqs_hz), []


def _study_methods() -> tuple[str, ...]:
    """The registered methods that run in studies."""
    return tuple(n for n in declarations.where("studies") if n in registered())


def _check_path(where: str, scen: str, info: ScenarioInfo, path: str, value: Any
                ) -> tuple[list[str], list[str]]:
    """Set ``path`` = ``value`` on the base scenario: (path problems, value problems)."""
    try:
        parts = split_path(path)
        raw = set_path(info.raw, path, value)
    except ScenarioError as err:
        why = "; ".join(p.split(": ", 1)[-1] for p in err.problems)
        return [f"{where}: {path!r} is not a field of scenario {scen}: {why}"], []
    try:
        validate(raw)
    except ScenarioError as err:
        target = format_path(parts)
        unknown = [p for p in err.problems if ": unknown key" in p
                   and target.startswith(p.split(": ", 1)[0])]
        if unknown:
            return [f"{where}: {path!r} is not a field of scenario {scen}: {p}"
                    for p in unknown], []
        return [], err.problems
    return [], []


def _output_unit(out: OutputDef, info: ScenarioInfo | None, units: dict[str, str]) -> str:
    if out.kind is OutputKind.COMBINE:
        return units[out.of[0]]
    if out.kind in (OutputKind.BAND_MEAN_DB, OutputKind.PEAK_DB):
        return f"dB re 1 {info.units[out.output]}"
    if out.kind in (OutputKind.BAND_MEAN, OutputKind.SPEED_MAP, OutputKind.VALUE):
        return info.units[out.output]
    return "Hz"


#: What each family of study output needs, for messages.
_NEEDS = {"frf": "an FRF scenario", "speed_map": "a speed-map scenario",
          "value": "a scenario whose method reports values"}


def _kind_problem(at: str, out: OutputDef, scen: str, info: ScenarioInfo) -> str | None:
    """Why ``out.kind`` cannot measure scenario ``scen`` (a speed map has no FRF, an FRF
    scenario no speed map, ...); None when it can."""
    family = KIND_FAMILY.get(out.kind)
    if family is None or family in info.families:
        return None
    methods = ", ".join(n for n in _study_methods() if family in method_of(n).study_outputs)
    lumped = isinstance(info.scenario.model, LumpedModel)  # support_hz: a lumped chain's
    kinds = ", ".join(k.value for k in OutputKind
                      if (k not in KIND_FAMILY or KIND_FAMILY[k] in info.families)
                      and (k is not OutputKind.SUPPORT_HZ or lumped))
    return (f"{at}.kind: {out.kind.value!r} needs {_NEEDS[family]} (analysis.method: "
            f"{methods or 'none registered'}); scenario {scen} is analysis.method: "
            f"{info.scenario.analysis.method}; allowed for it: {kinds}")


def _check_outputs(where: str, outputs: list[OutputDef], scenarios: dict[str, ScenarioInfo],
                   taken: set[str]) -> tuple[dict[str, str], list[str]]:
    """Check output definitions against their scenarios: (units by name, problems)."""
    problems: list[str] = []
    units: dict[str, str] = {}
    names = list(scenarios)
    for i, out in enumerate(outputs):
        at = f"{where}[{i}]"
        if out.name in taken or out.name in RESERVED_COLUMNS:
            problems.append(f"{at}.name: {out.name!r} is already a column (parameter, output "
                            f"or one of {', '.join(RESERVED_COLUMNS)})")
            continue
        if out.kind is OutputKind.COMBINE:
            missing = [n for n in out.of if n not in units]
            if missing:
                problems.append(f"{at}.of: {', '.join(map(repr, missing))} not among the outputs "
                                f"before it; allowed: {', '.join(units) or '(none)'}")
                continue
            units[out.name] = _output_unit(out, None, units)
            taken.add(out.name)
            continue
        scen = out.scenario
        if scen is None:
            if len(names) > 1:
                problems.append(f"{at}.scenario: required field is missing (scenarios: "
                                f"{', '.join(names)})")
                continue
            scen = names[0]
        if scen not in scenarios:
            problems.append(f"{at}.scenario: {scen!r} is not a scenario of this study; "
                            f"allowed: {', '.join(names)}")
            continue
        info = scenarios[scen]
        model = info.scenario.model
        bad_kind = _kind_problem(at, out, scen, info)
        if bad_kind:
            problems.append(bad_kind)
            continue
        if out.output is not None and out.output not in info.units:
            what = {"speed_map": "a speed-map quantity", "value": "a value"}.get(
                next(iter(info.families), ""), "an output")
            problems.append(f"{at}.output: {out.output!r} is not {what} of scenario {scen}; "
                            f"allowed: {', '.join(info.units)}")
            continue
        if out.band_hz is not None:
            lo, hi = out.band_hz
            inside = [f for f in info.freqs_hz if lo - 1e-9 <= f <= hi + 1e-9]
            need = 2 if out.kind in (OutputKind.BAND_MEAN_DB, OutputKind.BAND_MEAN) else 1
            if len(inside) < need:
                problems.append(
                    f"{at}.band_hz: [{lo:g}, {hi:g}] Hz holds {len(inside)} of the frequencies "
                    f"of scenario {scen} ({min(info.freqs_hz):g}-{max(info.freqs_hz):g} Hz, "
                    f"{len(info.freqs_hz)} lines); at least {need} needed")
                continue
        if out.stage is not None or (out.mode is not None and isinstance(model, LumpedModel)):
            if not isinstance(model, LumpedModel):
                problems.append(f"{at}.stage: needs a lumped model; scenario {scen} is "
                                f"model.kind: {model.kind}")
                continue
            stages = [s.name for s in model.chain]
            if out.stage is not None and out.stage not in stages:
                problems.append(f"{at}.stage: {out.stage!r} is not a stage of scenario {scen}; "
                                f"allowed: {', '.join(stages)}")
                continue
            if out.mode is not None and out.mode > len(stages):
                problems.append(f"{at}.mode: {out.mode} is out of range; scenario {scen} has "
                                f"{len(stages)} modes")
                continue
        units[out.name] = _output_unit(out, info, units)
        taken.add(out.name)
    return units, problems


def _check_parameters(spec: StudySpec, scenarios: dict[str, ScenarioInfo]) -> list[str]:
    problems: list[str] = []
    seen_names: set[str] = set()
    seen_paths: dict[tuple[str, str], str] = {}
    for i, p in enumerate(spec.parameters):
        at = f"parameters[{i}]"
        if p.name in seen_names or p.name in RESERVED_COLUMNS:
            problems.append(f"{at}.name: {p.name!r} is used twice or reserved "
                            f"({', '.join(RESERVED_COLUMNS)})")
        seen_names.add(p.name)
        paths = p.paths(list(scenarios))
        for scen, path in paths.items():
            where = f"{at}.path" + ("" if isinstance(p.path, str) else f".{scen}")
            if scen not in scenarios:
                problems.append(f"{where}: {scen!r} is not a scenario of this study; allowed: "
                                f"{', '.join(scenarios)}")
                continue
            try:
                key = (scen, format_path(split_path(path)))
            except ScenarioError:
                key = (scen, path)
            if key in seen_paths:
                problems.append(f"{where}: {path!r} in scenario {scen} is already set by "
                                f"parameter {seen_paths[key]!r}")
                continue
            seen_paths[key] = p.name
            probes = p.values if p.values is not None else [p.range.start, p.range.stop]
            for j, value in enumerate(probes):
                bad_path, bad_value = _check_path(where, scen, scenarios[scen], path, value)
                if bad_path:
                    problems.extend(bad_path)
                    break
                what = f"{at}.values[{j}]" if p.values is not None else \
                    f"{at}.range.{'start' if j == 0 else 'stop'}"
                problems.extend(f"{what} ({p.name} = {value!r}): scenario {scen}: {b}"
                                for b in bad_value)
    return problems


def _check_goal(spec: StudySpec, purpose: Purpose) -> list[str]:
    problems: list[str] = []
    names = [o.name for o in spec.outputs]
    if spec.objective is not None and spec.objective.output not in names:
        problems.append(f"objective.output: {spec.objective.output!r} is not among the outputs; "
                        f"allowed: {', '.join(names)}")
    for i, c in enumerate(spec.constraints):
        if c.output not in names:
            problems.append(f"constraints[{i}].output: {c.output!r} is not among the outputs; "
                            f"allowed: {', '.join(names)}")
    params = [p.name for p in spec.parameters]
    if purpose == "study" and spec.sampling.kind == SamplingKind.GRID:
        for i, p in enumerate(spec.parameters):
            if p.range is not None and p.range.count is None:
                problems.append(f"parameters[{i}].range.count: required field is missing "
                                "(sampling.kind: grid)")
    if purpose == "optimize":
        if spec.objective is None:
            problems.append("objective: required field is missing (satsim optimize needs one)")
        for i, p in enumerate(spec.parameters):
            if p.range is None:
                problems.append(f"parameters[{i}].range: required field is missing (satsim "
                                "optimize searches a range {start, stop, spacing}, not values)")
        if spec.reference is not None:
            given = spec.reference.values
            unknown = [k for k in given if k not in params]
            missing = [k for k in params if k not in given]
            if unknown:
                problems.append(f"reference.values: {', '.join(map(repr, unknown))} not among "
                                f"the parameters; allowed: {', '.join(params)}")
            if missing:
                problems.append(f"reference.values: missing parameter(s) {', '.join(missing)}")
    return problems


def case_problems(study_scenarios: dict[str, ScenarioInfo], paths: dict[str, dict[str, str]],
                  values: dict[str, Any]) -> list[str]:
    """Why one case's scenarios do not validate ('scenario NAME: ...'); [] when they do."""
    for scen, info in study_scenarios.items():
        try:
            validate(case_raw(info.raw, paths, values, scen))
        except ScenarioError as err:
            return [f"scenario {scen}: {p}" for p in err.problems]
    return []


def _check_corners(spec: StudySpec, scenarios: dict[str, ScenarioInfo]) -> list[str]:
    """Validate the scenarios at every corner of the parameter box (satsim optimize)."""
    params = spec.parameters
    if 2 ** len(params) > MAX_CORNERS:
        return []
    paths = {p.name: p.paths(list(scenarios)) for p in params}
    for corner in itertools.product(*[(p.range.start, p.range.stop) for p in params]):
        values = dict(zip([p.name for p in params], corner))
        bad = case_problems(scenarios, paths, values)
        if bad:
            text = ", ".join(f"{k} = {v:g}" for k, v in values.items())
            return [f"parameters (corner {text}): {b}" for b in bad]
    return []


def _check_verify(spec: StudySpec, source: Path) -> tuple[dict[str, ScenarioInfo], list[str]]:
    out: dict[str, ScenarioInfo] = {}
    problems: list[str] = []
    params = {p.name: p for p in spec.parameters}
    for i, v in enumerate(spec.verify):
        at = f"verify[{i}]"
        info, bad = _base_scenario(f"{at}.scenario", _resolve(source, v.scenario), v.set,
                                   f"{at}.set")
        if info is None:
            problems.extend(bad)
            continue
        for name, path in v.paths.items():
            if name not in params:
                problems.append(f"{at}.paths.{name}: not a parameter; allowed: "
                                f"{', '.join(params)}")
                continue
            p = params[name]
            probes = p.values if p.values is not None else [p.range.start, p.range.stop]
            for value in probes:
                bad_path, bad_value = _check_path(f"{at}.paths.{name}", v.name, info, path, value)
                problems.extend(bad_path + [f"{at}.paths.{name} ({name} = {value!r}): {b}"
                                            for b in bad_value])
                if bad_path or bad_value:
                    break
        for j, o in enumerate(v.outputs):
            if o.scenario is not None:
                problems.append(f"{at}.outputs[{j}].scenario: not used here (the scenario is "
                                f"{at}.scenario)")
        _, bad = _check_outputs(f"{at}.outputs", v.outputs, {v.name: info}, set())
        problems.extend(bad)
        out[v.name] = info
    return out, problems


def check_study(spec: StudySpec, *, source: Path, raw: dict[str, Any],
                purpose: Purpose) -> Study:
    """Resolve and check everything that can be checked without running a case."""
    problems: list[str] = []
    scenarios: dict[str, ScenarioInfo] = {}
    for name, file in spec.scenarios.items():
        info, bad = _base_scenario(f"scenarios.{name}", _resolve(source, file), spec.set, "set")
        problems.extend(bad)
        if info is not None:
            scenarios[name] = info
    if problems:
        raise ScenarioError(problems)
    problems += _check_parameters(spec, scenarios)
    units, bad = _check_outputs("outputs", spec.outputs, scenarios,
                                {p.name for p in spec.parameters})
    problems += bad + _check_goal(spec, purpose)
    verify: dict[str, ScenarioInfo] = {}
    if purpose == "optimize":
        if not problems:
            problems += _check_corners(spec, scenarios)
        verify, bad = _check_verify(spec, source)
        problems += bad
    if spec.execution.backend.value == "dask" and importlib.util.find_spec("distributed") is None:
        problems.append("execution.backend: 'dask' needs the distributed package "
                        "(pip install 'satsim[cluster]')")
    if problems:
        raise ScenarioError(list(dict.fromkeys(problems)))
    return Study(spec=spec, source=source, raw=raw, scenarios=scenarios, units=units,
                 verify=verify)


def load_study(path: str | Path, overrides: list[str] | tuple[str, ...] = (), *,
               purpose: Purpose = "study",
               execution: dict[str, Any] | None = None) -> Study:
    """Read, override (``key.path=value``; then ``execution`` fields, e.g. from the command
    line) and check a study file. Raises ScenarioError naming every bad field; nothing has run."""
    path = Path(path)
    raw = load_raw(path, overrides)
    for key, value in (execution or {}).items():
        raw = set_path(raw, f"execution.{key}", value)
    spec = validate_spec(raw, source=str(path))
    return check_study(spec, source=path, raw=raw, purpose=purpose)
