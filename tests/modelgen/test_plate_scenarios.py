"""The shipped plate scenarios load, build without MuJoCo warnings, step, and use the default mesh."""

from __future__ import annotations

import warnings
from pathlib import Path

import mujoco
import numpy as np
import pytest

from satsim.modelgen import generate
from satsim.modelgen.plate_mesh import DEFAULT_CELLS
from satsim.scenario.load import load_scenario
from satsim.scenario.schema import Boundary
from satsim.simulation import linear, stability
from satsim.simulation.plant import compile_plant

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
PLATE_SCENARIOS = ["plate_modes_ss.yaml", "plate_modes_clamped.yaml", "plate_restrained.yaml",
                   "plate_elastic_modes.yaml", "nafems_fv12.yaml"]


@pytest.mark.parametrize("name", PLATE_SCENARIOS)
def test_plate_scenario_builds_and_steps(name):
    scenario = load_scenario(SCENARIOS / name)
    plate = scenario.model.plate
    assert plate.mesh is None and plate.cells == DEFAULT_CELLS  # the density form, default
    generated = generate(scenario)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plant = compile_plant(generated)
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]
    for _ in range(300):
        mujoco.mj_step(m, d)
    assert all(w.number == 0 for w in d.warning)
    assert np.all(np.isfinite(d.qpos))
    outputs = [o.name for o in generated.outputs]
    assert "accel_center" in outputs
    assert ("transmissibility" in outputs) == (plate.boundary is Boundary.ELASTIC)
    # a time-domain run would accept the scenario's timestep (within the stability margin)
    lim = stability.check_timestep(linear.linearize(plant), scenario.analysis)
    assert lim.allowed_s is None or scenario.analysis.timestep_s <= lim.allowed_s
