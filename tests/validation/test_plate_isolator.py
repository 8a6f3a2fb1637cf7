"""Flywheel isolator on a plate with restrained or elastic edges (paper Figs. 3 and 12)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import band_mean_db, to_db
from satsim.modelgen import generate
from satsim.modelgen.types import GroundReactionTerm, OutputSpec
from satsim.pipeline.frf import run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant

#: Time domain vs the linearised FRF of the same model (issue acceptance: 0.5 dB).
TD_VS_LINEAR_TOL_DB = 0.5


def scenario(name: str, cells: int | None = None, **analysis):
    """The shipped scenario with ``analysis`` updated (and the plate at ``cells``)."""
    raw = load_raw(SCENARIOS / f"{name}.yaml")
    raw["analysis"].update(analysis)
    if cells is not None:
        raw["model"]["plate"]["cells"] = cells
    return validate(raw)


def test_elastic_boundary_lowers_vertical_transmissibility():
    """The paper's claim: elastic edges transmit less than restrained ones, 30-200 Hz, in Y."""
    grid = {"spacing": "linear", "start_hz": 1.0, "stop_hz": 200.0, "count": 200}
    means = {}
    for name in ("plate_rigid", "plate_elastic"):
        case = run_case(scenario(name, method="frequency_domain", frequencies_hz=grid))
        o = case.frf.output("transmissibility_y")
        means[name] = band_mean_db(case.frf.freqs_hz, o.response, 30.0, 200.0)
    assert means["plate_elastic"] < means["plate_rigid"] - 10.0, means


def test_elastic_reaction_springs_equal_momentum_balance():
    """The edge springs' summed force equals drive - dP/dt (Newton) for the elastic plate."""
    sc = scenario("plate_elastic")
    gen = generate(sc)
    extra = tuple(OutputSpec(f"newton_{a}", "N/N", (GroundReactionTerm(c),))
                  for c, a in enumerate("xyz"))
    plant = compile_plant(dataclasses.replace(gen, outputs=gen.outputs + extra))
    lin = linear.linearize(plant)
    freqs = np.array([3.0, 12.0, 40.0, 150.0])
    for drive in "xyz":
        H = linear.frf(lin, freqs, plant.input_index(f"drive_{drive}"))
        for a in "xyz":
            springs = H[:, plant.output_index(f"reaction_{a}")]
            newton = H[:, plant.output_index(f"newton_{a}")]
            np.testing.assert_allclose(springs, newton, rtol=1e-4, atol=1e-6)


@pytest.mark.parametrize("name", ["plate_rigid", "plate_elastic"])
def test_time_domain_matches_linear(name):
    # The stepped model against its own linearisation: a coarser plate (8 cells) than shipped
    # keeps the run short; nothing in the comparison depends on the mesh.
    sc = scenario(name, cells=8, method="multisine",
                  frequencies_hz={"spacing": "linear", "start_hz": 10.0, "stop_hz": 200.0,
                                  "count": 20},
                  multisine={"resolution_hz": 10.0, "periods": 3})
    case = run_case(sc)
    for axis in "xyz":
        o = case.frf.output(f"transmissibility_{axis}")
        err = np.abs(o.db - to_db(o.linear))
        assert np.max(err) < TD_VS_LINEAR_TOL_DB, (axis, err)
