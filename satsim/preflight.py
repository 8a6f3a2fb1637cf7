"""Every check a run makes before it steps, in one place: a validated case -> the model it steps.

``satsim validate``, ``run``, ``generate`` and the study loader all call ``check``; the schema
(``satsim.scenario``) has already checked what the data alone decides (types, ranges, the
fields each ``analysis.method`` needs), this adds what needs the generated model or the
run-up's speed schedule. What ``check`` returns is the MJCF that ``satsim run`` steps and
writes to ``model.xml``: the FRF methods' generated model, or a run-up's driven rotor model.
"""

from __future__ import annotations

from satsim.modelgen import GeneratedModel, generate
from satsim.runup import check_runup, runup_model
from satsim.scenario.schema import Method, Scenario


def check(scenario: Scenario) -> GeneratedModel:
    """The model ``satsim run`` steps for this validated case.

    Raises:
      ScenarioError: what the run would refuse before stepping, one line per problem naming
        the key path, the bad value and what is allowed.
    """
    if scenario.analysis.method is Method.RUN_UP:
        check_runup(scenario)
        return runup_model(scenario).generated
    return generate(scenario)
