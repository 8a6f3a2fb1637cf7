"""The speed map against the spinning FE cube (satsim/theory/cube_speed_map.py) on a held-out
payload: another mass, inertia, position, height, mount count, radius and stiffness than the
shipped jitter map's (which `satsim verify`, case speed_map_fe, checks at full size)."""

from __future__ import annotations

import numpy as np
from conftest import SCENARIOS

from satsim.pipeline.speed_map import run_speed_map
from satsim.scenario import load_raw, validate
from satsim.theory import cube_fe, cube_speed_map, shell_fe
from satsim.theory import laminate_clt as clt

PAYLOAD = {"mass": 12.0, "inertia": [0.15, 0.2, 0.12], "position": [0.4, 0.58], "height": 0.18,
           "mounts": {"count": 4, "radius": 0.12, "stiffness": 8.0e5, "damping": 40.0}}
#: The Kirchhoff cube: with the core's shear a point mount's local compliance does not
#: converge with the mesh (docs/payload.md), without it the FE's peak does (16 vs 24 quads:
#: 0.3 % in height, 0.06 % in speed). The claims of docs/speed_map.md: the rocking peak within
#: 6 %, its speed within 2 % (measured at 12 cells against 16 quads: -3.2 %, +0.7 %).
PEAK_RTOL = 0.06
SPEED_RTOL = 0.02
FE_QUADS = 16
FE_SPEEDS = 700


def test_held_out_payloads_rocking_peak_matches_the_spinning_fe_cube():
    raw = load_raw(SCENARIOS / "cube_elastic_speedmap.yaml",
                   ["model.cube.shear=kirchhoff", "analysis.speed_map.count=120"])
    raw["model"]["payload"] = PAYLOAD
    sc = validate(raw)
    r = run_speed_map(sc)
    rpm, los = r.speeds_rpm[:, 0], r.tables["los_payload"].worst
    k = int(np.argmax(los))

    model, imb = sc.model, sc.excitation.imbalance
    es = clt.equivalent_shell(model.cube.laminate)
    shell = shell_fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                           mass_per_area=model.cube.plate_mass / model.cube.size**2)
    cube = cube_speed_map.SpinningCube(cube_fe.spec_from_model(model, shell, FE_QUADS),
                                       rpm.max(), imb.static, imb.dynamic)
    grid = np.linspace(rpm.min(), rpm.max(), FE_SPEEDS)
    ref = cube.responses(grid)
    at, top = cube_speed_map.peak(cube, grid, ref.worst("los_payload", r.delta_rad),
                                  lambda x: x.worst("los_payload", r.delta_rad))
    assert 1200.0 < at < 2500.0  # the payload's rocking mode, not another peak
    np.testing.assert_allclose(los[k], top, rtol=PEAK_RTOL)
    np.testing.assert_allclose(rpm[k], at, rtol=SPEED_RTOL)
