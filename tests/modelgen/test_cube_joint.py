"""The elastic cube's joint springs sit at their perimeter points (satsim.modelgen.cube.spread).

References: the points' arc lengths (k + 1/2) P / n, and the paper's totals (K, C per
direction) that the springs must add up to.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.modelgen import generate
from satsim.modelgen.box_mesh import box_mesh
from satsim.modelgen.cube import perimeter_vertices, spread
from satsim.scenario import load_raw, validate


@pytest.mark.parametrize("cells,count", [(4, 60), (8, 64), (12, 60), (12, 7)])
def test_points_interpolate_between_neighbouring_perimeter_vertices(cells, count):
    L = 1.145
    mesh = box_mesh(L, cells, 10.0, separate=("bottom",))
    ids, s = perimeter_vertices(mesh, "bottom", L)
    arc = dict(zip(ids.tolist(), s.tolist()))
    P = 4 * L
    for k, point in enumerate(spread(ids, s, count, P)):
        target = (k + 0.5) * P / count
        vertices = [v for v, _ in point]
        weights = np.array([w for _, w in point])
        assert 1 <= len(point) <= 2
        assert weights.sum() == pytest.approx(1.0, abs=1e-12)
        assert np.all(weights > 0)
        pos = [arc[v] if arc[v] > 0 or target < P / 2 else P for v in vertices]
        assert float(weights @ np.array(pos)) == pytest.approx(target, abs=1e-9 * L)
        if len(point) == 2:  # neighbours along the perimeter
            order = ids.tolist()
            step = (order.index(vertices[1]) - order.index(vertices[0])) % len(order)
            assert step == 1


def test_joint_tendons_add_up_to_the_paper_totals():
    scenario = validate(load_raw(SCENARIOS / "cube_elastic.yaml"))
    e = scenario.model.cube.elastic
    root = ET.fromstring(generate(scenario).xml)
    tendons = [t for t in root.iter("fixed") if t.get("name", "").startswith("edge_")]
    assert len(tendons) == e.normal_points + e.inplane_points
    total = {"x": 0.0, "y": 0.0, "z": 0.0}
    for t in tendons:
        axis = t.get("name").rsplit("_", 1)[1]
        total[axis] += float(t.get("stiffness"))
        coefs = np.array([float(j.get("coef")) for j in t.iter("joint")])
        assert all(j.get("joint").endswith(f"_{axis}") for j in t.iter("joint"))
        assert coefs[coefs > 0].sum() == pytest.approx(1.0, abs=1e-12)  # bottom plate's point
        assert coefs[coefs < 0].sum() == pytest.approx(-1.0, abs=1e-12)  # side plate's point
    assert total["y"] == pytest.approx(e.normal_stiffness, rel=1e-12)
    assert total["x"] == pytest.approx(e.inplane_stiffness, rel=1e-12)
    assert total["z"] == pytest.approx(e.inplane_stiffness, rel=1e-12)
