"""``speed_map``: the steady response to every wheel's disturbance orders at every speed of
the map, from the model linearised about the spinning wheels (no time stepping); worst case,
RSS and coherent sums. Products: speed_map.csv, summary.json, a PNG per quantity."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from satsim.analysis.speed_map import quantity_units
from satsim.methods.base import AnalysisMethod, Case, Prepared, Reports
from satsim.modelgen import runup_model
from satsim.pipeline.frf import Built
from satsim.pipeline.speed_map import SpeedMapResult, run_speed_map
from satsim.progress import Progress
from satsim.scenario.methods import rules_of
from satsim.scenario.schema import Method, Scenario
from satsim.simulation.plant import compile_plant


class SpeedMapMethod(AnalysisMethod):
    rules = rules_of(Method.SPEED_MAP.value)
    study_outputs = frozenset({"speed_map"})

    def describe(self, scenario: Scenario) -> str:
        sm = scenario.analysis.speed_map
        return f"speed map, {sm.count} speeds up to {sm.top_speed_rpm():g} rpm"

    def prepare(self, scenario: Scenario) -> Built:
        """The model it linearises (balanced rotors: the loads are applied), compiled."""
        plant = compile_plant(runup_model(scenario, balanced=True).generated)
        return Built(plant.source, plant)

    def run(self, cases: list[Case], prepared: list[Prepared], progress: Progress
            ) -> SpeedMapResult:
        plant = prepared[0].plant if isinstance(prepared[0], Built) else None
        return run_speed_map(cases[0][1], plant=plant, progress=progress)

    def write(self, folder: Path, scenario: Scenario, result: SpeedMapResult,
              scenario_text: str, started: float) -> dict[str, Any]:
        from satsim.outputs.speed_map.write import write_speed_map

        return write_speed_map(folder, result, plot=scenario.outputs.plot,
                               wall_time_s=time.perf_counter() - started)

    def reports(self, scenario: Scenario, prepared: Prepared) -> Reports:
        """Its quantities (``analysis.speed_map.quantities``: the reports of the balanced
        run-up model) at no frequencies."""
        return Reports(quantity_units(prepared.generated.report_list()))

    def evaluate(self, scenario: Scenario) -> SpeedMapResult:
        return run_speed_map(scenario)


SPEED_MAP = SpeedMapMethod()
