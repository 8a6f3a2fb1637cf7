"""A time step above the model's stability limit is refused before stepping; a simulation that
diverges anyway stops with a message naming the element, the step and the fix."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.cli import main
from satsim.errors import SimulationDiverged
from satsim.pipeline.frf import build
from satsim.scenario import load_raw, validate
from satsim.simulation import dwell


def _euler_limit_of_chain(chain) -> float:
    """Largest h with 4M - h^2 K - 2h C positive semi-definite (semi-implicit Euler's bound
    for M q'' + C q' + K q = 0), by bisection on the chain's own matrices (theory.chain)."""
    from scipy.linalg import eigvalsh

    from satsim.theory.chain import chain_matrices

    M, K, C = chain_matrices([s.mass for s in chain], [s.stiffness for s in chain],
                             [s.damping for s in chain])
    lo, hi = 0.0, 1.0
    for _ in range(100):
        h = 0.5 * (lo + hi)
        lo, hi = (h, hi) if eigvalsh(4 * M - h * h * K - 2 * h * C).min() >= 0 else (lo, h)
    return lo


def test_explicit_step_too_large_is_refused_before_stepping(tmp_path, capsys):
    # The 3-stage chain's plate mode (87.7 Hz) under Euler needs h < 2/omega = 3.6 ms; with the
    # damping, the bound from the chain's matrices (0.9 of it is allowed) is lower still.
    out = tmp_path / "run"
    code = main(["run", str(SCENARIOS / "lumped_3stage_y.yaml"), "--out", str(out), "--quiet",
                 "--set", "analysis.integrator=Euler", "--set", "analysis.timestep_s=0.005",
                 "--set", "analysis.frequencies_hz=[1.0, 2.0]"])
    err = capsys.readouterr().err
    assert code == 2, err
    limit = 0.9 * _euler_limit_of_chain(
        validate(load_raw(SCENARIOS / "lumped_3stage_y.yaml")).model.chain)
    assert (f"analysis.timestep_s: 0.005 s exceeds the Euler stability limit of this model, "
            f"{limit:.3g} s (highest natural frequency 87.72 Hz") in err
    assert not out.exists() and not list(tmp_path.iterdir())


def test_diverging_dwell_names_dof_step_and_limit():
    # Stepped past the check (the dwell called directly): the run stops at the first chunk
    # with non-finite or exploding states and says which DOF, which step and what to change.
    raw = load_raw(SCENARIOS / "lumped_3stage_y.yaml",
                   ["analysis.integrator=Euler", "analysis.timestep_s=0.005",
                    "analysis.frequencies_hz=[1.0, 2.0]"])
    scenario = validate(raw)
    _, plant, lin = build(scenario)
    with pytest.raises(SimulationDiverged) as info:
        dwell.sine_dwell(plant, lin, np.array([1.0]), scenario.analysis)
    msg = str(info.value)
    assert "simulation diverged (sine dwell at 1 Hz) at step" in msg
    assert "joint 'plate_slide', body 'plate'" in msg
    assert "analysis.timestep_s < 2/omega_max = 0.00363 s" in msg
