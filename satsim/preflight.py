"""Every check a run makes before it steps, in one place: a validated case -> the model it steps.

``satsim validate``, ``run``, ``generate`` and the study loader all call ``prepare`` (or
``check``); the schema (``satsim.scenario``) has already checked what the data alone decides
(types, ranges, the fields each ``analysis.method`` needs), the method's own ``prepare``
(``satsim.methods``) adds what needs the generated model (that MuJoCo compiles it, its
linearisation against the time step, a run-up's speed schedule) and keeps what it built, so
that what is checked is what runs.
"""

from __future__ import annotations

from satsim.methods import Prepared, method_of
from satsim.modelgen import GeneratedModel
from satsim.scenario.schema import Scenario


def prepare(scenario: Scenario) -> Prepared:
    """The checked case: what its method built (``.generated``: the model ``satsim run``
    steps and writes to ``model.xml``).

    Raises:
      ScenarioError: what the run would refuse before stepping, one line per problem naming
        the key path, the bad value and what is allowed.
    """
    return method_of(scenario).prepare(scenario)


def check(scenario: Scenario) -> GeneratedModel:
    """The model ``satsim run`` steps for this validated case (``prepare``'s, nothing kept)."""
    return prepare(scenario).generated
