"""Plates with transverse shear (``model.plate.shear: first_order``: Mindlin triangles over the
vertices' deflection and rotation joints) against the shear-deformable reference
satsim.theory.mindlin_plate (issue 27).

The reference is independent of the generator (MITC4 quadrilaterals on its own grid) and takes
the laminate's D, nu and S from its own lamination theory (satsim.theory.laminate_clt, checked
against satsim.modelgen.laminate and textbook limits in tests/theory/test_laminate_clt.py). The plate here is a
held-out size and mass (no shipped scenario has it).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from satsim.errors import ScenarioError
from satsim.modelgen import plate as gen
from satsim.scenario import load_raw, validate
from satsim.scenario.ranges import ALLOW_KEY
from satsim.scenario.schema import Analysis, Core, ElasticEdges, Laminate, Plate, PlateModel
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant
from satsim.theory import laminate_clt as clt
from satsim.theory import mindlin_plate as mp

SIZE, MASS = (0.8, 0.6), 20.0
ANALYSIS = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                    integrator="Euler")
EDGE_KINDS = {"simply_supported": "ss_hard", "clamped": "clamped", "free": "free"}
#: First six modes at the default mesh and rotary-inertia scale (32) against the reference with
#: the section's own rotary inertia (issue 27 asks 2 %). Measured on this plate 2026-12-22:
#: SS 1.04 %, clamped 0.95 %, free 1.86 %, soft SS 1.10 %, all of them low: the 32x rotary
#: inertia lowers a mode by about 31 (I / rho_h) k^2 / 2 (the element's own error at scale 4:
#: within 0.48 %, ELEMENT_RTOL).
SIX_MODES_RTOL = 0.02
#: The same at rotary_inertia_scale 4, where the scaling moves the modes by under 0.2 %: what is
#: left is the triangles' discretisation (measured within 0.48 % for every boundary).
ELEMENT_RTOL = 0.01
ELEMENT_SCALE = 4.0
#: S -> infinity gives back the Kirchhoff plate (issue 27: within 1 %); the stabilised shear
#: keeps the element free of locking there (measured within 0.69 / 0.75 / 0.89 % SS / clamped /
#: free: the two elements' own discretisation errors, 0.4 % each at this mesh, differ).
KIRCHHOFF_LIMIT_RTOL = 0.01
#: "S -> infinity": the core's shear moduli x 1e4 put D k^2 / S below 1e-4 in the band. (x 1e6,
#: used before 2026-12-22, made the finite-difference linearisation ill-conditioned: the free
#: plate's fourth mode moved between 0.88 % and 1.07 % from run to run with the BLAS threads.)
STIFF_CORE_FACTOR = 1e4


def plate(boundary: str, shear: str = "first_order", laminate: Laminate | None = None,
          elastic: ElasticEdges | None = None, **more) -> PlateModel:
    return PlateModel(kind="plate", plate=Plate(
        size=list(SIZE), mass=MASS, boundary=boundary, shear=shear,
        laminate=laminate or Laminate(), elastic=elastic or ElasticEdges(), **more))


def normal_modes(model: PlateModel, count: int = 6, skip: int = 0) -> np.ndarray:
    """The first ``count`` plate-normal modes (Hz) after ``skip`` rigid ones: the modes whose
    kinetic energy is mostly in the plate-normal slides."""
    plant = compile_plant(gen.plate_mjcf(model, ANALYSIS, name="shear"))
    lin = linear.linearize(plant)
    md = linear.modes(lin, 40)
    m = plant.model
    y = np.array([m.jnt_dofadr[j] for j in range(m.njnt)
                  if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and m.jnt_axis[j][1] > 0.5])
    mass = np.diag(lin.M)[:, None]
    normal = (np.sum(mass[y] * md.shapes[y] ** 2, axis=0)
              > 0.5 * np.sum(mass * md.shapes**2, axis=0))
    return md.frequencies_hz[normal][skip:skip + count]


#: The section's own rotary inertia per area (kg): the structure's, which the reference keeps.
SECTION_ROTARY = clt.rotary_inertia(Laminate())


def reference(edges: str, count: int = 6, springs=(), rotary: float = SECTION_ROTARY
              ) -> np.ndarray:
    shell = clt.equivalent_shell(Laminate())  # the references' own lamination theory
    sx, sz = clt.transverse_shear(Laminate())
    p = mp.MindlinPlate(*SIZE, mp.isotropic_d(shell.bending, shell.poisson), sx, sz,
                        MASS / (SIZE[0] * SIZE[1]), rotary=rotary)
    skip = 1.0 if edges == "free" and not springs else None
    return mp.converged_frequencies(p, (edges,) * 4, count=count, springs=springs,
                                    skip_below_hz=skip)


@pytest.mark.parametrize("boundary", ["simply_supported", "clamped", "free"])
def test_sandwich_plate_matches_the_shear_reference(boundary):
    f = normal_modes(plate(boundary), skip=3 if boundary == "free" else 0)
    ref = reference(EDGE_KINDS[boundary])
    np.testing.assert_allclose(f, ref, rtol=SIX_MODES_RTOL)
    element = normal_modes(plate(boundary, rotary_inertia_scale=ELEMENT_SCALE),
                           skip=3 if boundary == "free" else 0)
    np.testing.assert_allclose(element, ref, rtol=ELEMENT_RTOL)
    kirchhoff = normal_modes(plate(boundary, shear="kirchhoff"),
                             skip=3 if boundary == "free" else 0)
    assert np.max(kirchhoff / ref) > 1.05  # the core's shear matters on these modes


def test_paper_edge_springs_match_the_shear_reference():
    model = plate("elastic")
    d = gen.design(model, ANALYSIS)
    springs = [(float(d.mesh.vertices[v][0]), float(d.mesh.vertices[v][1]), k)
               for (v, axis), (k, _) in d.springs.items() if axis == "y"]
    np.testing.assert_allclose(normal_modes(model), reference("free", springs=springs),
                               rtol=SIX_MODES_RTOL)


@pytest.mark.parametrize("boundary,skip", [("simply_supported", 0), ("clamped", 0), ("free", 3)])
def test_infinitely_stiff_core_gives_back_the_kirchhoff_plate(boundary, skip):
    stiff = Laminate(core=Core.model_validate(  # past the plausible range on purpose
        {"g13": Core().g13 * STIFF_CORE_FACTOR, "g23": Core().g23 * STIFF_CORE_FACTOR},
        context={ALLOW_KEY: True}))
    # at the section's own rotary inertia (scale 1): the scaled one is a mass, not a stiffness
    with_shear = normal_modes(plate(boundary, laminate=stiff, rotary_inertia_scale=1.0),
                              skip=skip)
    without = normal_modes(plate(boundary, shear="kirchhoff", laminate=stiff), skip=skip)
    np.testing.assert_allclose(with_shear, without, rtol=KIRCHHOFF_LIMIT_RTOL)


#: A rotary-inertia scale large enough to move the first six modes by percents (measured: 5.3 %
#: below the reference with the section's rotary inertia, within 0.37 % of the one with 256x).
HEAVY_ROTATIONS = 256.0


def test_rotary_inertia_scale_is_rotary_inertia():
    """The scale's shift is the physics of rotary inertia: at 256x the section's the clamped
    plate's modes fall by percents, and the reference with the same rotary inertia follows
    within the shear plate's tolerance (the one without does not)."""
    heavy = HEAVY_ROTATIONS * clt.rotary_inertia(Laminate())
    f = normal_modes(plate("clamped", rotary_inertia_scale=HEAVY_ROTATIONS))
    np.testing.assert_allclose(f, reference("clamped", rotary=heavy), rtol=ELEMENT_RTOL)
    assert np.max(np.abs(f / reference("clamped") - 1)) > 3 * ELEMENT_RTOL


def test_the_step_limit_grows_with_the_rotary_inertia_scale():
    """The rotations' damped modes set the Euler limit (h ~ 2 I / (beta k)): doubling the
    scale doubles it within 10 %."""
    from satsim.scenario.schema import Integrator
    from satsim.simulation import stability

    limits = [stability.step_limit(linear.linearize(compile_plant(gen.plate_mjcf(
        plate("simply_supported", rotary_inertia_scale=s), ANALYSIS, name="dt"))),
        Integrator.EULER).limit_s for s in (4.0, 8.0)]
    assert limits[1] / limits[0] == pytest.approx(2.0, rel=0.1)


@pytest.mark.parametrize("sets,message", [
    (["model.plate.shear=kirchhoff", "model.plate.rotary_inertia_scale=8"],
     r"model\.plate\.rotary_inertia_scale: only used with shear: first_order"),
    (["model.plate.shear=first_order", "model.plate.rotary_inertia_scale=0.5"],
     r"model\.plate\.rotary_inertia_scale"),
])
def test_bad_rotary_inertia_scale_is_refused_with_its_field(sets, message):
    with pytest.raises(ScenarioError, match=message):
        validate(load_raw("scenarios/plate_modes_ss.yaml", sets))


def test_free_plate_has_only_rigid_body_zero_modes():
    plant = compile_plant(gen.plate_mjcf(plate("free"), ANALYSIS, name="shear"))
    f = linear.modes(linear.linearize(plant), 10).frequencies_hz
    assert np.all(f[:6] < 0.1) and f[6] > 10.0


def test_supports_hold_the_rotations_they_should():
    # hard simple support: the rotation about the edge's normal held, the other free;
    # clamped: both held (no rotation joint on the edge); free: both everywhere.
    ss = gen.design(plate("simply_supported"), ANALYSIS)
    x, z = ss.mesh.vertices[:, 0], ss.mesh.vertices[:, 1]
    side = ss.mesh.pinned & np.isclose(x, 0.0) & ~np.isclose(z, 0.0) & ~np.isclose(z, SIZE[1])
    assert side.any() and np.all(ss.rotations[side] == [True, False])
    cl = gen.design(plate("clamped"), ANALYSIS)
    assert not cl.rotations[cl.mesh.pinned].any()
    assert gen.design(plate("free"), ANALYSIS).rotations.all()


def test_the_shear_model_steps_without_warnings():
    generated = gen.plate_mjcf(plate("simply_supported"), ANALYSIS, name="shear")
    plant = compile_plant(generated)
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]
    mujoco.mj_step(m, d, 200)
    assert all(w.number == 0 for w in d.warning)
    assert np.all(np.isfinite(d.qpos))


def test_mode_shape_plots_show_the_deflection():
    # satsim modes --png draws the vertex bodies' plate-normal motion, which the body's
    # position Jacobian gives independently of the joint layout.
    from satsim.outputs.modes.plots import plate_normal_shapes

    plant = compile_plant(gen.plate_mjcf(plate("simply_supported"), ANALYSIS, name="shear"))
    m = plant.model
    shapes = linear.modes(linear.linearize(plant), 4).shapes
    _, _, w = plate_normal_shapes(m, shapes)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    adr, num = int(m.flex_vertadr[0]), int(m.flex_vertnum[0])
    jac = np.zeros((3, m.nv))
    for i, body in enumerate(m.flex_vertbodyid[adr:adr + num]):
        if body == 0:
            continue
        mujoco.mj_jacBody(m, d, jac, None, body)
        np.testing.assert_allclose(w[i], jac[1] @ shapes, atol=1e-12)


@pytest.mark.parametrize("field,value", [("g13", 0.0), ("g23", -1.0e6)])
def test_bad_core_shear_modulus_is_refused_with_its_field(field, value):
    raw = load_raw("scenarios/plate_modes_ss.yaml",
                   ["model.plate.shear=first_order",
                    f"model.plate.laminate.core.{field}={value}"])
    with pytest.raises(ScenarioError, match=rf"model\.plate\.laminate\.core\.{field}"):
        validate(raw)


#: Time domain (RK4 at 0.9 of the model's limit, a two-cycle dwell after one settling cycle) vs
#: the linearised FRF at 120 Hz on the spring-held plate, the ring-spread drive: the edge
#: springs' force and the centre's acceleration. The dwell starts on the linear model's periodic
#: orbit, so what is left is MuJoCo's stepping of the hinge and tendon model against its own
#: linearisation (measured 2.4e-7 dB; the Kirchhoff plate's test above holds 0.03 dB).
DWELL_DB = 0.05


def test_time_domain_of_the_shear_plate_matches_its_frf():
    from satsim.scenario.schema import Dwell, Integrator, Settle
    from satsim.simulation import dwell, stability

    model = PlateModel(kind="plate", plate=Plate(size=[0.6, 0.45], mass=8.0, boundary="elastic",
                                                 cells=8, shear="first_order"))
    probe = compile_plant(gen.plate_mjcf(model, ANALYSIS, name="dwell", drive_patch=True))
    lin = linear.linearize(probe)
    dt = 0.9 * stability.step_limit(lin, Integrator.RK4).limit_s
    an = Analysis(method="sine_dwell", frequencies_hz=[120.0], timestep_s=dt, integrator="RK4",
                  settle=Settle(cycles=1.0, min_time_s=0.0), dwell=Dwell(cycles=2.0, min_time_s=0.0))
    plant = compile_plant(gen.plate_mjcf(model, an, name="dwell", drive_patch=True))
    f = np.array([120.0])
    ref = linear.frf(lin, f)[0]
    r = dwell.sine_dwell(plant, lin, f, an)
    err = 20 * np.log10(np.abs(r.response[0]) / np.abs(ref))
    assert np.all(np.abs(err) < DWELL_DB), dict(zip(plant.output_names, err))


def test_soft_simple_support_matches_the_shear_reference():
    # w held, both rotations free (a knife edge): below the hard support on every mode.
    model = PlateModel(kind="plate", plate=Plate(size=list(SIZE), mass=MASS,
                                                 boundary="simply_supported",
                                                 shear="first_order", support="soft"))
    f = normal_modes(model)
    np.testing.assert_allclose(f, reference("ss_soft"), rtol=SIX_MODES_RTOL)
    assert np.all(f < normal_modes(plate("simply_supported")))


@pytest.mark.parametrize("sets", [["model.plate.support=soft", "model.plate.shear=kirchhoff"],
                                  ["model.plate.support=soft", "model.plate.shear=first_order",
                                   "model.plate.boundary=clamped"]])
def test_soft_support_needs_shear_and_simple_support(sets):
    from satsim.modelgen import generate

    sc = validate(load_raw("scenarios/plate_modes_ss.yaml", sets))
    with pytest.raises(ScenarioError, match=r"^model\.plate\.support: 'soft'"):
        generate(sc)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_a_rigid_rotation_stores_no_energy(axis):
    """Turning the whole plate by theta (slides u = theta x r, every hinge by theta along its
    axis) must stretch no bending or shear tendon: the hinges' senses are the geometric ones,
    so sites offset from a vertex (the plate-isolator's legs) move with the plate."""
    plant = compile_plant(gen.plate_mjcf(plate("free"), ANALYSIS, name="shear"))
    m = plant.model
    d = mujoco.MjData(m)
    theta = np.zeros(3)
    theta[axis] = 1e-3
    for j in range(m.njnt):
        body = m.jnt_bodyid[j]
        adr = m.jnt_qposadr[j]
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            d.qpos[adr] = theta @ m.jnt_axis[j]
        else:
            d.qpos[adr] = np.cross(theta, m.body_pos[body]) @ m.jnt_axis[j]
    mujoco.mj_forward(m, d)
    assert np.max(np.abs(d.ten_length)) < 1e-12
