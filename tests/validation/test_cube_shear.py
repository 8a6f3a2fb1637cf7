"""The cube with the core's transverse shear (``model.cube.shear: first_order``: Mindlin
triangles, rotations shared at the folds) against the shell FE reference with the same shear
(satsim.theory.cube_fe with shell_fe's MITC4 option; issue 27).

The core here is made isotropic in shear (g13 = g23, their geometric mean): the model lays
the laminate's x along each face's row axis and the reference along its element axis e1,
which differ on three faces; with an isotropic core the two describe the same structure.
"""

from __future__ import annotations

import numpy as np
import pytest

from satsim.analysis.frf import band_mean
from satsim.modelgen import laminate as lam
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.theory import cube_fe, shell_fe
from satsim.theory.convergence import richardson

G_CORE = float(np.sqrt(0.0738e9 * 0.1107e9))
RIGID_HZ = 0.5
FE_MESHES = (12, 16, 24)
#: Bare box, first 30 elastic modes at 12 cells (issue 27 asks 2 %): measured on this
#: held-out 0.9 m / 30 kg box within 0.56 % (rigid) and 0.95 % (elastic) against FE
#: 12/16/24; on the main job's 1.145 m box 0.49 % and 0.91 % against FE 16/24/32.
BOX_RTOL = 0.02
#: Six wheels, mean 1-100 Hz accelerations (issue 27: 5 %, reductions 3 points): measured
#: within 1.0 % and 0.25 points against FE 16/24/32 (main job's cube, 12 cells).
MEANS_RTOL = 0.05
REDUCTION_POINTS = 3.0
GRID = "{spacing: linear, start_hz: 1.0, stop_hz: 100.0, count: 100}"


def scenario(joint: str, *, wheels: bool, size: float = 1.145, mass: float = 50.0):
    sets = ["model.cube.shear=first_order", f"model.cube.laminate.core.g13={G_CORE}",
            f"model.cube.laminate.core.g23={G_CORE}", f"model.cube.size={size}",
            f"model.cube.plate_mass={mass}", "analysis.method=frequency_domain",
            f"analysis.frequencies_hz={GRID}"]
    if not wheels:
        sets.append("model.wheels=[]")
    return validate(load_raw(f"scenarios/cube_{joint}.yaml", sets))


def fe_spec(sc, cells: int, wheels: bool):
    c = sc.model.cube
    es = lam.equivalent_shell(c.laminate)
    shell = shell_fe.Shell(es.bending, es.poisson, es.membrane, c.plate_mass / c.size**2,
                           shear=lam.transverse_shear_stiffness(c.laminate))
    return cube_fe.spec_from_model(sc.model, shell, cells, wheels=wheels)


def converged(values: dict[int, np.ndarray]) -> np.ndarray:
    h = np.array([1.0 / n for n in FE_MESHES])
    v = np.array([values[n] for n in FE_MESHES])
    out = np.array([richardson(h, v[:, i]).value for i in range(v.shape[1])])
    return np.where(np.isfinite(out), out, v[-1])


@pytest.mark.parametrize("joint", ["rigid", "elastic"])
def test_bare_box_modes_match_the_shear_reference(joint):
    sc = scenario(joint, wheels=False, size=0.9, mass=30.0)
    _, _, lin = build(sc)
    f = linear.modes(lin, 42).frequencies_hz
    f = f[f > RIGID_HZ][:30]
    fe = {}
    for n in FE_MESHES:
        g = cube_fe.cube_modes(fe_spec(sc, n, wheels=False), 36).frequencies_hz
        fe[n] = g[g > RIGID_HZ][:30]
    ref = np.sort(converged(fe))
    np.testing.assert_allclose(f, ref, rtol=BOX_RTOL)


def test_six_wheel_means_and_reductions_match_the_shear_reference():
    means, ref = {}, {}
    for joint in ("rigid", "elastic"):
        case = run_case(scenario(joint, wheels=True))
        f = case.frf.freqs_hz
        means[joint] = np.array([band_mean(f, np.abs(case.frf.output(f"accel_{s}").response),
                                           1.0, 100.0) for s in ("top", "side")])
        fe = {}
        for n in FE_MESHES:
            m = cube_fe.mean_accel_1_100hz(fe_spec(scenario(joint, wheels=True), n, True),
                                           method="reduced")
            fe[n] = np.array([m["top"], m["side"]])
        ref[joint] = converged(fe)
        np.testing.assert_allclose(means[joint], ref[joint], rtol=MEANS_RTOL)
    reduction = 100 * (1 - means["elastic"] / means["rigid"])
    ref_reduction = 100 * (1 - ref["elastic"] / ref["rigid"])
    assert np.all(np.abs(reduction - ref_reduction) < REDUCTION_POINTS)


def test_shear_cube_steps_without_warnings_below_its_limit():
    import mujoco

    from satsim.scenario.schema import Integrator
    from satsim.simulation import stability
    from satsim.simulation.plant import compile_plant

    raw = load_raw("scenarios/cube_elastic.yaml", ["model.cube.shear=first_order",
                                                     "model.cube.cells=6"])
    sc = validate(raw)
    _, plant, lin = build(sc)
    limit = stability.step_limit(lin, Integrator.EULER).limit_s
    stepped = validate(load_raw("scenarios/cube_elastic.yaml", [
        "model.cube.shear=first_order", "model.cube.cells=6",
        f"analysis.timestep_s={0.9 * limit!r}"]))
    from satsim.modelgen import generate

    plant = compile_plant(generate(stepped))
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = 1e-3 * plant.G[0]
    mujoco.mj_step(m, d, 400)
    assert all(w.number == 0 for w in d.warning)
    assert np.all(np.isfinite(d.qpos)) and np.max(np.abs(d.qvel)) < 1.0


@pytest.mark.parametrize("joint", ["rigid", "elastic"])
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_rigid_rotation_of_the_box_stores_no_energy(joint, axis):
    """Every vertex turned with the box (slides u = theta x r, hinges theta along their axes):
    no bending, shear or joint tendon stretches, so the faces' slopes and the shared fold
    rotations agree with rigid motion."""
    import mujoco

    from satsim.modelgen import generate
    from satsim.simulation.plant import compile_plant

    sc = validate(load_raw(f"scenarios/cube_{joint}.yaml", [
        "model.cube.shear=first_order", "model.cube.cells=4", "model.wheels=[]"]))
    m = compile_plant(generate(sc)).model
    d = mujoco.MjData(m)
    theta = np.zeros(3)
    theta[axis] = 1e-3
    for j in range(m.njnt):
        adr = m.jnt_qposadr[j]
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            d.qpos[adr] = theta @ m.jnt_axis[j]
        elif m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE:
            d.qpos[adr] = np.cross(theta, m.body_pos[m.jnt_bodyid[j]]) @ m.jnt_axis[j]
    mujoco.mj_forward(m, d)
    assert np.max(np.abs(d.ten_length)) < 1e-12
