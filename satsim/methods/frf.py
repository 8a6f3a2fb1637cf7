"""The FRF methods: ``sine_dwell`` and ``multisine`` (MuJoCo stepped through sines, the
linearised FRF beside them) and ``frequency_domain`` (the linearised FRF alone). Products:
frf.csv, frf.uff, frf.png, summary.json and, for the time-domain ones, log.mcap and
recording.rrd of the dwells."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from satsim.analysis.speed_map import quantity_units
from satsim.methods.base import AnalysisMethod, Case, Prepared, Reports
from satsim.modelgen import generate
from satsim.pipeline.frf import Built, CaseResult, build, run_case, run_frequencies
from satsim.progress import Progress
from satsim.scenario.methods import MethodRules, rules_of
from satsim.scenario.schema import Method, Scenario
from satsim.simulation.plant import compile_plant
from satsim.simulation.stability import check_timestep


class FrfMethod(AnalysisMethod):
    """One of the FRF methods (its rules say whether it steps MuJoCo)."""

    study_outputs = frozenset({"frf"})

    def __init__(self, rules: MethodRules):
        self.rules = rules

    def describe(self, scenario: Scenario) -> str:
        return f"{len(scenario.analysis.frequencies())} frequencies"

    def prepare(self, scenario: Scenario) -> Built:
        """Time domain: generated, compiled and linearised, the time step checked against
        the model's stability limit. Frequency domain: compiled (MuJoCo's own refusals)."""
        if self.rules.time_domain:
            built = build(scenario)
            check_timestep(built.linear, scenario.analysis, scenario.model)
            return built
        plant = compile_plant(generate(scenario))
        return Built(plant.source, plant)

    def run(self, cases: list[Case], prepared: list[Prepared], progress: Progress
            ) -> list[CaseResult]:
        results = []
        name = cases[0][1].name
        for k, (value, case) in enumerate(cases):  # a bar per stage, named after the case
            study = case.study
            progress.prefix = name + (f" case {k + 1}/{len(cases)} ({study.parameter} = "
                                      f"{value})" if study else "")
            built = prepared[k] if isinstance(prepared[k], Built) else None
            results.append(run_case(case, study_value=value, progress=progress, built=built))
        return results

    def write(self, folder: Path, scenario: Scenario, result: list[CaseResult],
              scenario_text: str, started: float) -> dict[str, Any]:
        from satsim.outputs.frf.plots import plot_frf
        from satsim.outputs.frf.summary import build_summary
        from satsim.outputs.frf.tables import write_frf_csv
        from satsim.outputs.frf.uff import write_frf_uff

        sweeps = [(r.study_value, r.frf) for r in result]
        study_col = scenario.study.parameter if scenario.study else None
        write_frf_csv(folder / "frf.csv", sweeps, study_col)
        write_frf_uff(folder, result, study_parameter=study_col)
        if scenario.outputs.plot:
            label = (scenario.study.label or scenario.study.parameter) if scenario.study \
                else None
            plot_frf(folder / "frf.png", sweeps, title=scenario.name, study_label=label)
        if scenario.outputs.log.mcap or scenario.outputs.log.rerun:
            from satsim.outputs.logs import write_logs

            write_logs(folder, scenario_text=scenario_text, scenario=scenario, results=result)
        return build_summary(scenario, result, wall_time_s=time.perf_counter() - started)

    def reports(self, scenario: Scenario, prepared: Prepared) -> Reports:
        return Reports(quantity_units(prepared.generated.report_list()),
                       tuple(float(f) for f in run_frequencies(scenario)))

    def evaluate(self, scenario: Scenario) -> CaseResult:
        return run_case(scenario)


SINE_DWELL = FrfMethod(rules_of(Method.SINE_DWELL.value))
FREQUENCY_DOMAIN = FrfMethod(rules_of(Method.FREQUENCY_DOMAIN.value))
MULTISINE = FrfMethod(rules_of(Method.MULTISINE.value))

