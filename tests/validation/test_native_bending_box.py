"""The cube with MuJoCo 4.2's own flex bending (a comparison model: bench/native_bending.py,
docs/flex_bending.md): a folded flex must be at rest and move rigidly without force, or the
comparison of its modes with satsim's measures an artefact."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from satsim.modelgen.cube import cube_mjcf
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant

#: Rigid-body modes of the free box: zero up to the finite-difference linearisation (Hz).
RIGID_MODE_HZ = 0.1


@pytest.mark.parametrize("joint", ["rigid", "elastic"])
def test_folded_flex_box_is_at_rest_and_moves_rigidly(joint):
    sc = validate(load_raw(f"scenarios/cube_{joint}.yaml",
                           ["model.cube.shear=kirchhoff", "model.wheels=[]", "model.cube.cells=5", "model.cube.size=0.9",
                            "model.cube.plate_mass=30.0", "analysis.method=frequency_domain"]))
    generated = cube_mjcf(sc.model, sc.analysis, name="cr1", native_bending=True)
    plant = compile_plant(generated)
    m = plant.model
    assert m.nflex == (1 if joint == "rigid" else 2)  # one folded flex (and the bottom)
    assert m.ntendon == (0 if joint == "rigid" else 124)  # no bending tendons; edge springs
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert np.max(np.abs(d.qfrc_passive)) < 1e-8
    f = linear.modes(linear.linearize(plant), 12).frequencies_hz
    assert np.all(f[:6] < RIGID_MODE_HZ) and f[6] > 100 * RIGID_MODE_HZ
