"""Plates with transverse shear (``model.plate.shear: first_order``, the deflection split
w = w_b + w_s) against the shear-deformable reference satsim.theory.mindlin_plate (issue 27).

The reference is independent of the generator (its own mesh, elements and rotations); both
take the laminate's S from satsim.modelgen.laminate.transverse_shear_stiffness, which
tests/theory/test_mindlin_plate.py checks against its closed-form limits. Plates differ in
size and mass from the shipped ones.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from satsim.errors import ScenarioError
from satsim.modelgen import laminate as lam
from satsim.modelgen import plate as gen
from satsim.scenario import load_raw, validate
from satsim.scenario.schema import Analysis, Core, ElasticEdges, Laminate, Plate, PlateModel
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant
from satsim.theory import mindlin_plate as mp

SIZE, MASS = (0.8, 0.6), 20.0
ANALYSIS = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                    integrator="Euler")
#: Simply supported, default mesh, against the reference: the split is exact for SS modes
#: (phi = grad w_b), so what is left is the mesh and the shear joints' armature (it adds
#: 1/2 a |dw_s/dt|^2 to the kinetic energy, lowering the modes with most shear): measured
#: +0.2, -0.2, -0.8, -1.3 % on modes 1-4 of this plate.
SS_RTOL = 0.015
#: S -> infinity must give back the Kirchhoff model (issue 27: within 1 %).
KIRCHHOFF_LIMIT_RTOL = 0.01


def plate(boundary: str, shear: str = "first_order", laminate: Laminate | None = None,
          elastic: ElasticEdges | None = None) -> PlateModel:
    return PlateModel(kind="plate", plate=Plate(
        size=list(SIZE), mass=MASS, boundary=boundary, shear=shear,
        laminate=laminate or Laminate(), elastic=elastic or ElasticEdges()))


def normal_modes(model: PlateModel, count: int = 6, skip: int = 0) -> np.ndarray:
    """The first ``count`` plate-normal modes (Hz) after ``skip`` rigid ones."""
    plant = compile_plant(gen.plate_mjcf(model, ANALYSIS, name="shear"))
    md = linear.modes(linear.linearize(plant), 40)
    m = plant.model
    y = np.array([m.jnt_dofadr[j] for j in range(m.njnt) if m.jnt_axis[j][1] > 0.5])
    normal = np.sum(md.shapes[y] ** 2, axis=0) > 0.5 * np.sum(md.shapes**2, axis=0)
    return md.frequencies_hz[normal][skip:skip + count]


def reference(edges: str, count: int = 6) -> np.ndarray:
    shell = lam.equivalent_shell(Laminate())
    sx, sz = lam.transverse_shear_stiffness(Laminate())
    p = mp.MindlinPlate(*SIZE, mp.isotropic_d(shell.bending, shell.poisson), sx, sz,
                        MASS / (SIZE[0] * SIZE[1]))
    return mp.converged_frequencies(p, (edges,) * 4, count=count)


def test_simply_supported_sandwich_matches_the_shear_reference():
    f = normal_modes(plate("simply_supported"), count=4)
    ref = reference("ss_hard", count=4)
    np.testing.assert_allclose(f, ref, rtol=SS_RTOL)
    kirchhoff = normal_modes(plate("simply_supported", shear="kirchhoff"), count=4)
    assert np.all(kirchhoff > 1.05 * ref)  # the core's shear is 5-20 % of these modes


def test_infinitely_stiff_core_gives_back_the_kirchhoff_plate():
    core = Core(g13=Core().g13 * 1e5, g23=Core().g23 * 1e5)
    stiff = Laminate(core=core)
    for boundary, skip in (("simply_supported", 0), ("free", 3)):
        with_shear = normal_modes(plate(boundary, laminate=stiff), skip=skip)
        without = normal_modes(plate(boundary, shear="kirchhoff", laminate=stiff), skip=skip)
        np.testing.assert_allclose(with_shear, without, rtol=KIRCHHOFF_LIMIT_RTOL)


def test_free_plate_has_no_spurious_shear_mode():
    # w_s is defined up to a constant without supports; one vertex holds it (plate.design).
    plant = compile_plant(gen.plate_mjcf(plate("free"), ANALYSIS, name="shear"))
    f = linear.modes(linear.linearize(plant), 10).frequencies_hz
    assert np.all(f[:6] < 0.1) and f[6] > 10.0


#: Stiff edge springs (2e7 N/m in all, ~0.2 of the plate's shear stiffness) on the soft-core
#: plate, first three modes against the reference with springs at the same vertices:
#: measured +0.6, +0.9, +0.5 % (springs on w_b alone: -34, -29, -19 %).
SPRINGS_RTOL = 0.015


def test_edge_springs_hold_the_whole_deflection():
    edges = ElasticEdges(normal_stiffness=2.0e7, normal_damping=0.0, inplane_stiffness=3.0e4,
                         inplane_damping=0.0)
    model = plate("elastic", elastic=edges)
    d = gen.design(model, ANALYSIS)
    springs = [(float(d.mesh.vertices[v][0]), float(d.mesh.vertices[v][1]), k)
               for (v, axis), (k, _) in d.springs.items() if axis == "y"]
    shell = lam.equivalent_shell(Laminate())
    sx, sz = lam.transverse_shear_stiffness(Laminate())
    p = mp.MindlinPlate(*SIZE, mp.isotropic_d(shell.bending, shell.poisson), sx, sz,
                        MASS / (SIZE[0] * SIZE[1]))
    ref = mp.converged_frequencies(p, ("free",) * 4, springs=springs, count=3)
    np.testing.assert_allclose(normal_modes(model, count=3), ref, rtol=SPRINGS_RTOL)


def test_the_shear_model_steps_without_warnings():
    model = plate("clamped")
    generated = gen.plate_mjcf(model, ANALYSIS, name="shear")
    plant = compile_plant(generated)
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]
    mujoco.mj_step(m, d, 200)
    assert all(w.number == 0 for w in d.warning)
    assert np.all(np.isfinite(d.qpos))


@pytest.mark.parametrize("field,value", [("g13", 0.0), ("g23", -1.0e6)])
def test_bad_core_shear_modulus_is_refused_with_its_field(field, value):
    raw = load_raw("scenarios/plate_modes_ss.yaml",
                   ["model.plate.shear=first_order",
                    f"model.plate.laminate.core.{field}={value}"])
    with pytest.raises(ScenarioError, match=rf"model\.plate\.laminate\.core\.{field}"):
        validate(raw)


def test_mode_shape_plots_show_the_whole_deflection():
    # satsim modes --png draws w = w_b + w_s: the vertex body's plate-normal motion, which
    # the body's position Jacobian gives independently of the joint layout.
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
