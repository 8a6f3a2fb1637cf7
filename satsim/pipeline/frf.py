"""Pipeline: scenario -> generated model -> plant -> linearisation / sine dwell -> FRF records.

No files are written here; ``satsim.outputs`` writes what this returns.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from satsim.analysis.frf import OutputFrf, SweepFrf, relative_change_db, resultant
from satsim.modelgen import GeneratedModel, generate
from satsim.progress import SILENT, Progress
from satsim.scenario.schema import Boundary, IsolatorModel, LumpedModel, Method, Scenario
from satsim.simulation import dwell, linear, multisine, stability
from satsim.simulation.plant import Plant, compile_plant
from satsim.theory import paper
from satsim.theory.chain import chain_response


@dataclass(frozen=True)
class CaseResult:
    """Everything one scenario case produced (one per study value)."""

    scenario: Scenario
    study_value: Any
    generated: GeneratedModel
    frf: SweepFrf
    modes: linear.Modes
    traces: tuple[dwell.Trace, ...] = ()  # decimated dwell samples, when logs are on
    #: input name -> (n_freqs x n_outputs) complex FRF of every output (``generated.outputs``
    #: order) per unit of that input: the run's main result (time domain, else linear).
    components: dict[str, np.ndarray] = field(default_factory=dict)
    #: The compiled model the case ran (outputs describe it without compiling it again).
    plant: Plant | None = None


def build(scenario: Scenario, plant: Plant | None = None
          ) -> tuple[GeneratedModel, Plant, linear.LinearModel]:
    """Generate, compile and linearise the scenario's model (``plant``: compiled already)."""
    if plant is None:
        plant = compile_plant(generate(scenario))
    return plant.source, plant, linear.linearize(plant)


def lumped_references(scenario: Scenario, freqs_hz: np.ndarray
                      ) -> dict[str, tuple[np.ndarray, str]]:
    """The paper's lumped-model curves beside isolator runs, by report name (Figs. 3, 12)."""
    model = scenario.model
    if not isinstance(model, IsolatorModel):
        return {}
    if model.plate is None:
        support, boundary = "ground", {}
    elif model.plate.boundary is Boundary.ELASTIC:
        support = "elastic"
    else:
        support, boundary = "restrained", {}
    out = {}
    for axis in "xyz":
        if support == "elastic":
            e = model.plate.elastic
            boundary = ({"boundary_k": e.normal_stiffness, "boundary_c": e.normal_damping}
                        if axis == "y" else
                        {"boundary_k": e.inplane_stiffness, "boundary_c": e.inplane_damping})
        out[f"transmissibility_{axis}"] = paper.lumped_transmissibility(axis, support, freqs_hz,
                                                                        **boundary)
    return out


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


def _resultant(h: np.ndarray) -> np.ndarray:
    """(n_freqs x n_components) -> (n_freqs,) magnitude ``resultant(h)``, phase of h_0."""
    if h.shape[1] == 1:
        return h[:, 0]
    return resultant(h) * np.exp(1j * np.angle(h[:, 0]))


def run_frequencies(scenario: Scenario) -> np.ndarray:
    """The frequencies a run reports: the grid, or the multisine lines nearest it."""
    freqs = scenario.analysis.frequencies()
    if scenario.analysis.method is Method.MULTISINE:
        return multisine.design(freqs, scenario.analysis).freqs_hz
    return freqs


def run_case(scenario: Scenario, *, study_value: Any = None,
             progress: Progress = SILENT,
             built: tuple[GeneratedModel, Plant, linear.LinearModel] | None = None,
             plant: Plant | None = None) -> CaseResult:
    """Run one scenario case: linear FRF always, sine dwell unless method is frequency_domain.

    Each drive input that a report uses is swept on its own (one sweep per input).
    ``progress`` hears the stages: linearising, the linearised FRF (lines), the sine dwells
    or each input's multisine (simulated seconds). ``built``: ``build(scenario)`` made
    and its time step checked already (``preflight.prepare``), neither done again;
    ``plant``: the scenario's model compiled already (not generated and compiled again).
    """
    progress.stage("linearising")
    generated, plant, lin = built or build(scenario, plant)
    method = scenario.analysis.method
    if built is None and method in (Method.SINE_DWELL, Method.MULTISINE):
        stability.check_timestep(lin, scenario.analysis, scenario.model)  # preflight checked what it built
    freqs = run_frequencies(scenario)
    reports = generated.report_list()
    exact = exact_outputs(scenario, freqs)
    lumped = lumped_references(scenario, freqs)
    dwell_on = method in (Method.SINE_DWELL, Method.MULTISINE)
    per_input: dict[str, tuple[np.ndarray, np.ndarray | None, tuple | None]] = {}
    steps = 0
    traces: list[dwell.Trace] = []
    log = scenario.outputs.log
    record = (dwell.Recording(log.frames_per_period, log.periods)
              if dwell_on and (log.mcap or log.rerun) else None)
    progress.stage("linearised FRF", len(freqs), "lines")
    lin_all, unit_states = linear.frf_all(lin, freqs, keep_states=True,
                                          progress=progress.advance)
    names = list(dict.fromkeys(r.input for r in reports))
    dwells = {}
    if method is Method.SINE_DWELL:  # every input's dwells in one batch over the threads
        progress.stage("sine dwells, " + (f"{len(names)} inputs x " if len(names) > 1 else "")
                       + f"{len(freqs)} lines",
                       len(names) * dwell.simulated_time(freqs, scenario.analysis),
                       "s simulated", resolution=0.1)
        results = dwell.sine_dwells(plant, lin, freqs, scenario.analysis,
                                    input_indices=[plant.input_index(n) for n in names],
                                    progress=progress.advance, record=record)
        dwells = dict(zip(names, results))
    for name in names:
        j = plant.input_index(name)
        lin_h = lin_all[:, :, j]
        if method is Method.MULTISINE:
            progress.stage(f"multisine {name}, {len(freqs)} lines",
                           multisine.simulated_time(freqs, scenario.analysis), "s simulated",
                           resolution=0.1)
            res = multisine.run_multisine(plant, lin, freqs, scenario.analysis, input_index=j,
                                          progress=progress.advance, record=record,
                                          unit_states=unit_states[:, :, j])
            traces.extend(res.traces)
            per_input[name] = (lin_h, res.response, res.check)
            steps += res.steps
        elif dwell_on:
            result = dwells[name]
            traces.extend(result.traces)
            per_input[name] = (lin_h, result.response,
                               (result.response + result.residual, result.response))
            steps += int(result.steps.sum())
        else:
            per_input[name] = (lin_h, None, None)
    outputs = []
    for rep in reports:
        lin_h, dwell_h, halves = per_input[rep.input]
        cols = [plant.output_index(c) for c in rep.components]
        linear_r = _resultant(lin_h[:, cols])
        transient = None
        if halves is not None:  # the complex change of the components, re the response
            a, b = (x[:, cols] for x in halves)
            transient = relative_change_db(a, b, dwell_h[:, cols])
        outputs.append(OutputFrf(
            name=rep.name, unit=rep.unit,
            response=linear_r if dwell_h is None else _resultant(dwell_h[:, cols]),
            linear=linear_r, exact=exact.get(rep.name),
            reference=lumped.get(rep.name, (None, None))[0],
            reference_label=lumped.get(rep.name, (None, None))[1],
            transient_db=transient,
        ))
    sweep = SweepFrf(freqs_hz=freqs, outputs=tuple(outputs),
                     method=scenario.analysis.method.value,
                     extra={"steps": steps, "inputs": len(per_input)})
    return CaseResult(scenario=scenario, study_value=study_value, generated=generated,
                      frf=sweep, modes=lin.default_modes, traces=tuple(traces),
                      components={n: (lin_h if h is None else h)
                                  for n, (lin_h, h, _) in per_input.items()},
                      plant=plant)
