"""The cube with the core's transverse shear (``model.cube.shear: first_order``: Mindlin
triangles, rotations shared at the folds) against the shell FE reference with the same shear
(satsim.theory.cube_fe with shell_fe's MITC4 option; issue 27).

The paper's core (g13 = 73.8, g23 = 110.7 MPa): each face's ribbon along
``model.cube.ribbon``, which the model maps onto its triangles' row and column axes
(modelgen.cube.face_shear) and the reference onto its quads' element axes
(cube_fe.face_shells), each on its own.
"""

from __future__ import annotations

import numpy as np
import pytest

from satsim.analysis.frf import band_mean
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.theory import cube_fe, shell_fe
from satsim.theory import laminate_clt as clt
from satsim.theory.convergence import richardson

RIGID_HZ = 0.5
FE_MESHES = (12, 16, 24)
#: Richardson's order accepted from three FE meshes (MITC4 frequencies converge at 2); outside
#: it (near-crossing modes swap places between meshes) the finest mesh's value is taken.
ORDERS = (1.0, 4.0)
#: Bare box, first 30 elastic modes at 12 cells (issue 27 asks 2 %): measured on this
#: held-out 0.9 m / 30 kg box within 0.54 % (rigid) and 0.51 % (elastic) against FE
#: 12/16/24 with the default ribbons, 0.55 % and 0.71 % with every ribbon turned.
BOX_RTOL = 0.02
#: Six wheels, mean 1-100 Hz accelerations (issue 27: 5 %, reductions 3 points).
MEANS_RTOL = 0.05
REDUCTION_POINTS = 3.0
GRID = "{spacing: linear, start_hz: 1.0, stop_hz: 100.0, count: 100}"
#: Every face's ribbon on its other in-plane axis.
TURNED = ("model.cube.ribbon.bottom=z", "model.cube.ribbon.top=z", "model.cube.ribbon.side_x0=y",
          "model.cube.ribbon.side_x1=y", "model.cube.ribbon.side_z0=y",
          "model.cube.ribbon.side_z1=y")


def scenario(joint: str, *, wheels: bool, size: float = 1.145, mass: float = 50.0,
             extra: tuple[str, ...] = ()):
    sets = ["model.cube.shear=first_order", f"model.cube.size={size}",
            f"model.cube.plate_mass={mass}", "analysis.method=frequency_domain",
            f"analysis.frequencies_hz={GRID}", *extra]
    if not wheels:
        sets.append("model.wheels=[]")
    return validate(load_raw(f"scenarios/cube_{joint}.yaml", sets))


def fe_spec(sc, cells: int, wheels: bool):
    c = sc.model.cube
    es = clt.equivalent_shell(c.laminate)  # the references' own lamination theory
    shell = shell_fe.Shell(es.bending, es.poisson, es.membrane, c.plate_mass / c.size**2,
                           shear=clt.transverse_shear(c.laminate))
    return cube_fe.spec_from_model(sc.model, shell, cells, wheels=wheels)


def converged(values: dict[int, np.ndarray]) -> np.ndarray:
    h = np.array([1.0 / n for n in FE_MESHES])
    v = np.array([values[n] for n in FE_MESHES])
    fits = [richardson(h, v[:, i]) for i in range(v.shape[1])]
    return np.array([r.value if ORDERS[0] <= r.order <= ORDERS[1] else v[-1, i]
                     for i, r in enumerate(fits)])


@pytest.mark.parametrize("ribbon", ["default", "turned"])
@pytest.mark.parametrize("joint", ["rigid", "elastic"])
def test_bare_box_modes_match_the_shear_reference(joint, ribbon):
    sc = scenario(joint, wheels=False, size=0.9, mass=30.0,
                  extra=TURNED if ribbon == "turned" else ())
    _, _, lin = build(sc)
    f = linear.modes(lin, 42).frequencies_hz
    f = f[f > RIGID_HZ][:30]
    fe = {}
    for n in FE_MESHES:
        g = cube_fe.cube_modes(fe_spec(sc, n, wheels=False), 40).frequencies_hz
        fe[n] = g[g > RIGID_HZ][:33]  # three spare: a mode crossing in from above is sorted in
    ref = np.sort(converged(fe))[:30]
    np.testing.assert_allclose(f, ref, rtol=BOX_RTOL)


def test_the_ribbon_turns_the_elastic_box_modes_in_model_and_reference():
    """Turning every face's ribbon moves the elastic box's modes by up to ~6 % (the core is
    1.5 times stiffer in shear across its ribbon), in the model and the reference alike, and
    a model against a reference with the other ribbons is off by more than BOX_RTOL: the field
    reaches both, and the test above fails on a ribbon laid the wrong way."""
    f = {}
    for make in ("model", "reference"):
        for name, extra in (("default", ()), ("turned", TURNED)):
            sc = scenario("elastic", wheels=False, size=0.9, mass=30.0, extra=extra)
            if make == "model":
                g = linear.modes(build(sc)[2], 42).frequencies_hz
            else:
                g = cube_fe.cube_modes(fe_spec(sc, 16, wheels=False), 40).frequencies_hz
            f[make, name] = g[g > RIGID_HZ][:30]
    for make in ("model", "reference"):
        assert np.max(np.abs(f[make, "turned"] / f[make, "default"] - 1)) > 0.03
    assert np.max(np.abs(f["model", "default"] / f["reference", "turned"] - 1)) > BOX_RTOL
    assert np.max(np.abs(f["model", "turned"] / f["reference", "default"] - 1)) > BOX_RTOL


def test_model_and_reference_lay_the_ribbon_along_the_same_world_axis():
    from satsim.modelgen.box_mesh import FACES as MESH_FACES
    from satsim.modelgen.cube import face_shear

    sc = scenario("elastic", wheels=False, extra=TURNED[:3])
    ribbon = sc.model.cube.ribbon.model_dump()
    s_r, s_a = 2.0, 1.0
    model = face_shear(ribbon, s_r, s_a)
    shells = cube_fe.face_shells(cube_fe.CubeSpec(
        size=1.0, plate_mass=1.0, shell=shell_fe.Shell(1.0, 0.3, 1.0, 1.0, shear=(s_r, s_a)),
        cells=4, ribbon=ribbon))
    for name, _, e1, _ in cube_fe.FACES:
        axis = "xyz".index(ribbon[name])
        row_axis = MESH_FACES[name][2]
        along_model = model[name][0] if axis == row_axis else model[name][1]
        along_ref = shells[name].shear[0] if np.argmax(np.abs(e1)) == axis else \
            shells[name].shear[1]
        assert along_model == along_ref == s_r, name
    with pytest.raises(ValueError, match="ribbon.top"):
        face_shear({**ribbon, "top": "y"}, s_r, s_a)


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


@pytest.mark.parametrize("sets,field", [
    (["model.cube.ribbon.top=y"], r"model\.cube\.ribbon\.top: 'y' is the face's normal"),
    (["model.cube.ribbon.side_x1=x"], r"model\.cube\.ribbon\.side_x1: 'x' is the face's normal"),
    (["model.cube.laminate.core.ribbon=z"], r"model\.cube\.laminate\.core\.ribbon: not used"),
    (["model.cube.laminate.core.g13=0.0"], r"model\.cube\.laminate\.core\.g13"),
])
def test_bad_ribbon_or_core_is_refused_with_its_field(sets, field):
    from satsim.errors import ScenarioError

    with pytest.raises(ScenarioError, match=field):
        validate(load_raw("scenarios/cube_elastic.yaml", ["model.cube.shear=first_order", *sets]))
