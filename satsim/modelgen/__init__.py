"""Model generation stage: a validated scenario in, MJCF plus input/output names out."""

from satsim.modelgen.cube import cube_mjcf
from satsim.modelgen.isolator import isolator_mjcf
from satsim.modelgen.lumped import chain_mjcf
from satsim.modelgen.plate import plate_mjcf
from satsim.modelgen.plate_isolator import plate_isolator_mjcf
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.schema import CubeModel, IsolatorModel, LumpedModel, PlateModel, Scenario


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


__all__ = ["GeneratedModel", "OutputSpec", "SensorTerm", "SpringForceTerm", "generate"]
