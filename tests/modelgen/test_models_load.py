"""Generated MJCF: compiles and steps without MuJoCo warnings; shipped examples are current."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from conftest import ROOT, SCENARIOS

from satsim.modelgen import generate
from satsim.scenario import load_scenario

MODELS = ROOT / "models"


def step_without_warnings(xml: str, nstep: int = 200) -> None:
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    data.ctrl[:] = 1.0
    mujoco.mj_step(model, data, nstep)
    assert np.all(np.isfinite(data.qpos))
    warned = [mujoco.mjtWarning(i).name for i in range(len(data.warning))
              if data.warning[i].number > 0]
    assert not warned, warned


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.stem)
def test_generated_model_steps(path):
    step_without_warnings(generate(load_scenario(path)).xml)


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.xml")), ids=lambda p: p.stem)
def test_shipped_example_is_current(path):
    """models/<name>.xml is what `satsim generate scenarios/<name>.yaml` writes today."""
    scenario = SCENARIOS / f"{path.stem}.yaml"
    assert scenario.is_file(), f"no scenario for {path.name}"
    assert path.read_text() == generate(load_scenario(scenario)).xml
    step_without_warnings(path.read_text())
