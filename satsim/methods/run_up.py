"""``run_up``: the wheels swept along a speed profile in the time domain, order-tracked
against speed beside the linearised spinning model's steady state. Products: runup.csv,
summary.json, plots, and log.mcap / recording.rrd of the sweep."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from satsim.methods.base import AnalysisMethod, Case, Prepared
from satsim.pipeline.runup import RunUpBuilt, RunUpResult, prepare_runup, run_runup
from satsim.progress import Progress
from satsim.scenario.methods import rules_of
from satsim.scenario.schema import Method, Scenario


class RunUpMethod(AnalysisMethod):
    rules = rules_of(Method.RUN_UP.value)

    def describe(self, scenario: Scenario) -> str:
        p = scenario.analysis.run_up.profile
        return f"run-up {p.start_rpm:g} -> {p.stop_rpm:g} rpm in {p.duration_s:g} s"

    def prepare(self, scenario: Scenario) -> RunUpBuilt:
        """The run-up's checks (``check_runup``) and its two compiled models."""
        return prepare_runup(scenario)

    def run(self, cases: list[Case], prepared: list[Prepared], progress: Progress
            ) -> RunUpResult:
        built = prepared[0] if isinstance(prepared[0], RunUpBuilt) else None
        return run_runup(cases[0][1], progress=progress, built=built)

    def write(self, folder: Path, scenario: Scenario, result: RunUpResult,
              scenario_text: str, started: float) -> dict[str, Any]:
        from satsim.outputs.runup.files import write_runup

        if scenario.outputs.log.mcap or scenario.outputs.log.rerun:
            from satsim.outputs.logs.runup import write_runup_logs

            write_runup_logs(folder, scenario_text=scenario_text, result=result)
        return write_runup(folder, result, plot=scenario.outputs.plot,
                           wall_time_s=time.perf_counter() - started)


RUN_UP = RunUpMethod()
