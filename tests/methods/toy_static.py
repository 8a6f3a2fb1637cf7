"""A toy analysis method, whole in this one module plus its registry line (the last line):
the static deflection of every degree of freedom under the drive inputs' forces,
q = K^-1 B f, from the linearised generated model. Its own section
``analysis.static_deflection`` sets the force. Products: deflection.csv, summary.json."""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Annotated, Any

import mujoco
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from satsim.methods import AnalysisMethod, register
from satsim.pipeline.frf import Built, build
from satsim.scenario.methods import MethodRules


class StaticSettings(BaseModel):
    """``analysis.static_deflection``: the force of every drive input (N)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    force_n: Annotated[float, Field(strict=True, gt=0, le=1e6)] = 1.0


class StaticDeflection(AnalysisMethod):
    rules = MethodRules("static_deflection", what="a static deflection",
                        settings=StaticSettings)
    study_outputs = frozenset({"value"})

    def describe(self, scenario) -> str:
        return f"static deflection under {self._force(scenario):g} N per input"

    @staticmethod
    def _force(scenario) -> float:
        own = scenario.analysis.settings()
        return own.force_n if own is not None else StaticSettings().force_n

    def prepare(self, scenario) -> Built:
        return build(scenario)

    def run(self, cases, prepared, progress) -> dict[str, float]:
        scenario = cases[0][1]
        progress.stage("static solve")
        built = prepared[0] if isinstance(prepared[0], Built) else build(scenario)
        return self._deflection(scenario, built)

    def _deflection(self, scenario, built: Built) -> dict[str, float]:
        lin, m = built.linear, built.plant.model
        f = np.full(lin.B.shape[1], self._force(scenario))
        q = np.linalg.solve(lin.K, lin.B @ f)
        names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, int(m.dof_jntid[d]))
                 for d in range(m.nv)]
        return {f"deflection_{n}": float(x) for n, x in zip(names, q)}

    def write(self, folder: Path, scenario, result, scenario_text: str,
              started: float) -> dict[str, Any]:
        with open(folder / "deflection.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["quantity", "deflection_m"])
            w.writerows(result.items())
        return {"scenario": scenario.name, "deflection_m": result,
                "wall_time_s": time.perf_counter() - started}

    def reports(self, scenario, prepared):
        from satsim.methods import Reports

        names = self._deflection(scenario, prepared if prepared.linear is not None
                                 else build(scenario))
        return Reports({n: "m" for n in names})

    def evaluate(self, scenario) -> dict[str, float]:
        return self._deflection(scenario, build(scenario))

    def values(self, result: dict[str, float]) -> dict[str, float]:
        return result


METHOD = register(StaticDeflection())
