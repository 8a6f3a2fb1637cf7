"""Pipeline: scenario -> generated model -> plant -> linearisation / sine dwell -> FRF records.

No files are written here; ``satsim.outputs`` writes what this returns.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from satsim.analysis.frf import OutputFrf, SweepFrf
from satsim.modelgen import GeneratedModel, generate
from satsim.scenario.schema import LumpedModel, Method, Scenario
from satsim.simulation import dwell, linear
from satsim.simulation.plant import Plant, compile_plant
from satsim.theory.chain import chain_response


@dataclass(frozen=True)
class CaseResult:
    """Everything one scenario case produced (one per study value)."""

    scenario: Scenario
    study_value: Any
    generated: GeneratedModel
    frf: SweepFrf
    modes: linear.Modes


def build(scenario: Scenario) -> tuple[GeneratedModel, Plant, linear.LinearModel]:
    """Generate, compile and linearise the scenario's model."""
    generated = generate(scenario)
    plant = compile_plant(generated)
    return generated, plant, linear.linearize(plant)


def exact_outputs(scenario: Scenario, freqs_hz: np.ndarray) -> dict[str, np.ndarray]:
    """Independent reference FRFs by output name, where the model kind has one."""
    model = scenario.model
    if isinstance(model, LumpedModel):
        chain = model.chain
        sol = chain_response([s.mass for s in chain], [s.stiffness for s in chain],
                             [s.damping for s in chain], freqs_hz)
        out = {"transmissibility": sol["transmissibility"]}
        out.update({f"accel_{s.name}": sol["acceleration"][:, i] for i, s in enumerate(chain)})
        return out
    return {}


def run_case(scenario: Scenario, *, study_value: Any = None,
             progress: Callable[[int], None] | None = None) -> CaseResult:
    """Run one scenario case: linear FRF always, sine dwell unless method is frequency_domain."""
    generated, plant, lin = build(scenario)
    freqs = scenario.analysis.frequencies()
    lin_h = linear.frf(lin, freqs)
    exact = exact_outputs(scenario, freqs)
    extra: dict[str, Any] = {}
    if scenario.analysis.method is Method.SINE_DWELL:
        result = dwell.sine_dwell(plant, lin, freqs, scenario.analysis, progress=progress)
        main, transient = result.response, result.transient_db
        extra["steps"] = int(result.steps.sum())
    else:
        main, transient = lin_h, None
        if progress:
            progress(len(freqs))
    outputs = tuple(
        OutputFrf(
            name=name, unit=unit, response=main[:, j], linear=lin_h[:, j],
            exact=exact.get(name),
            transient_db=None if transient is None else transient[:, j],
        )
        for j, (name, unit) in enumerate(zip(plant.output_names, plant.output_units))
    )
    sweep = SweepFrf(freqs_hz=freqs, outputs=outputs, method=scenario.analysis.method.value,
                     extra=extra)
    return CaseResult(scenario=scenario, study_value=study_value, generated=generated,
                      frf=sweep, modes=linear.modes(lin))
