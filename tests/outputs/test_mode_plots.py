"""Mode-shape PNG of a plate (satsim.outputs.modes.plots)."""

from __future__ import annotations

import numpy as np

from satsim.modelgen import plate as gen
from satsim.outputs.modes.plots import plate_normal_shapes, plot_mode_shapes
from satsim.scenario.schema import Analysis, Plate, PlateModel
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant


def test_mode_shapes_and_png(tmp_path):
    model = PlateModel(kind="plate", plate=Plate(size=[0.6, 0.4], mass=5.0, mesh=[8, 6],
                                                 boundary="simply_supported"))
    analysis = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                        integrator="Euler")
    plant = compile_plant(gen.plate_mjcf(model, analysis, name="plot"))
    modes = linear.modes(linear.linearize(plant), 8)
    xz, _, w = plate_normal_shapes(plant.model, modes.shapes[:, :6])
    mesh = gen.design(model, analysis).mesh
    np.testing.assert_allclose(xz, mesh.vertices, atol=1e-12)
    assert np.all(w[mesh.pinned] == 0)
    # the fundamental (1,1) mode has one sign over the whole plate and peaks at the centre
    w1 = w[:, 0] * np.sign(w[mesh.center, 0])
    assert np.all(w1[~mesh.pinned] > 0) and np.argmax(w1) == mesh.center
    out = tmp_path / "modes.png"
    plot_mode_shapes(out, plant.model, modes, count=6, title="SS plate")
    assert out.stat().st_size > 10_000
