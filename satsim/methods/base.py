"""The interface every analysis method implements (``AnalysisMethod``), and the records it
passes: what a check built (``Prepared``) and what a case reports to a study (``Reports``).

A method is one module: its scenario declaration (``rules``: a
``satsim.scenario.methods.MethodRules``), its check that builds what the run needs once
(``prepare``), its run (``run``; ``evaluate`` for a study case), and the products it writes
(``write``). ``satsim.methods.register`` makes it known to ``satsim validate``, ``run``,
``generate``, ``study`` and ``optimize``.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from satsim.modelgen import GeneratedModel
from satsim.progress import Progress
from satsim.scenario.methods import MethodRules
from satsim.scenario.schema import Scenario

#: A case of a run: (study value or None, the case's validated scenario).
Case = tuple[Any, Scenario]


class Prepared(Protocol):
    """What a method's check built: at least the model the run steps and ``satsim run``
    writes to ``model.xml``; whatever else the method built, for its run to reuse."""

    @property
    def generated(self) -> GeneratedModel: ...


@dataclass(frozen=True)
class Checked:
    """A check's result without what it built (studies keep only this, to bound memory)."""

    generated: GeneratedModel


@dataclass(frozen=True)
class Reports:
    """What a case of a scenario reports to a study.

    Attributes:
      units: name -> unit of every quantity an output can name (FRF outputs, speed-map
        quantities, a method's scalars).
      freqs_hz: the frequencies its FRF reports (none without an FRF).
    """

    units: dict[str, str]
    freqs_hz: tuple[float, ...] = ()


class AnalysisMethod(abc.ABC):
    """One ``analysis.method``. Subclasses set ``rules`` and implement the abstract methods."""

    rules: MethodRules
    #: Which kinds of study output its cases serve: "frf" (band means, peaks and modes of an
    #: FRF case), "speed_map" (a speed map's quantities), "value" (its own scalars, ``values``).
    study_outputs: frozenset[str] = frozenset()

    @property
    def name(self) -> str:
        return self.rules.name

    @abc.abstractmethod
    def describe(self, scenario: Scenario) -> str:
        """One phrase for ``satsim validate`` (e.g. "120 frequencies")."""

    @abc.abstractmethod
    def prepare(self, scenario: Scenario) -> Prepared:
        """Every check the run makes before stepping that needs the generated model (that
        MuJoCo compiles it, a time step against its stability limit, ...), keeping what it
        built. Raises ScenarioError naming the key path of each problem."""

    @abc.abstractmethod
    def run(self, cases: list[Case], prepared: list[Prepared], progress: Progress) -> Any:
        """Run every case (``prepared``: ``prepare`` of each); the result ``write`` takes.
        ``progress`` is a ``satsim.outputs.progress.StageBars`` (its ``prefix`` names the
        case)."""

    @abc.abstractmethod
    def write(self, folder: Path, scenario: Scenario, result: Any, scenario_text: str,
              started: float) -> dict[str, Any]:
        """Write the method's product files into ``folder`` (a scratch run folder) and return
        the summary (``summary.json``; ``wall_time_s`` counted from ``started``, a
        ``time.perf_counter()`` value)."""

    def reports(self, scenario: Scenario, prepared: Prepared) -> Reports:
        """What a study case of ``scenario`` reports (default: nothing; no study outputs)."""
        return Reports({})

    def evaluate(self, scenario: Scenario) -> Any:
        """One study case's run, no files (default: refused by ``rules.studies``)."""
        raise NotImplementedError(f"analysis.method {self.name!r} does not run in studies")

    def values(self, result: Any) -> dict[str, float]:
        """The method's own scalars of a study case's result, by name (study output kind
        ``value``); default none."""
        return {}
