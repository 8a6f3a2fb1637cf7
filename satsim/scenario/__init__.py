"""Scenario stage: YAML in, validated ``Scenario`` out."""

from satsim.scenario.load import load_raw, load_scenario, study_cases, validate
from satsim.scenario.schema import Scenario

__all__ = ["Scenario", "load_raw", "load_scenario", "study_cases", "validate"]
