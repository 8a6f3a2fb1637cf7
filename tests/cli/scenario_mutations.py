"""Mutations of the shipped scenarios for the no-traceback checks (issue 31).

A case is a shipped scenario's parsed YAML with one to three mutations: a number replaced by
one drawn over 80 decades (either sign, int or float, 0, huge), a key deleted, a value of the
wrong type, or an unknown key added. ``tests/cli/test_no_traceback.py`` draws them with
hypothesis and runs ``satsim validate`` in process; ``tests/cli/fuzz_validate.py`` draws a
seeded set and runs each as its own ``satsim validate`` process, as a user would.
"""

from __future__ import annotations

import random
from pathlib import Path
from typing import Any

import yaml

from satsim.scenario import load_raw
from satsim.scenario.ranges import ALLOW_KEY

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
SHIPPED = sorted(SCENARIOS.glob("*.yaml"))
#: Values of the wrong type put in place of a value.
WRONG_TYPES: tuple[Any, ...] = ("abc", "", None, [], {}, [1.0, 2.0], True, {"x": 1}, "1e3")
#: Numbers worth trying on every numeric field, besides the log-scale draws.
SPECIAL_NUMBERS: tuple[Any, ...] = (0, 0.0, -0.0, 1, -1, 10**30, 1e308, -1e308, 5e-324,
                                    float("inf"), float("nan"), 2**63)
#: Keys that set the size of the model or of the run: in process the draws on them stay off
#: their (expensive) valid ranges, so the suite's cases take milliseconds.
SIZE_KEYS = frozenset({"cells", "mesh", "count", "normal_points", "inplane_points", "periods",
                       "settle_periods", "runs", "steps"})


def base_raw(path: Path, *, coarse: bool) -> dict[str, Any]:
    """A shipped scenario's parsed YAML; ``coarse``: plates and cubes at 4 cells (what is
    checked does not depend on the mesh; the subprocess run keeps the shipped meshes)."""
    raw = load_raw(path)
    if coarse:
        for kind in ("plate", "cube"):
            part = raw.get("model", {}).get(kind)
            if isinstance(part, dict):
                part["cells"] = 4
                part.pop("mesh", None)
    return raw


def paths(node: Any, prefix: tuple = ()) -> list[tuple]:
    """Every key path in a parsed YAML tree (mappings and lists), containers included."""
    out = []
    items = (node.items() if isinstance(node, dict)
             else enumerate(node) if isinstance(node, list) else ())
    for key, child in items:
        out.append((*prefix, key))
        out += paths(child, (*prefix, key))
    return out


def get(node: Any, path: tuple) -> Any:
    for key in path:
        node = node[key]
    return node


def is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def log_number(rng: random.Random) -> Any:
    """A number over 80 decades, either sign, int or float, or a special one."""
    if rng.random() < 0.15:
        return rng.choice(SPECIAL_NUMBERS)
    value = (-1 if rng.random() < 0.2 else 1) * 10 ** rng.uniform(-40, 40)
    return int(value) if rng.random() < 0.2 and abs(value) < 1e18 else value


def mutate(raw: dict[str, Any], rng: random.Random, *, cheap: bool) -> tuple[dict, list[str]]:
    """``raw`` with 1-3 mutations, and a line describing each. ``cheap``: draws on SIZE_KEYS
    stay off their valid ranges (see SIZE_KEYS)."""
    data = yaml.safe_load(yaml.safe_dump(raw))  # a deep copy
    done = []
    if rng.random() < 0.2:  # past the plausible ranges: the numerical failures' paths
        data[ALLOW_KEY] = True
        done.append(f"{ALLOW_KEY} = True")
    for _ in range(rng.choice((1, 1, 1, 2, 3))):
        every = paths(data)
        if not every:
            break
        path = rng.choice(every)
        parent, key = get(data, path[:-1]), path[-1]
        kind = rng.random()
        where = ".".join(str(p) for p in path)
        if kind < 0.55:  # a number: numeric leaves, most often
            numeric = [p for p in every if is_number(get(data, p))]
            if numeric:
                path = rng.choice(numeric)
                parent, key = get(data, path[:-1]), path[-1]
                where = ".".join(str(p) for p in path)
            value = log_number(rng)
            if cheap and key in SIZE_KEYS and is_number(value) and 1 <= abs(value) <= 1e6:
                value = rng.choice((0, -1, 10**9, 2.5))
            parent[key] = value
            done.append(f"{where} = {value!r}")
        elif kind < 0.7:
            del parent[key]
            done.append(f"del {where}")
        elif kind < 0.9:
            value = rng.choice(WRONG_TYPES)
            parent[key] = value
            done.append(f"{where} = {value!r}")
        else:
            target = get(data, path) if isinstance(get(data, path), dict) else data
            target[f"bogus_{rng.randrange(100)}"] = 1.0
            done.append(f"unknown key under {where}")
    return data, done


def write_case(data: Any, path: Path) -> Path:
    """The mutated YAML as a file (what ``satsim validate`` reads)."""
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
