"""Model generation stage: a validated scenario in, MJCF plus input/output names out."""

from satsim.modelgen.isolator import isolator_mjcf
from satsim.modelgen.lumped import chain_mjcf
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.schema import IsolatorModel, LumpedModel, Scenario


def generate(scenario: Scenario) -> GeneratedModel:
    """Dispatch on ``scenario.model.kind``."""
    model = scenario.model
    if isinstance(model, LumpedModel):
        return chain_mjcf(model, scenario.analysis, name=scenario.name)
    if isinstance(model, IsolatorModel) and model.plate is None:
        return isolator_mjcf(model, scenario.analysis, name=scenario.name)
    raise TypeError(f"no generator for model kind {model.kind!r}")  # schema prevents this


__all__ = ["GeneratedModel", "OutputSpec", "SensorTerm", "SpringForceTerm", "generate"]
