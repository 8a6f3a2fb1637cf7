"""``satsim verify``: every claimed figure checked at the tolerance the docs claim (issue 30).

Runs the cases of ``satsim.verify.cases`` (``--quick``: the fast ones), each a shipped
scenario against its independent reference, and writes ``verification.json`` (case, reference,
every check's measured value, tolerance, unit, where the docs claim it, pass/fail, wall time),
``verification.md`` (the same as tables) and one PNG per case (model and reference) into an
atomic folder. Exit 0 only when every check passes; otherwise the failing cases are named.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import time
from pathlib import Path

from satsim.verify.cases import CASES, CaseResult, run_one


def select(quick: bool, only: list[str] | None = None) -> list:
    """The cases to run: every case, the quick ones, or those named in ``only``."""
    if only:
        known = {c.name: c for c in CASES}
        missing = [n for n in only if n not in known]
        if missing:
            from satsim.errors import ScenarioError

            raise ScenarioError(f"--case {', '.join(missing)}: no such verification case; "
                                f"allowed: {', '.join(known)}")
        return [known[n] for n in only]
    return [c for c in CASES if c.quick or not quick]


def run(quick: bool, *, only: list[str] | None = None,
        overrides: dict[str, list[str]] | None = None, progress=None) -> list[CaseResult]:
    """Every selected case's result; ``overrides``: per case, --set strings for its model side."""
    results, chosen = [], select(quick, only)
    unknown = sorted(set(overrides or {}) - {c.name for c in chosen})
    if unknown:
        from satsim.errors import ScenarioError

        raise ScenarioError(f"--set {unknown[0]}:...: no such case in this run; allowed: "
                            f"{', '.join(c.name for c in chosen)}")
    for case in chosen:
        if progress is not None:
            progress(case)
        results.append(run_one(case, (overrides or {}).get(case.name, [])))
    return results


def tolerance_used(check: dict) -> float:
    """How much of its tolerance a reported check uses (above 1: it fails)."""
    if check["bound"] == "at least":
        return check["tolerance"] / max(check["measured"], 1e-300)
    return abs(check["measured"]) / check["tolerance"]


def as_json(results: list[CaseResult], quick: bool, wall_s: float, commit: str | None = None
            ) -> dict:
    from satsim.outputs.provenance import versions

    return {
        "quick": quick,
        "passed": all(r.passed for r in results),
        "failed_cases": [r.case for r in results if not r.passed],
        "wall_s": wall_s,
        "machine": f"{platform.machine()}, {platform.system()}, {os.cpu_count()} cores",
        "commit": commit or _commit(),
        "versions": versions("scipy"),
        "cases": [{
            "case": r.case, "title": r.title, "reference": r.reference, "passed": r.passed,
            "wall_s": round(r.wall_s, 2), "figure": r.figure, "values": r.values,
            "checks": [{"name": c.name, "measured": c.measured, "tolerance": c.tolerance,
                        "bound": c.bound, "unit": c.unit, "claim": c.claim, "passed": c.passed}
                       for c in r.checks]} for r in results],
    }


def _commit() -> str:
    """The source tree's git commit (``+dirty`` with uncommitted changes), or 'unknown'."""
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, text=True,
                              capture_output=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=root, text=True, capture_output=True, timeout=10, check=True).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return head + ("+dirty" if dirty.strip() else "")


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def as_markdown(report: dict) -> str:
    verdict = ("every check passed" if report["passed"]
               else "FAILED: " + ", ".join(report["failed_cases"]))
    lines = ["# satsim verification report", "",
             (f"{'Quick' if report['quick'] else 'Full'} run: {verdict} ({report['wall_s']:.0f} "
              f"s; {report['machine']}; commit {report['commit']}; mujoco "
              f"{report['versions'].get('mujoco', '?')})."), "",
             "| case | check | measured | tolerance (at most, or ≥) | claimed in | result | wall (s) |",
             "|---|---|---|---|---|---|---|"]
    for c in report["cases"]:
        for i, k in enumerate(c["checks"]):
            lines.append(f"| {c['case'] if i == 0 else ''} | {_cell(k['name'])} | "
                         f"{k['measured']:.3g} {k['unit']} | "
                         f"{'≥ ' if k['bound'] == 'at least' else ''}{k['tolerance']:g} {k['unit']} | "
                         f"{k['claim']} | "
                         f"{'pass' if k['passed'] else 'FAIL'} | "
                         f"{c['wall_s'] if i == 0 else ''} |")
    lines += ["", "## Cases", ""]
    for c in report["cases"]:
        lines += [f"### {c['case']}: {c['title']}", "", f"Reference: {c['reference']}.", ""]
        if c["values"]:
            lines += ["| figure | value |", "|---|---|"]
            lines += [f"| {v['name']} | {v['value']:.5g} {v['unit']} |" for v in c["values"]]
            lines.append("")
        if c["figure"]:
            lines += [f"![{c['case']}]({c['figure']})", ""]
    return "\n".join(lines) + "\n"


def write(out: Path, results: list[CaseResult], quick: bool, wall_s: float,
          commit: str | None = None) -> dict:
    """verification.json, verification.md and the figures into ``out`` (atomic); ``commit``:
    the source tree's when the cases started (default: now)."""
    from satsim.outputs.run_folder import atomic_directory
    from satsim.verify.figures import case_figure

    with atomic_directory(out) as tmp:
        for r in results:
            if r.series is not None:
                r.figure = f"{r.case}.png"
                case_figure(tmp / r.figure, r)
        report = as_json(results, quick, wall_s, commit)
        (tmp / "verification.json").write_text(json.dumps(report, indent=2) + "\n")
        (tmp / "verification.md").write_text(as_markdown(report))
    return report


def verify(out: Path, quick: bool, *, only=None, overrides=None, progress=None) -> dict:
    t0 = time.perf_counter()
    commit = _commit()  # the code that runs: later edits of the tree do not change it
    results = run(quick, only=only, overrides=overrides, progress=progress)
    return write(out, results, quick, time.perf_counter() - t0, commit)
