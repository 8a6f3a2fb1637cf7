"""The tree keeps its architecture (docs/architecture.md): data flows one way through the
stages, no module imports a later stage, no import cycle at run time, and the independent
references in satsim/theory are imported by neither the generators nor the simulation."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "satsim"
#: The stages in data-flow order (docs/architecture.md); a module may import its own stage or
#: an earlier one. errors, numerical and progress are the shared vocabulary of every stage.
STAGES = ("errors", "numerical", "progress", "scenario", "excitation", "modelgen", "simulation", "analysis",
          "theory", "pipeline", "outputs", "methods", "preflight", "study", "calibrate", "verify",
          "cli",
          "__main__")
SHARED = ("errors", "numerical", "progress")


def _module(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _runtime_imports(path: Path) -> set[str]:
    """satsim modules ``path`` imports outside ``if TYPE_CHECKING:`` blocks (``from pkg import
    sub`` counts as importing pkg.sub where sub is a module)."""
    tree = ast.parse(path.read_text())
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            skip |= {id(n) for stmt in node.body for n in ast.walk(stmt)}
    out = set()
    for node in ast.walk(tree):
        if id(node) in skip:
            continue
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("satsim"):
            base = ROOT.joinpath(*node.module.split("."))
            subs = [a.name for a in node.names
                    if (base / f"{a.name}.py").exists() or (base / a.name).is_dir()]
            out |= {f"{node.module}.{s}" for s in subs}
            if len(subs) < len(node.names):
                out.add(node.module)
        elif isinstance(node, ast.Import):
            out |= {a.name for a in node.names if a.name.startswith("satsim")}
    return out


def _graph() -> dict[str, set[str]]:
    return {_module(p): _runtime_imports(p) for p in PACKAGE.rglob("*.py")}


def _stage(module: str) -> str | None:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def test_every_module_belongs_to_a_stage():
    unknown = sorted(m for m in _graph() if m != "satsim" and _stage(m) not in STAGES)
    assert not unknown, f"modules outside the stages of docs/architecture.md: {unknown}"


def test_no_module_imports_a_later_stage():
    rank = {s: i for i, s in enumerate(STAGES)}
    upward = sorted(
        f"{a} -> {b}" for a, targets in _graph().items() for b in targets
        if _stage(a) in rank and _stage(b) in rank and _stage(b) not in SHARED
        and rank[_stage(b)] > rank[_stage(a)])
    assert not upward, upward


def test_theory_is_imported_by_neither_generators_nor_simulation():
    bad = sorted(f"{a} -> {b}" for a, targets in _graph().items() for b in targets
                 if _stage(a) in ("modelgen", "simulation") and _stage(b) == "theory")
    assert not bad, bad


def test_theory_takes_nothing_of_the_product():
    """The references import only themselves and the whirl labelling convention (the sense a
    mode turns in, applied alike to MuJoCo's modes and the oracle's): no scenario schema, no
    generator, no simulation, so none of the product's geometry or physics can cancel out."""
    allowed = ("satsim.theory", "satsim.analysis.whirl")
    bad = sorted(f"{a} -> {b}" for a, targets in _graph().items() for b in targets
                 if _stage(a) == "theory" and not b.startswith(allowed))
    assert not bad, bad


def test_no_import_cycles():
    graph = _graph()
    state: dict[str, int] = {}  # 1 on the current path, 2 done
    cycles = []

    def visit(v: str, path: list[str]) -> None:
        state[v] = 1
        for w in sorted(graph.get(v, ())):
            if state.get(w) == 1:
                cycles.append(path[path.index(w):] + [w] if w in path else [v, w])
            elif w not in state:
                visit(w, [*path, w])
        state[v] = 2

    for v in sorted(graph):
        if v not in state:
            visit(v, [v])
    assert not cycles, cycles


def test_the_checks_see_an_upward_import(tmp_path):
    """The import reader finds what it must: a module-level and a function-level import, not
    one under TYPE_CHECKING."""
    f = tmp_path / "m.py"
    f.write_text("from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                 "    from satsim.pipeline import frf\n"
                 "def g():\n    from satsim.outputs.frf import plots\n"
                 "import satsim.cli\n")
    assert _runtime_imports(f) == {"satsim.outputs.frf.plots", "satsim.cli"}
