"""The speed map's solver (simulation.speed_response): the reduced basis against one sparse
factorisation per speed point, and the affine speed model against direct linearisations."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.excitation.imbalance import disturbance_model, wheel_phases
from satsim.modelgen import runup_model
from satsim.pipeline.speed_map import _columns
from satsim.scenario import load_raw, validate
from satsim.simulation import spinning
from satsim.simulation import speed_response as sr
from satsim.simulation.plant import compile_plant

#: Reduced vs direct outputs, relative to each column's largest output: the basis is
#: accepted at a relative residual of RTOL = 1e-4, and the outputs' error is of that order or
#: below (measured 1.9e-5 on this 4-cell cube at a largest residual of 2.7e-5, since the
#: end-corrected edge masses; 4.7e-6 of the largest response on the 12-cell cube). Held to the
#: solver's own tolerance, as the FRF's Krylov projection (tests/simulation/test_sparse_linear.py).
REDUCED_VS_DIRECT = sr.RTOL
#: The affine speed model against a direct linearisation, relative to the largest entry:
#: the spin enters K and the sensor maps, beyond the gyroscopic C, only through small
#: terms of higher order in the speed (3e-8 measured at 300 / 650 rad/s on this cube), which
#: ``SpeedModel.linearity_error`` reports for every run.
AFFINE_RTOL = 1e-6


@pytest.fixture(scope="module")
def cube():
    raw = copy.deepcopy(load_raw(SCENARIOS / "cube_elastic_speedmap.yaml"))
    raw["model"]["cube"]["cells"] = 4
    scenario = validate(raw)
    plant = compile_plant(runup_model(scenario, balanced=True).generated)
    return scenario, plant


def test_reduced_equals_direct(cube):
    scenario, plant = cube
    speeds = np.linspace(1000, 8000, 60)[:, None] * 2 * np.pi / 60
    model = sr.speed_model(plant, (tuple(range(6)),), float(speeds.max()), n_wheels=6)
    cols = _columns(disturbance_model(scenario.excitation.imbalance), (1.0,),
                    wheel_phases(scenario), [0] * 6, plant.G.shape[0])
    solved = sr.speed_responses(model, speeds, cols, direct=False)
    fast = solved.values
    ref = sr.speed_responses(model, speeds, cols, direct=True).values
    assert solved.max_residual <= sr.RTOL and solved.basis_size < plant.model.nv
    scale = np.abs(ref).max(axis=(0, 2), keepdims=True)
    assert np.all(np.abs(fast - ref) <= REDUCED_VS_DIRECT * scale)


def test_speed_model_is_the_linearisation_at_each_speed(cube):
    """Two speed groups: K, C and the sensor maps of the affine model at arbitrary speeds
    against MuJoCo's linearisation with the hinges at those speeds."""
    _, plant = cube
    groups = ((0, 1, 2), (3, 4, 5))
    model = sr.speed_model(plant, groups, 800.0, n_wheels=6)
    at = np.array([300.0, 650.0])
    lin = spinning.linearize_spinning(plant, np.repeat(at, 3))
    K, C = model.matrices(at)
    for got, want in ((K, lin.sparse[0]), (C, lin.sparse[2])):
        assert abs(got - want).max() <= AFFINE_RTOL * abs(want).max()
    for got, want in zip(model.sensor_maps(at), (lin.Sq, lin.Sv, lin.Sa)):
        assert np.abs(got - want).max() <= AFFINE_RTOL * max(np.abs(want).max(), 1e-300)
