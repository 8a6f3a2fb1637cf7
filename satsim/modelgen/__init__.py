"""Model generation stage: a validated scenario in, MJCF plus input/output names out
(``generate``; a run-up's driven rotors on top: ``runup_model``)."""

from satsim import numerical
from satsim.excitation.imbalance import dynamic_phases
from satsim.modelgen.cube import cube_mjcf
from satsim.modelgen.isolator import isolator_mjcf
from satsim.modelgen.lumped import chain_mjcf
from satsim.modelgen.plate import plate_mjcf
from satsim.modelgen.plate_isolator import plate_isolator_mjcf
from satsim.modelgen.rotor import RotorModel, runup_mjcf
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.models import mount_of
from satsim.scenario.schema import (
    CubeModel,
    ImbalanceMethod,
    IsolatorModel,
    LumpedModel,
    Mount,
    PlateModel,
    Scenario,
    SpeedControl,
)


@numerical.stage("model generation")
def generate(scenario: Scenario) -> GeneratedModel:
    """Dispatch on ``scenario.model.kind``."""
    model = scenario.model
    if isinstance(model, LumpedModel):
        return chain_mjcf(model, scenario.analysis, name=scenario.name)
    if isinstance(model, PlateModel):
        return plate_mjcf(model, scenario.analysis, name=scenario.name)
    if isinstance(model, IsolatorModel):
        if model.plate is None:
            return isolator_mjcf(model, scenario.analysis, name=scenario.name)
        return plate_isolator_mjcf(model, scenario.analysis, name=scenario.name)
    if isinstance(model, CubeModel):
        return cube_mjcf(model, scenario.analysis, name=scenario.name)
    raise TypeError(f"no generator for model kind {model.kind!r}")  # schema prevents this


def runup_model(scenario: Scenario, *, mount: str | None = None,
                balanced: bool = False) -> RotorModel:
    """The MJCF a run-up simulates: the generated model with driven, imbalanced rotors
    (``rotor.runup_mjcf``); ``balanced``: the same without the rotors' imbalance (the model
    that is linearised). ``mount`` overrides ``model.mount`` (``scenario.models.mount_of``)."""
    mount = mount_of(scenario.model, mount)
    imb = scenario.excitation.imbalance
    physical = imb.method is ImbalanceMethod.PHYSICAL and not balanced
    run_up = scenario.analysis.run_up
    prescribed = run_up.profile.control == SpeedControl.PRESCRIBED
    return runup_mjcf(generate(scenario), static=imb.static, dynamic=imb.dynamic,
                      physical=physical, prescribed=prescribed, rigid=mount == Mount.RIGID,
                      motor_reaction=run_up.motor_reaction,
                      dynamic_phases=dynamic_phases(scenario))


__all__ = ["GeneratedModel", "OutputSpec", "SensorTerm", "SpringForceTerm", "generate",
           "runup_model"]
