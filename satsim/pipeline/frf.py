"""Pipeline: scenario -> generated model -> plant -> linearisation / sine dwell -> FRF records.

No files are written here; ``satsim.outputs`` writes what this returns.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np

from satsim.analysis.frf import OutputFrf, SweepFrf, relative_change_db, resultant
from satsim.modelgen import GeneratedModel, generate
from satsim.progress import SILENT, Progress
from satsim.scenario.schema import Boundary, IsolatorModel, LumpedModel, Method, Scenario
from satsim.simulation import dwell, linear, multisine, records, stability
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
    traces: tuple[records.Trace, ...] = ()  # decimated dwell samples, when logs are on
    #: input name -> (n_freqs x n_outputs) complex FRF of every output (``generated.outputs``
    #: order) per unit of that input: the run's main result (time domain, else linear).
    components: dict[str, np.ndarray] = field(default_factory=dict)
    #: The compiled model the case ran (outputs describe it without compiling it again).
    plant: Plant | None = None


class Built(NamedTuple):
    """What a method's check built for its run: the generated model, its compiled plant and
    (when made) the linearisation, whose time step the check has then checked."""

    generated: GeneratedModel
    plant: Plant
    linear: linear.LinearModel | None = None


def build(scenario: Scenario, plant: Plant | None = None) -> Built:
    """Generate, compile and linearise the scenario's model (``plant``: compiled already)."""
    if plant is None:
        plant = compile_plant(generate(scenario))
    return Built(plant.source, plant, linear.linearize(plant))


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


def report_response(h: np.ndarray) -> np.ndarray:
    """(n_freqs x n_components) -> (n_freqs,) magnitude ``resultant(h)``, phase of h_0: a
    report's FRF from its components' (frf.csv's column)."""
    if h.shape[1] == 1:
        return h[:, 0]
    return resultant(h) * np.exp(1j * np.angle(h[:, 0]))


def run_frequencies(scenario: Scenario) -> np.ndarray:
    """The frequencies a run reports: the grid, or the multisine lines nearest it."""
    freqs = scenario.analysis.frequencies()
    if scenario.analysis.method == Method.MULTISINE:
        return multisine.design(freqs, scenario.analysis).freqs_hz
    return freqs


@dataclass
class _Swept:
    """Each driven input's FRFs: input -> (linear H, time-domain H or None, the two halves
    whose change is the residual transient or None); time steps; kept traces."""

    per_input: dict[str, tuple[np.ndarray, np.ndarray | None, tuple | None]] = \
        field(default_factory=dict)
    steps: int = 0
    traces: list[records.Trace] = field(default_factory=list)


def _time_domain(scenario: Scenario, built: Built, freqs: np.ndarray, names: list[str],
                 lin_all: np.ndarray, unit_states: np.ndarray, progress: Progress) -> _Swept:
    """The sine dwells (every input in one batch over the threads) or each input's
    multisine, beside the linearised FRF ``lin_all`` (n_freqs x n_outputs x n_inputs)."""
    plant, lin, a = built.plant, built.linear, scenario.analysis
    log = scenario.outputs.log
    record = records.Recording(log.frames_per_period, log.periods) if log.mcap or log.rerun \
        else None
    out = _Swept()
    if a.method == Method.SINE_DWELL:
        progress.stage("sine dwells, " + (f"{len(names)} inputs x " if len(names) > 1 else "")
                       + f"{len(freqs)} lines", len(names) * dwell.simulated_time(freqs, a),
                       "s simulated", resolution=0.1)
        results = dwell.sine_dwells(plant, lin, freqs, a,
                                    input_indices=[plant.input_index(n) for n in names],
                                    progress=progress.advance, record=record)
        for name, res in zip(names, results):
            out.traces.extend(res.traces)
            out.per_input[name] = (lin_all[:, :, plant.input_index(name)], res.response,
                                   (res.response + res.residual, res.response))
            out.steps += int(res.steps.sum())
        return out
    for name in names:
        j = plant.input_index(name)
        progress.stage(f"multisine {name}, {len(freqs)} lines",
                       multisine.simulated_time(freqs, a), "s simulated", resolution=0.1)
        res = multisine.run_multisine(plant, lin, freqs, a, input_index=j,
                                      progress=progress.advance, record=record,
                                      unit_states=unit_states[:, :, j])
        out.traces.extend(res.traces)
        out.per_input[name] = (lin_all[:, :, j], res.response, res.check)
        out.steps += res.steps
    return out


def _output_frfs(scenario: Scenario, built: Built, freqs: np.ndarray, swept: _Swept
                 ) -> tuple[OutputFrf, ...]:
    """Each report's resultant FRF (time domain, else linear) beside its references."""
    plant, generated = built.plant, built.generated
    exact = exact_outputs(scenario, freqs)
    lumped = lumped_references(scenario, freqs)
    outputs = []
    for rep in generated.report_list():
        lin_h, dwell_h, halves = swept.per_input[rep.input]
        cols = [plant.output_index(c) for c in rep.components]
        linear_r = report_response(lin_h[:, cols])
        transient = None
        if halves is not None:  # the complex change of the components, re the response
            a, b = (x[:, cols] for x in halves)
            transient = relative_change_db(a, b, dwell_h[:, cols])
        outputs.append(OutputFrf(
            name=rep.name, unit=rep.unit,
            response=linear_r if dwell_h is None else report_response(dwell_h[:, cols]),
            linear=linear_r, exact=exact.get(rep.name),
            reference=lumped.get(rep.name, (None, None))[0],
            reference_label=lumped.get(rep.name, (None, None))[1],
            transient_db=transient,
        ))
    return tuple(outputs)


def run_case(scenario: Scenario, *, study_value: Any = None,
             progress: Progress = SILENT, built: Built | None = None) -> CaseResult:
    """Run one scenario case: linear FRF always, sine dwell unless method is frequency_domain.

    Each drive input that a report uses is swept on its own (one sweep per input).
    ``progress`` hears the stages: linearising, the linearised FRF (lines), the sine dwells
    or each input's multisine (simulated seconds). ``built``: what the method's check built
    (``satsim.methods``): its plant is not generated and compiled again, and a linearisation
    in it (whose time step the check checked) is not made or checked again.
    """
    progress.stage("linearising")
    time_domain = scenario.analysis.rules.time_domain
    if built is None or built.linear is None:
        built = build(scenario, built.plant if built is not None else None)
        if time_domain:
            stability.check_timestep(built.linear, scenario.analysis, scenario.model)
    freqs = run_frequencies(scenario)
    progress.stage("linearised FRF", len(freqs), "lines")
    lin_all, unit_states = linear.frf_all(built.linear, freqs, keep_states=True,
                                          progress=progress.advance)
    names = list(dict.fromkeys(r.input for r in built.generated.report_list()))
    if time_domain:
        swept = _time_domain(scenario, built, freqs, names, lin_all, unit_states, progress)
    else:
        swept = _Swept({n: (lin_all[:, :, built.plant.input_index(n)], None, None)
                        for n in names})
    sweep = SweepFrf(freqs_hz=freqs, outputs=_output_frfs(scenario, built, freqs, swept),
                     method=scenario.analysis.method,
                     extra={"steps": swept.steps, "inputs": len(swept.per_input)})
    return CaseResult(scenario=scenario, study_value=study_value, generated=built.generated,
                      frf=sweep, modes=built.linear.default_modes, traces=tuple(swept.traces),
                      components={n: (lin_h if h is None else h)
                                  for n, (lin_h, h, _) in swept.per_input.items()},
                      plant=built.plant)
