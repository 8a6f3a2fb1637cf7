"""Read a scenario YAML, apply ``--set`` overrides, validate, and report errors by key path."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pydantic
import yaml

from satsim.errors import ScenarioError
from satsim.scenario.methods import with_settings
from satsim.scenario.ranges import ALLOW_KEY
from satsim.scenario.schema import Scenario


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads ``1e-4`` as a float (YAML 1.1 would read it as a string)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.VERBOSE,
    ),
    list("-+0123456789."),
)


def parse_yaml(text: str, *, where: str) -> Any:
    """Parse YAML text; ``where`` names the source in error messages."""
    try:
        return yaml.load(text, Loader=_Loader)
    except yaml.YAMLError as err:
        raise ScenarioError(f"{where}: not valid YAML: {err}") from None


def split_path(path: str) -> list[str | int]:
    """``model.chain[0].mass`` or ``model.chain.0.mass`` -> ['model', 'chain', 0, 'mass']."""
    parts: list[str | int] = []
    for token in re.sub(r"\[(\d+)\]", r".\1", path).split("."):
        if token == "":
            raise ScenarioError(f"--set {path}: empty component in key path")
        parts.append(int(token) if token.isdigit() else token)
    return parts


def format_path(loc: tuple[Any, ...] | list[Any]) -> str:
    """('model', 'chain', 0, 'mass') -> 'model.chain[0].mass'."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def set_path(data: Any, path: str, value: Any) -> Any:
    """Return ``data`` with the value at ``path`` replaced (containers are copied on the way)."""
    parts = split_path(path)

    def _set(node: Any, rest: list[str | int], done: list[str | int]) -> Any:
        if not rest:
            return value
        key, tail = rest[0], rest[1:]
        if isinstance(node, list):
            if not isinstance(key, int) or not 0 <= key < len(node) + (not tail):
                raise ScenarioError(
                    f"--set {path}: {format_path(done)} is a list of {len(node)} items; "
                    f"{key!r} is not an index into it"
                )
            copy = list(node)
            if key == len(node):
                copy.append(_set(None, tail, done + [key]))
            else:
                copy[key] = _set(node[key], tail, done + [key])
            return copy
        if node is None:
            node = {}
        if not isinstance(node, dict):
            raise ScenarioError(
                f"--set {path}: {format_path(done)} is a {type(node).__name__}, not a mapping"
            )
        copy = dict(node)
        copy[str(key)] = _set(node.get(str(key)), tail, done + [key])
        return copy

    return _set(data, parts, [])


def parse_override(text: str) -> tuple[str, Any]:
    """``key.path=value`` -> (key path, value parsed as YAML)."""
    if "=" not in text:
        raise ScenarioError(f"--set {text}: expected key.path=value")
    key, raw = text.split("=", 1)
    if not key.strip():
        raise ScenarioError(f"--set {text}: empty key path")
    return key.strip(), parse_yaml(raw, where=f"--set {key}")


#: Units named in range messages, by field name.
_UNITS = {"mass": "kg", "stiffness": "N/m", "damping": "N s/m", "timestep_s": "s",
          "start_hz": "Hz", "stop_hz": "Hz", "frequencies_hz": "Hz", "force_amplitude_n": "N",
          "min_time_s": "s", "phases_deg": "deg", "dynamic_phase_deg": "deg"}

#: Model kinds: pydantic puts the discriminator tag into error locations; we drop it.
_MODEL_KINDS = ("lumped", "plate", "isolator", "cube")


def describe_error(err: dict[str, Any], allowed_keys: dict[tuple, list[str]]) -> str:
    tags = ("list", "grid", "number")  # discriminator tags of unions, not keys
    loc = tuple(p for p in err["loc"] if not (isinstance(p, str) and p in tags))
    if len(loc) >= 2 and loc[0] == "model" and loc[1] in _MODEL_KINDS:
        loc = loc[:1] + loc[2:]
    msg = err["msg"].removeprefix("Value error, ")
    if err["type"] == "value_error" and msg.startswith("@"):
        field, msg = msg[1:].split(": ", 1)  # model validators name their field as "@field: "
        loc = loc + (field,)
    named = [p for p in loc if isinstance(p, str)]
    unit = _UNITS.get(named[-1]) if named else None
    path = format_path(loc)
    kind = err["type"]
    value = err.get("input")
    ctx = err.get("ctx", {})
    if kind == "missing":
        return f"{path}: required field is missing"
    if kind == "extra_forbidden":
        parent = loc[:-1]
        allowed = allowed_keys.get(parent)
        hint = f"; allowed keys here: {', '.join(allowed)}" if allowed else ""
        return f"{path}: unknown key{hint}"
    if kind in ("greater_than", "greater_than_equal", "less_than", "less_than_equal"):
        op = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
              "less_than_equal": "<="}[kind]
        bound = next(iter(ctx.values()))
        return f"{path}: {value!r} is out of range; allowed: {op} {bound}" + (
            f" ({unit})" if unit else "")
    if kind in ("float_type", "int_type", "string_type", "bool_type", "list_type",
                "dict_type", "model_type", "int_from_float", "model_attributes_type"):
        expected = {"float_type": "a number", "int_type": "an integer",
                    "int_from_float": "an integer", "string_type": "a string",
                    "bool_type": "true or false", "list_type": "a list",
                    "dict_type": "a mapping", "model_type": "a mapping",
                    "model_attributes_type": "a mapping"}[kind]
        return f"{path}: expected {expected}, got {type(value).__name__} {value!r}"
    if kind == "finite_number":
        return f"{path}: {value!r} is not allowed; allowed: a finite number" + (
            f" ({unit})" if unit else "")
    if kind in ("literal_error", "enum"):
        return f"{path}: {value!r} is not allowed; allowed: {ctx.get('expected')}"
    if kind == "union_tag_invalid":
        return (f"{path}.{ctx.get('discriminator', 'kind').strip(chr(39))}: "
                f"{ctx.get('tag')!r} is not allowed; allowed: {ctx.get('expected_tags')}")
    if kind == "union_tag_not_found":
        return f"{path}: required field '{ctx.get('discriminator', 'kind').strip(chr(39))}' is missing"
    if kind == "too_short":
        return f"{path}: must have at least {ctx.get('min_length')} item(s), got {len(value)}"
    if kind == "string_pattern_mismatch":
        return f"{path}: {value!r} is not allowed; must match {ctx.get('pattern')}"
    if kind == "value_error":
        return f"{path}: {msg}"
    if kind == "implausible":
        return (f"{path}: {err['msg']}; allowed: {ctx['low']} to {ctx['high']}"
                + (" or 0" if ctx["zero"] else "")
                + f"; set {ALLOW_KEY}: true to go past it on purpose")
    return f"{path}: {err['msg']} (got {value!r})"


def _allowed_keys() -> dict[tuple, list[str]]:
    """Allowed keys for each section path, for 'unknown key' messages."""
    from satsim.scenario import schema

    table: dict[tuple, list[str]] = {(): list(Scenario.model_fields)}
    table[("analysis",)] = [*schema.Analysis.model_fields, *with_settings()]
    table[("analysis", "settle")] = list(schema.Settle.model_fields)
    table[("analysis", "dwell")] = list(schema.Dwell.model_fields)
    table[("analysis", "frequencies_hz")] = list(schema.FrequencyGrid.model_fields)
    table[("analysis", "multisine")] = list(schema.Multisine.model_fields)
    table[("analysis", "run_up")] = list(schema.RunUp.model_fields)
    table[("analysis", "run_up", "profile")] = list(schema.SpeedProfile.model_fields)
    table[("excitation",)] = list(schema.Excitation.model_fields)
    table[("excitation", "imbalance")] = list(schema.Imbalance.model_fields)
    table[("outputs",)] = list(schema.Outputs.model_fields)
    table[("outputs", "log")] = list(schema.Log.model_fields)
    table[("study",)] = list(schema.Study.model_fields)
    return table


def _model_keys(data: Any) -> dict[tuple, list[str]]:
    from satsim.scenario import schema

    table: dict[tuple, list[str]] = {}
    model = data.get("model") if isinstance(data, dict) else None
    kind = model.get("kind") if isinstance(model, dict) else None
    if kind == "lumped":
        table[("model",)] = list(schema.LumpedModel.model_fields)
        chain = model.get("chain")
        for i in range(len(chain) if isinstance(chain, list) else 0):
            table[("model", "chain", i)] = list(schema.Stage.model_fields)
    if kind == "isolator":
        table[("model",)] = list(schema.IsolatorModel.model_fields)
        table[("model", "isolator")] = list(schema.Hexapod.model_fields)
        table[("model", "flywheel")] = list(schema.Flywheel.model_fields)
    if kind == "cube":
        table[("model",)] = list(schema.CubeModel.model_fields)
        table[("model", "cube")] = list(schema.Cube.model_fields)
        table[("model", "isolator")] = list(schema.Hexapod.model_fields)
        table[("model", "payload")] = list(schema.Payload.model_fields)
        table[("model", "payload", "mounts")] = list(schema.PayloadMounts.model_fields)
    if kind in ("plate", "isolator"):
        if kind == "plate":
            table[("model",)] = list(schema.PlateModel.model_fields)
        table[("model", "plate")] = list(schema.Plate.model_fields)
        table[("model", "plate", "elastic")] = list(schema.ElasticEdges.model_fields)
        table[("model", "plate", "laminate")] = list(schema.Laminate.model_fields)
        table[("model", "plate", "laminate", "ply")] = list(schema.Ply.model_fields)
        table[("model", "plate", "laminate", "core")] = list(schema.Core.model_fields)
        table[("model", "plate", "damping")] = list(schema.PlateDamping.model_fields)
    return table


def validate_mapping(cls: type[pydantic.BaseModel], data: Any, source: str,
                     allowed_keys: Callable[[dict], dict[tuple, list[str]]]):
    """``cls`` validated from a parsed mapping; ScenarioError with one line per problem, each
    naming its key path (``allowed_keys(data)`` lists the keys allowed at each path)."""
    if not isinstance(data, dict):
        raise ScenarioError(f"{source}: expected a mapping at the top level, got "
                            f"{type(data).__name__}")
    # ``allow_implausible: true`` lets values past the plausible ranges (scenario.ranges); the
    # rules' arithmetic on such values may overflow, which their refusal then says in words.
    try:
        with np.errstate(all="ignore"):
            return cls.model_validate(data, context={ALLOW_KEY: data.get(ALLOW_KEY) is True})
    except pydantic.ValidationError as exc:
        keys = allowed_keys(data)
        problems = [describe_error(e, keys)
                    for e in _one_per_problem(exc.errors(include_url=False))]
        raise ScenarioError(list(dict.fromkeys(problems))) from None


def _one_per_problem(errors: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """pydantic errors with every multi-problem model-validator error ("@a: ...\n@b: ...")
    split into one error per problem."""
    out = []
    for err in errors:
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "value_error" and msg.startswith("@") and "\n@" in msg:
            out.extend({**err, "msg": part if part.startswith("@") else "@" + part}
                       for part in msg.split("\n@"))
        else:
            out.append(err)
    return out


def validate(data: Any, *, source: str = "scenario") -> Scenario:
    """Validate a parsed scenario mapping; raise ScenarioError with one line per problem."""
    return validate_mapping(Scenario, data, source, lambda d: _allowed_keys() | _model_keys(d))


def load_raw(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> dict[str, Any]:
    """Read the YAML file and apply ``key.path=value`` overrides; no validation yet."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as err:
        raise ScenarioError(f"{path}: cannot read scenario file ({err.strerror})") from None
    data = parse_yaml(text, where=str(path))
    for item in overrides:
        key, value = parse_override(item)
        data = set_path(data, key, value)
    return data


def load_scenario(path: str | Path, overrides: list[str] | tuple[str, ...] = ()) -> Scenario:
    """Load, override and validate a scenario file."""
    return validate(load_raw(path, overrides), source=str(path))


def study_cases(raw: dict[str, Any], scenario: Scenario) -> list[tuple[Any, Scenario]]:
    """Expand a study into (value, scenario) cases; a scenario without a study is one case."""
    if scenario.study is None:
        return [(None, scenario)]
    cases = []
    base = {k: v for k, v in raw.items() if k != "study"}
    for i, value in enumerate(scenario.study.values):
        try:
            case = validate(set_path(base, scenario.study.parameter, value))
        except ScenarioError as err:
            raise ScenarioError(
                [f"study.values[{i}] ({scenario.study.parameter} = {value!r}): {p}"
                 for p in err.problems]
            ) from None
        cases.append((value, case))
    return cases
