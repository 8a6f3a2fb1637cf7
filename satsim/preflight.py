"""Every check a run makes before it steps, in one place: a validated case -> the model it steps.

``satsim validate``, ``run``, ``generate`` and the study loader all call ``check``; the schema
(``satsim.scenario``) has already checked what the data alone decides (types, ranges, the
fields each ``analysis.method`` needs), this adds what needs the generated model (that
MuJoCo compiles it), its linearisation (the time step of a time-domain FRF against the model's stability limit) or the
run-up's speed schedule. What ``check`` returns is the MJCF that ``satsim run`` steps and
writes to ``model.xml``: the FRF methods' generated model, or a run-up's driven rotor model.
"""

from __future__ import annotations

from dataclasses import dataclass

from satsim.modelgen import GeneratedModel, generate, runup_model
from satsim.pipeline.frf import build
from satsim.pipeline.runup import check_runup
from satsim.scenario.schema import TIME_DOMAIN_FRF_METHODS, Method, Scenario
from satsim.simulation.linear import LinearModel
from satsim.simulation.plant import Plant, compile_model, compile_plant
from satsim.simulation.stability import check_timestep


def check(scenario: Scenario) -> GeneratedModel:
    """The model ``satsim run`` steps for this validated case.

    Raises:
      ScenarioError: what the run would refuse before stepping, one line per problem naming
        the key path, the bad value and what is allowed.
    """
    return prepare(scenario).generated


@dataclass(frozen=True)
class Prepared:
    """A checked case: the model it steps, and (time-domain FRF methods) the compiled plant and
    linearisation the check made, for the run to reuse (``pipeline.frf.run_case(built=...)``)."""

    generated: GeneratedModel
    built: tuple[GeneratedModel, Plant, LinearModel] | None = None
    #: The frequency-domain method's compiled model (``pipeline.frf.run_case(plant=...)``).
    plant: Plant | None = None


def prepare(scenario: Scenario) -> Prepared:
    """``check``, keeping what it built (see Prepared)."""
    a = scenario.analysis
    if a.method is Method.RUN_UP:
        check_runup(scenario)
        generated = runup_model(scenario).generated
        compile_model(generated.xml)  # MuJoCo's own refusals (e.g. a mass below mjMINVAL)
        return Prepared(generated)
    if a.method is Method.SPEED_MAP:  # the model it linearises: balanced rotors
        plant = compile_plant(runup_model(scenario, balanced=True).generated)
        return Prepared(plant.source, plant=plant)
    if a.method in TIME_DOMAIN_FRF_METHODS:  # the step must be stable: needs the linear model
        built = build(scenario)
        check_timestep(built[2], a, scenario.model)
        return Prepared(built[0], built)
    plant = compile_plant(generate(scenario))  # MuJoCo's own refusals, as compile_model
    return Prepared(plant.source, plant=plant)
