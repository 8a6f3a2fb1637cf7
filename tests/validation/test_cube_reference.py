"""The MuJoCo cube at its default mesh against the independent shell FE reference (issue 13):
the Kirchhoff option (``model.cube.shear: kirchhoff``) against the Kirchhoff (DKQ) reference;
the default cube with the core's shear is checked in test_cube_shear.py.

The reference (satsim.theory.cube_fe: DKQ/QM6 flat shells, no MuJoCo, its own geometry) is
itself checked against plate theory and the two-span L-plate in tests/theory/test_cube_fe.py; here
its converged value is the Richardson extrapolation of three of its meshes (observed order
~2, docs/cube_reference.md). Acceptance, issue 13: bare box, rigid and elastic bottom, first
30 non-rigid modes within 2 %; with the six wheel units, mean_accel_1_100hz top and side
within 5 % and the elastic-vs-rigid reductions within 3 points; on a cube of another size and
plate mass too.
"""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import band_mean
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.theory import cube_fe, shell_fe
from satsim.theory import laminate_clt as clt
from satsim.theory.convergence import richardson

#: Issue 13: modes of the bare box within 2 % of the converged reference, rigid and elastic
#: bottom, on the shipped cube and one of another size and plate mass (measured at 12 cells:
#: rigid 0.91 %, elastic 1.66 %, 0.9 m elastic 1.69 %; the elastic box's free-edged bottom plate
#: was 2.1-2.7 % low with area-lumped masses, within 0.7 % with the end-corrected ones,
#: docs/cube.md).
MODES_RTOL = 0.02
#: Issue 13: mean accelerations within 5 %, reductions within 3 percentage points, on the
#: shipped cube and a held-out one; the shipped cube's README claim (2.3 %, 0.6 points against
#: the FE's Richardson value) lives in `satsim verify` (case cube_means).
MEAN_RTOL = 0.05
REDUCTION_POINTS = 3.0
MODE_COUNT = 30
#: FE meshes (quads per edge) of the Richardson reference for modes.
FE_MESHES = (12, 16, 24)
#: FE mesh of the mean-acceleration reference: within 0.2 % of the FE's own Richardson value
#: (0.0475324 vs 0.047446 rigid top, docs/cube_reference.md), small beside MEAN_RTOL.
FE_MEAN_MESH = 16
RIGID_HZ = 0.5
BAND = "{spacing: linear, start_hz: 1.0, stop_hz: 100.0, count: 100}"


def cube(joint: str, *, wheels: bool, size: float | None = None, mass: float | None = None):
    # the Kirchhoff option, as this reference (the default shear cube: test_cube_shear.py)
    sets = ["model.cube.shear=kirchhoff", "analysis.method=frequency_domain",
            f"analysis.frequencies_hz={BAND}"]
    if not wheels:
        sets.append("model.wheels=[]")
    if size is not None:
        sets += [f"model.cube.size={size}", f"model.cube.plate_mass={mass}"]
    return validate(load_raw(SCENARIOS / f"cube_{joint}.yaml", sets))


def fe_spec(scenario, cells: int, *, wheels: bool) -> cube_fe.CubeSpec:
    model = scenario.model
    es = clt.equivalent_shell(model.cube.laminate)
    shell = shell_fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                           mass_per_area=model.cube.plate_mass / model.cube.size**2)
    return cube_fe.spec_from_model(model, shell, cells, wheels=wheels)


def reference_modes(scenario) -> np.ndarray:
    runs = []
    for c in FE_MESHES:
        f = cube_fe.cube_modes(fe_spec(scenario, c, wheels=False), MODE_COUNT + 6).frequencies_hz
        runs.append(f[f > RIGID_HZ][:MODE_COUNT])
    h = 1.0 / np.array(FE_MESHES, float)
    ref = np.array([richardson(h, [r[i] for r in runs]).value for i in range(MODE_COUNT)])
    # Non-monotone triples: the finest mesh. Sorted: a pair and a single mode of the elastic
    # box (27-29, ~161 Hz) change order between the FE's meshes.
    return np.sort(np.where(np.isfinite(ref), ref, runs[-1]))


def mujoco_modes(scenario) -> np.ndarray:
    _, _, lin = build(scenario)
    f = linear.modes(lin, MODE_COUNT + 12).frequencies_hz
    return f[f > RIGID_HZ][:MODE_COUNT]


@pytest.mark.slow
@pytest.mark.parametrize("joint,size,mass", [("rigid", None, None), ("elastic", None, None),
                                             ("elastic", 0.9, 30.0)])
def test_bare_box_modes_match_the_shell_reference(joint, size, mass):
    sc = cube(joint, wheels=False, size=size, mass=mass)
    assert sc.model.wheels == []
    got, ref = mujoco_modes(sc), reference_modes(sc)
    err = got / ref - 1
    print(f"{joint} {size}: max |error| {100 * np.max(np.abs(err)):.2f} % "
          f"(mode {int(np.argmax(np.abs(err))) + 1})")
    np.testing.assert_allclose(got, ref, rtol=MODES_RTOL)


def mujoco_means(scenario) -> dict[str, float]:
    case = run_case(scenario)
    f = case.frf.freqs_hz
    return {s: band_mean(f, np.abs(case.frf.output(f"accel_{s}").response), 1.0, 100.0)
            for s in ("top", "side")}


@pytest.mark.slow
@pytest.mark.parametrize("size,mass", [(None, None), (1.3, 70.0)])
def test_mean_accelerations_and_elastic_reduction_match_the_shell_reference(size, mass):
    """The shipped cube and one of another size and plate mass (1.3 m, 70 kg per plate; the
    wheel grid's fractions of the edge do not fit a 0.9 m box): measured within 2.3 % and
    1.7 %, reductions within 0.6 points."""
    got, ref = {}, {}
    for joint in ("rigid", "elastic"):
        sc = cube(joint, wheels=True, size=size, mass=mass)
        got[joint] = mujoco_means(sc)
        ref[joint] = cube_fe.mean_accel_1_100hz(fe_spec(sc, FE_MEAN_MESH, wheels=True),
                                                method="reduced")
        for s in ("top", "side"):
            assert got[joint][s] == pytest.approx(ref[joint][s], rel=MEAN_RTOL), (joint, s)
    for s in ("top", "side"):
        red = {k: 100 * (1 - v["elastic"][s] / v["rigid"][s]) for k, v in
               (("mujoco", got), ("fe", ref))}
        assert abs(red["mujoco"] - red["fe"]) < REDUCTION_POINTS, (s, red)
        assert red["mujoco"] > 40.0  # the elastic bottom isolates (the paper's claim)
