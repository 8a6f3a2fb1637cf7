"""MuJoCo plate (flex membrane + satsim bending) against Kirchhoff plate theory and rigid-body oracles.

The plates here are the Kirchhoff option (``shear: kirchhoff``: no transverse shear, no rotation
joints), which these references share; the default plate with the core's shear is checked
against the shear-deformable reference in tests/validation/test_plate_shear.py.

Plates here differ in size and mass from the shipped scenarios on purpose. Each model is
built, compiled (MuJoCo warnings are errors), linearised with satsim.simulation.linear and
cached for the module.
"""

from __future__ import annotations

import copy
import dataclasses
import warnings

import mujoco
import numpy as np
import pytest
import scipy.linalg
import scipy.sparse
import scipy.sparse.linalg

from satsim.errors import ScenarioError
from satsim.modelgen import laminate as lam
from satsim.modelgen import plate as gen
from satsim.modelgen.plate_mesh import DEFAULT_CELLS, recommended_mesh
from satsim.scenario.schema import (
    Analysis,
    Core,
    Dwell,
    ElasticEdges,
    Integrator,
    Laminate,
    Plate,
    PlateDamping,
    PlateModel,
    Settle,
)
from satsim.simulation import linear, stability
from satsim.simulation.plant import compile_plant
from satsim.theory import laminate_clt as clt
from satsim.theory import plate as theory

#: First six bending modes at the default mesh vs Kirchhoff theory on plates of other sizes
#: and masses than the shipped ones (issue 18: held-out sizes within 1.5 %). Measured worst
#: cases: SS +0.39 %, clamped +0.89 %, free -1.2 % (the sixth mode, the remainder of the
#: element's O(h^2) error after the dispersion correction).
SIX_MODES_RTOL = 0.015
#: Fundamental at the default mesh: measured within 0.4 % (SS), 0.9 % (clamped), 0.1 % (free).
FUNDAMENTAL_RTOL = 0.01
#: NAFEMS FV12 (free square plate) within 2 % of the benchmark's values (issue 18). NAFEMS's
#: modes 4-6 sit ~1 % above the Kirchhoff values of Leissa that the model converges to.
NAFEMS_RTOL = 0.02
#: SS (1,1) effective mass vs 64/pi^4 M: the area-lumped quadrature of int w dA is O(h^2).
EFFECTIVE_MASS_RTOL = 0.03
#: Rigid-body modes of a free plate: zero up to the finite-difference linearisation.
RIGID_MODE_HZ = 0.1
#: Rigid plate on edge springs vs the analytic mass-spring values; the plate is ~100x stiffer
#: than the springs, which lowers the coupled frequencies by ~0.1 %.
RIGID_ON_SPRINGS_RTOL = 0.01
#: Bending damping C = beta K_bending maps exactly onto zeta = pi beta f for a plate whose
#: stiffness is all bending; the modal projection of the sparse path is exact for proportional
#: damping.
DAMPING_RTOL = 0.01

PAPER = Laminate()
#: A plate ~50x stiffer in bending than the paper's (thick core, same faces): its flexible
#: modes sit far above its rigid-body modes on soft edge springs.
STIFF = Laminate(core=Core(thickness=0.2))


EDGES = ElasticEdges()
DAMPING = PlateDamping()


def plate_model(size, mass, boundary, *, cells=DEFAULT_CELLS, mesh=None, laminate=PAPER,
                elastic=EDGES, damping=DAMPING, drive_point=None) -> PlateModel:
    if mesh is None:
        mesh = recommended_mesh(size[0], size[1], boundary, cells=cells)
    return PlateModel(kind="plate", drive_point=drive_point,
                      plate=Plate(size=list(size), mass=mass, mesh=list(mesh), boundary=boundary,
                                  laminate=laminate, elastic=elastic, damping=damping,
                                  shear="kirchhoff"))


def analysis(integrator="Euler", timestep=1e-7, method="frequency_domain") -> Analysis:
    return Analysis(method=method, frequencies_hz=[10.0], timestep_s=timestep,
                    integrator=integrator)


def compile_quietly(generated):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # MuJoCo compiler warnings arrive as UserWarning
        return compile_plant(generated)


#: Finite-difference step of the passive-force stiffness (m): the flex forces are linear in
#: the displacement at the flat reference up to O(eps^2) geometric terms.
FD_STEP = 1e-7

_CACHE: dict[tuple[str, str], tuple] = {}


def linearised(model: PlateModel, *, with_modes: bool = True):
    """(plant, linear model, lowest 16 modes or None) from satsim.simulation.linear, cached."""
    key = ("full", model.model_dump_json())
    if key not in _CACHE:
        plant = compile_quietly(gen.plate_mjcf(model, analysis(), name="test"))
        _CACHE[key] = (plant, linear.linearize(plant))
    plant, lin = _CACHE[key]
    if not with_modes:
        return plant, lin, None
    mkey = ("modes", model.model_dump_json())
    if mkey not in _CACHE:
        _CACHE[mkey] = linear.modes(lin, 16)
    return plant, lin, _CACHE[mkey]


def passive_stiffness(m: mujoco.MjModel, dofs: np.ndarray) -> np.ndarray:
    """K restricted to ``dofs`` (n x n): centred differences of qfrc_passive at qpos0.

    A plain re-derivation of the stiffness without mjd_inverseFD (checked against
    satsim.simulation.linear below); bending (y) DOFs decouple from in-plane ones at the flat
    reference, so the y block alone gives the bending modes at a third of the cost.
    """
    d = mujoco.MjData(m)
    K = np.zeros((len(dofs), len(dofs)))
    for col, i in enumerate(dofs):
        f = []
        for sign in (1.0, -1.0):
            d.qpos[:] = m.qpos0
            d.qpos[i] += sign * FD_STEP  # slide joints: qpos index = dof index
            mujoco.mj_fwdPosition(m, d)
            mujoco.mj_fwdVelocity(m, d)
            f.append(d.qfrc_passive[dofs].copy())
        K[:, col] = -(f[0] - f[1]) / (2 * FD_STEP)
    return 0.5 * (K + K.T)


def y_dofs(m: mujoco.MjModel) -> np.ndarray:
    return np.array([m.jnt_dofadr[j] for j in range(m.njnt) if m.jnt_axis[j][1] > 0.5])


def bending_modes(model: PlateModel, count: int = 12, *, flex_bending: bool = False):
    """(frequencies Hz, y effective masses kg) of the plate-normal modes, y DOFs only
    (``flex_bending``: MuJoCo's own bending instead of satsim's tendons)."""
    key = ("bending", model.model_dump_json(), flex_bending)
    if key not in _CACHE:
        plant = compile_quietly(gen.plate_mjcf(model, analysis(), name="test",
                                               flex_bending=flex_bending))
        m = plant.model
        dofs = y_dofs(m)
        K = passive_stiffness(m, dofs)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, M)
        mass = np.diag(M)[dofs]  # point masses on world-aligned slides: M is diagonal
        s = 1.0 / np.sqrt(mass)
        lam_, vec = scipy.linalg.eigh(K * s[:, None] * s[None, :], subset_by_index=[0, count - 1])
        phi = vec * s[:, None]  # M-normalised
        _CACHE[key] = (np.sqrt(np.clip(lam_, 0, None)) / (2 * np.pi), (phi.T @ mass) ** 2)
    return _CACHE[key]


def rho_h(model: PlateModel) -> float:
    return model.plate.mass / (model.plate.size[0] * model.plate.size[1])


def kirchhoff(model: PlateModel, count=6, nu=None) -> np.ndarray:
    a, b = model.plate.size
    shell = clt.equivalent_shell(model.plate.laminate)
    return theory.kirchhoff_frequencies(a, b, shell.bending, shell.poisson if nu is None else nu,
                                        rho_h(model), boundary=model.plate.boundary.value,
                                        count=count)


CASES = [((0.6, 0.9), 12.0), ((1.4, 1.4), 80.0)]


@pytest.mark.parametrize("boundary", ["simply_supported", "clamped"])
@pytest.mark.parametrize("size,mass", CASES)
def test_bending_modes_match_kirchhoff(size, mass, boundary):
    model = plate_model(size, mass, boundary)
    f = bending_modes(model)[0][:6]
    ref = kirchhoff(model)
    np.testing.assert_allclose(f, ref, rtol=SIX_MODES_RTOL)
    assert f[0] == pytest.approx(ref[0], rel=FUNDAMENTAL_RTOL)


@pytest.mark.parametrize("size,mass", CASES)
def test_ss_fundamental_effective_mass(size, mass):
    model = plate_model(size, mass, "simply_supported")
    _, m_eff = bending_modes(model)
    assert m_eff[0] == pytest.approx(theory.ss11_effective_mass(mass), rel=EFFECTIVE_MASS_RTOL)


#: Near-equilateral meshes of a 1.2 x 0.8 m plate (cells 10, 20, 40 across sqrt(a b)).
REFINEMENT_CELLS = (8, 16, 28)


@pytest.mark.parametrize("boundary,min_order", [("simply_supported", 0.8), ("clamped", 1.5),
                                                ("free", 1.0)])
def test_error_falls_with_mesh_density(boundary, min_order):
    # RMS error of the first six modes on a 1.2 x 0.8 m, 30 kg plate at 8, 16, 28 cells.
    # Measured orders: clamped and free ~2 (the element's boundary rows); SS ~1 from an
    # already small error (0.5 % at 10 cells: the dispersion correction leaves the row-end
    # half triangles' O(h) term, 0.1-0.4 %).
    size, mass = (1.2, 0.8), 30.0
    h, err = [], []
    skip = 3 if boundary == "free" else 0
    for cells in REFINEMENT_CELLS:
        model = plate_model(size, mass, boundary, cells=cells)
        e = bending_modes(model)[0][skip:skip + 6] / kirchhoff(model) - 1
        h.append(size[0] / model.plate.mesh[0])
        err.append(np.sqrt(np.mean(e**2)))
    assert err[0] > err[1] > err[2]
    order = np.polyfit(np.log(h), np.log(err), 1)[0]
    print(f"{boundary}: RMS errors {np.round(np.array(err) * 100, 3)} %, order {order:.2f}")
    assert order > min_order, f"observed order {order:.2f}, errors {err}"


def test_free_plate_has_six_rigid_body_modes():
    model = plate_model((0.9, 0.6), 20.0, "free", cells=10)
    _, _, modes = linearised(model)
    f = modes.frequencies_hz
    assert np.all(f[:6] < RIGID_MODE_HZ)
    assert f[6] > 100 * RIGID_MODE_HZ


@pytest.mark.parametrize("size,mass", [((1.0, 1.0), 50.0), ((0.9, 0.6), 20.0), ((1.3, 1.1), 45.0)])
def test_free_plate_modes_match_kirchhoff(size, mass):
    # The free 1 m paper plate and two others. Free edges: the twisting term with the
    # laminate's own nu (MuJoCo's flex bending acted as
    # nu = -1/3 there, up to +33 % on the twisting mode; docs/flex_bending.md).
    model = plate_model(size, mass, "free")
    f = bending_modes(model)[0]
    assert np.all(f[:3] < RIGID_MODE_HZ)  # y translation and two rotations
    ref = kirchhoff(model)
    np.testing.assert_allclose(f[3:9], ref, rtol=SIX_MODES_RTOL)
    assert f[3] == pytest.approx(ref[0], rel=FUNDAMENTAL_RTOL)


#: NAFEMS FV12 (NAFEMS R0015): free square plate 10 x 10 x 0.05 m, E = 200 GPa, nu = 0.3,
#: rho = 8000 kg/m^3; the benchmark's first six elastic frequencies (Hz).
FV12_HZ = np.array([1.622, 2.360, 2.922, 4.233, 4.233, 7.416])
#: The same plate by Kirchhoff theory (Leissa, lambda = omega a^2 sqrt(rho h / D) for nu = 0.3).
FV12_LEISSA_LAMBDA = np.array([13.468, 19.596, 24.270, 34.801, 34.801, 61.093])


def fv12_model(cells=DEFAULT_CELLS) -> PlateModel:
    from satsim.scenario.schema import Ply

    steel = Ply(e1=200e9, e2=200e9, g12=200e9 / 2.6, g13=200e9 / 2.6, g23=200e9 / 2.6,
                nu12=0.3, density=8000.0, thickness=0.025)
    laminate = Laminate(ply=steel, face_layup_deg=[0.0], core=Core(thickness=1e-9, density=1e-6))
    return plate_model((10.0, 10.0), 8000.0 * 0.05 * 100.0, "free", cells=cells,
                       laminate=laminate)


def test_nafems_fv12_free_square_plate():
    model = fv12_model()
    shell = lam.equivalent_shell(model.plate.laminate)
    assert shell.bending == pytest.approx(200e9 * 0.05**3 / (12 * (1 - 0.3**2)), rel=1e-4)
    f = bending_modes(model)[0][3:9]
    np.testing.assert_allclose(f, FV12_HZ, rtol=NAFEMS_RTOL)
    leissa = FV12_LEISSA_LAMBDA / (2 * np.pi * 10.0**2) * np.sqrt(shell.bending / 400.0)
    np.testing.assert_allclose(f, leissa, rtol=SIX_MODES_RTOL)


#: MuJoCo 4.2's CR1 flex bending on FV12 at the default mesh (docs/flex_bending.md), against
#: Kirchhoff theory: measured +0.99 % on the twisting mode (4.0.1's Cubic Shells: +31.8 %,
#: its twisting term acting as nu = -1/3) and 1.9 % at most over the six.
CR1_FV12_RTOL = 0.025
CR1_TWIST_RTOL = 0.015


def test_mujoco_flex_bending_twists_with_its_own_poisson_ratio():
    """The comparison docs/flex_bending.md rests on: 4.2's flex bending gets the free plate's
    twisting mode right, and satsim's tendons stay closer to Kirchhoff on every mode."""
    model = fv12_model()
    shell = clt.equivalent_shell(model.plate.laminate)
    leissa = FV12_LEISSA_LAMBDA / (2 * np.pi * 10.0**2) * np.sqrt(shell.bending / 400.0)
    cr1 = bending_modes(model, flex_bending=True)[0][3:9]
    assert cr1[0] == pytest.approx(leissa[0], rel=CR1_TWIST_RTOL)
    np.testing.assert_allclose(cr1, leissa, rtol=CR1_FV12_RTOL)
    tendons = bending_modes(model)[0][3:9]
    assert np.max(np.abs(tendons / leissa - 1)) < np.max(np.abs(cr1 / leissa - 1))


def test_rigid_plate_on_edge_springs():
    edges = ElasticEdges(normal_stiffness=2.0e4, normal_damping=0.0, inplane_stiffness=3.0e4,
                         inplane_damping=0.0)
    model = plate_model((0.8, 0.6), 20.0, "elastic", cells=12, laminate=STIFF, elastic=edges)
    _, _, modes = linearised(model)
    d = gen.design(model, analysis())
    pts, kn, kx, kz = [], [], [], []
    for (v, axis), (k, _) in d.springs.items():
        pts.append(d.mesh.vertices[v])
        kn.append(k if axis == "y" else 0.0)
        kx.append(k if axis == "x" else 0.0)
        kz.append(k if axis == "z" else 0.0)
    assert sum(kn) == pytest.approx(2.0e4) and sum(kx) == pytest.approx(3.0e4)
    assert sum(kz) == pytest.approx(3.0e4)
    ref = theory.rigid_plate_on_springs(0.8, 0.6, 20.0, np.array(pts), np.array(kn),
                                        np.array(kx), np.array(kz))
    expected = np.sort(np.concatenate([ref["normal"], ref["inplane"]]))
    np.testing.assert_allclose(modes.frequencies_hz[:6], expected, rtol=RIGID_ON_SPRINGS_RTOL)
    bounce = theory.bounce_frequency(2.0e4, 20.0)
    assert np.min(np.abs(modes.frequencies_hz[:6] / bounce - 1)) < RIGID_ON_SPRINGS_RTOL


def test_elastic_plate_modes_match_ritz_with_point_springs():
    # Paper plate on the paper's edge springs (issue 18: re-checked with the right twisting
    # term): bending modes vs Ritz (free edges + the same point springs, the laminate's nu).
    model = plate_model((1.0, 1.0), 50.0, "elastic")
    f = bending_modes(model)[0][:9]
    d = gen.design(model, analysis())
    springs = [(*d.mesh.vertices[v], k) for (v, axis), (k, _) in d.springs.items() if axis == "y"]
    shell = clt.equivalent_shell(PAPER)
    r = theory.ritz_modes(1.0, 1.0, shell.bending, 50.0, edges=("free",) * 4,
                          nu=shell.poisson, springs=np.array(springs), count=9)
    np.testing.assert_allclose(f, r.frequencies_hz, rtol=SIX_MODES_RTOL)


def test_generator_shear_correction_is_the_ss_mindlin_sandwich():
    """The core-shear estimate the generator reports beside the modes (shear_corrected_hz)
    is exact for SS modes with an isotropic core: theory's Mindlin sandwich solution."""
    laminate = Laminate(core=Core(g13=0.09e9, g23=0.09e9))
    a, b, mass = 1.2, 0.8, 40.0
    model = plate_model((a, b), mass, "simply_supported", laminate=laminate)
    shell = clt.equivalent_shell(laminate)
    sx, sz = lam.core_shear_stiffness(laminate)
    fk, mn = theory.navier_frequencies(a, b, shell.bending, mass / (a * b), 6)
    mindlin = theory.ss_sandwich_frequencies(a, b, shell.bending, shell.poisson, mass / (a * b),
                                             sx, sz, mn)
    assert np.all(mindlin < 0.99 * fk)  # the correction matters on this plate
    np.testing.assert_allclose(gen.shear_corrected_hz(model, fk), mindlin, rtol=1e-10)


def test_transmissibility_is_one_at_low_frequency():
    # Static limit: all of the drive goes to the ground through the normal edge springs.
    model = plate_model((0.8, 0.6), 20.0, "elastic", cells=10)
    plant, lin, _ = linearised(model, with_modes=False)
    h = linear.frf(lin, np.array([1e-3]))[0]
    j = plant.output_names.index("transmissibility")
    assert h[j] == pytest.approx(1.0, rel=1e-4)


#: Plate of the damping and stiffness-helper checks (coarse: those checks are mesh-independent).
SMALL_DAMPED = plate_model((0.7, 0.5), 10.0, "simply_supported", cells=10,
                           damping=PlateDamping(ratio=0.01, reference_hz=80.0))


def test_passive_stiffness_helper_matches_linearize():
    model = SMALL_DAMPED
    plant, lin, _ = linearised(model, with_modes=False)
    dofs = y_dofs(plant.model)
    K = passive_stiffness(plant.model, dofs)
    Kl = 0.5 * (lin.K + lin.K.T)[np.ix_(dofs, dofs)]
    assert np.max(np.abs(K - Kl)) < 1e-6 * np.max(np.abs(Kl))


def test_bending_damping_gives_stiffness_proportional_modal_damping():
    _, _, modes = linearised(SMALL_DAMPED)
    f, zeta = modes.frequencies_hz[:6], modes.damping_ratios[:6]
    np.testing.assert_allclose(zeta, 0.01 * f / 80.0, rtol=DAMPING_RTOL)


@pytest.mark.parametrize("boundary", ["simply_supported", "free", "elastic"])
def test_bending_tendons_keep_the_explicit_step_of_the_flex_bending(boundary):
    # Issue 18: the new bending must not shrink the explicit step limit by more than 20 %
    # against MuJoCo's own flex bending on the same mesh and damping (measured: equal or larger;
    # the flex applies its bending to the in-plane DOFs too).
    model = plate_model((0.9, 0.7), 25.0, boundary, cells=12)
    limits = []
    for flex_bending in (False, True):
        plant = compile_quietly(gen.plate_mjcf(model, analysis(), name="t",
                                               flex_bending=flex_bending))
        lin = linear.linearize(plant)
        limits.append(stability.step_limit(lin, Integrator.EULER).limit_s)
    assert limits[0] >= 0.8 * limits[1], limits


def test_explicit_step_limit_is_where_mujoco_goes_unstable():
    # On a flat plate the in-plane (membrane, undamped) and plate-normal (bending, C = beta K)
    # DOFs decouple, so every mode is classically damped and the true Euler limit is the
    # smallest per-mode limit. MuJoCo must go unstable just above it and not just below, and
    # satsim.simulation.stability must find it.
    model = plate_model((0.7, 0.5), 10.0, "simply_supported", cells=8)
    plant, lin, _ = linearised(model, with_modes=False)
    K, C = 0.5 * (lin.K + lin.K.T), 0.5 * (lin.C + lin.C.T)
    s = 1 / np.sqrt(np.diag(lin.M))
    lam_, vec = np.linalg.eigh(K * np.outer(s, s))
    w = np.sqrt(np.clip(lam_, 0, None))
    phi = vec * s[:, None]
    zeta = np.einsum("ni,nm,mi->i", phi, C, phi) / (2 * np.maximum(w, 1e-9))
    per_mode = np.array([stability.explicit_step_limit(wi, zi, Integrator.EULER) if wi > 1 else
                         np.inf for wi, zi in zip(w, zeta)])
    i = int(np.argmin(per_mode))
    limit = per_mode[i]
    assert zeta[i] > 0.2  # the default damping makes the binding bending mode strongly damped
    assert limit < 0.9 * 2 / w[-1]
    # satsim's limit (largest h with h^2 K + 2 h C <= 4 M) is the per-mode limit here
    assert stability.step_limit(lin, Integrator.EULER).limit_s == pytest.approx(limit, rel=1e-4)

    def grows(h):
        m = copy.copy(plant.model)
        m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        m.opt.timestep = h
        d = mujoco.MjData(m)
        d.qvel[:] = 1e-6 * phi[:, i] / np.max(np.abs(phi[:, i]))
        for _ in range(2000):
            mujoco.mj_step(m, d)
            if np.linalg.norm(d.qvel) > 1e-3:
                return True
        return False

    assert not grows(0.97 * limit)
    assert grows(1.03 * limit)


@pytest.mark.parametrize("storage", ["empty", "stored_zeros"])
def test_undamped_plate_limit_is_the_undamped_bound(storage):
    """An undamped model's C holds no damping, stored as no entries (MuJoCo 4.2's flex
    bending) or as explicit zeros (4.0.1's, and undamped tendons): the Euler limit is then
    2 / w_max, not a Lanczos failure on a zero matrix (bench/plate_bending.py)."""
    model = plate_model((0.9, 0.6), 20.0, "free", cells=10,
                        damping=PlateDamping(ratio=0.0, reference_hz=1.0))
    plant = compile_quietly(gen.plate_mjcf(model, analysis(), name="test", flex_bending=True))
    lin = dataclasses.replace(linear.linearize(plant))  # dense K, M, C: C converts to no entries
    K, M, C = lin.sparse
    assert not np.any(C.data)
    if storage == "stored_zeros":
        zeros = scipy.sparse.csc_matrix((np.zeros(K.nnz), K.indices, K.indptr), shape=K.shape)
        lin = dataclasses.replace(lin)  # ``sparse`` is cached: a fresh model to set it on
        object.__setattr__(lin, "sparse_kmc", (K, M, zeros))
        assert lin.sparse[2].nnz == K.nnz
    lim = stability.step_limit(lin, Integrator.EULER)
    w_max = np.sqrt(scipy.linalg.eigh(0.5 * (lin.K + lin.K.T), lin.M, eigvals_only=True)[-1])
    assert lim.damping_rate_max == 0.0
    assert lim.limit_s == pytest.approx(2.0 / w_max, rel=1e-4)


def test_rk4_limit_undamped_and_overdamped():
    limit = stability.explicit_step_limit
    assert limit(1.0, 0.0, Integrator.RK4) == pytest.approx(2 * np.sqrt(2), rel=1e-9)
    # overdamped: both poles real, the faster one at the real-axis limit 2.7853
    z = 3.0
    fast = z + np.sqrt(z * z - 1)
    assert limit(1.0, z, Integrator.RK4) * fast == pytest.approx(2.7853, rel=1e-4)
    assert limit(1.0, 0.0, Integrator.EULER) == 2.0
    assert limit(1.0, 0.0, Integrator.DISCRETE) is None


@pytest.mark.parametrize("boundary", ["free", "simply_supported", "clamped", "elastic"])
def test_models_compile_and_step_without_warnings(boundary):
    model = plate_model((0.5, 0.4), 6.0, boundary, cells=8, drive_point=[0.3, 0.15])
    _, lin, _ = linearised(model, with_modes=False)
    dt = stability.step_limit(lin, Integrator.EULER).allowed_s
    generated = gen.plate_mjcf(model, analysis("Euler", timestep=dt), name="step")
    plant = compile_quietly(generated)
    m = plant.model
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]  # 1 N on the drive input
    for _ in range(500):
        mujoco.mj_step(m, d)
    assert all(w.number == 0 for w in d.warning)
    assert np.all(np.isfinite(d.qpos)) and np.max(np.abs(d.qpos)) < 1e-3
    names = [o.name for o in generated.outputs]
    assert names[:2] == ["accel_center", "accel_drive"]
    assert ("transmissibility" in names) == (boundary == "elastic")
    # total mass of the moving vertices: all of it for free/elastic plates
    if boundary in ("free", "elastic"):
        assert m.body_mass.sum() == pytest.approx(6.0, rel=1e-12)


def test_scenario_errors():
    ok = plate_model((1.0, 1.0), 50.0, "simply_supported", mesh=(19, 22))
    with pytest.raises(ScenarioError, match=r"^analysis\.integrator: 'implicitfast' does not "
                                            r"evaluate flex elasticity in MuJoCo 4\.x; allowed "
                                            r"for plates: Euler, RK4, discrete$"):
        gen.design(ok, analysis("implicitfast"))
    with pytest.raises(ScenarioError, match=r"^model\.plate\.mesh: ny = 23 puts no vertex row at "
                                            r"the plate centre for a clamped plate: ny must be even"):
        gen.design(plate_model((1.0, 1.0), 50.0, "clamped", mesh=(20, 23)), analysis())
    with pytest.raises(ScenarioError, match=r"^model\.plate\.mesh: \[20, 20\] gives row spacing / "
                                            r"equilateral row height = 1\.155; allowed 1 \+- 0\.03"):
        gen.design(plate_model((1.0, 1.0), 50.0, "simply_supported", mesh=(20, 20)), analysis())
    with pytest.raises(ScenarioError, match=r"^model\.plate: plate mass 2 kg is below the "
                                            r"laminate's own mass 3\.1296 kg for 1 m\^2$"):
        gen.design(plate_model((1.0, 1.0), 2.0, "free", mesh=(19, 22)), analysis())
    with pytest.raises(ScenarioError, match=r"^model\.drive_point: \[0\.0, 0\.5\] is on a support "
                                            r"of the simply_supported plate"):
        gen.design(plate_model((1.0, 1.0), 50.0, "simply_supported", mesh=(19, 22),
                               drive_point=[0.0, 0.5]), analysis())
    with pytest.raises(ScenarioError, match=r"^model\.drive_point: \[1\.5, 0\.5\] is outside"):
        gen.design(plate_model((1.0, 1.0), 50.0, "free", mesh=(19, 22),
                               drive_point=[1.5, 0.5]), analysis())
    # the time step is not the generator's business (modes and the frequency domain never
    # step): a time-domain run checks it against the compiled model (tests/simulation/test_divergence.py)
    gen.design(ok, analysis("Euler", timestep=1e-4, method="sine_dwell"))


@pytest.mark.slow
def test_time_domain_matches_linear_frf_with_rk4_not_euler():
    # A point force on one light vertex excites the mesh's stiff, overdamped local modes; the
    # driving-point acceleration balances F/m_vertex against them, so it is the output most
    # sensitive to integration error. Measured against the linearised FRF at 120 Hz:
    # RK4 +0.25 dB at 0.9 x its limit, +0.07 at half that (second order); MuJoCo's Euler
    # (explicit in the tendon damping) -3.9 and -1.8 dB (first order). Edge-spring forces are
    # smooth: within 0.031 dB with both. Spreading the newton over the driven vertex's ring
    # (drive_patch) leaves -0.014 dB with RK4 at 0.9 x its limit.
    from satsim.simulation import dwell

    model = plate_model((0.6, 0.45), 8.0, "elastic", cells=8)
    _, lin, _ = linearised(model, with_modes=False)
    f = np.array([120.0])
    H = linear.frf(lin, f)[0]
    err = {}
    runs = (("RK4", 0.9, False), ("RK4", 0.45, False), ("Euler", 0.9, False),
            ("Euler", 0.45, False), ("RK4", 0.9, True))
    for integrator, fraction, patch in runs:
        # fraction of the model's limit; a run may use up to STABILITY_MARGIN of it
        limit = stability.step_limit(lin, Integrator(integrator)).limit_s
        dt = limit * fraction
        an = Analysis(method="sine_dwell", frequencies_hz=[120.0], timestep_s=dt,
                      integrator=integrator, settle=Settle(cycles=1.0, min_time_s=0.0),
                      dwell=Dwell(cycles=2.0, min_time_s=0.0))
        plant = compile_quietly(gen.plate_mjcf(model, an, name="dwell", drive_patch=patch))
        lin_p = linear.linearize(plant) if patch else lin
        ref = linear.frf(lin_p, f)[0] if patch else H
        r = dwell.sine_dwell(plant, lin_p, f, an)
        err[integrator, fraction, patch] = 20 * np.log10(np.abs(r.response[0]) / np.abs(ref))
    names = plant.output_names
    acc, tr = names.index("accel_center"), names.index("transmissibility")
    for key, e in err.items():
        assert abs(e[tr]) < 0.04, (key, e)
    assert abs(err["RK4", 0.9, False][acc]) < 0.35
    assert 3.0 < err["RK4", 0.9, False][acc] / err["RK4", 0.45, False][acc] < 5.0  # 2nd order
    assert err["Euler", 0.9, False][acc] < -0.3
    assert 1.5 < err["Euler", 0.9, False][acc] / err["Euler", 0.45, False][acc] < 2.5  # 1st
    # the same newton spread over the driven vertex's ring: ~15x smaller error
    assert abs(err["RK4", 0.9, True][acc]) < 0.03


def test_drive_patch_is_one_newton_over_the_centre_ring():
    model = plate_model((0.6, 0.45), 8.0, "simply_supported", cells=8)
    generated = gen.plate_mjcf(model, analysis(), name="patch", drive_patch=True)
    plant = compile_quietly(generated)
    d = mujoco.MjData(plant.model)
    d.ctrl[:] = plant.G[0]
    mujoco.mj_forward(plant.model, d)
    y = y_dofs(plant.model)
    assert d.qfrc_actuator[y].sum() == pytest.approx(1.0, rel=1e-12)
    assert np.count_nonzero(d.qfrc_actuator) == 7  # centre vertex and its six neighbours
    assert np.abs(np.delete(d.qfrc_actuator, y)).max() == 0.0


def navier_point_deflection(a, b, D, x0, z0, terms=400, load=None):
    """Deflection at (x0, z0) of an SS plate under a unit point force there (Navier series),
    or under forces ``load`` = [(x, z, F), ...]."""
    m = np.arange(1, terms + 1)[:, None]
    n = np.arange(1, terms + 1)[None, :]
    s0 = np.sin(m * np.pi * x0 / a) * np.sin(n * np.pi * z0 / b)
    load = [(x0, z0, 1.0)] if load is None else load
    s1 = sum(F * np.sin(m * np.pi * x / a) * np.sin(n * np.pi * z / b) for x, z, F in load)
    return 4 / (np.pi**4 * D * a * b) * np.sum(s0 * s1 / ((m / a) ** 2 + (n / b) ** 2) ** 2)


#: Static driving-point deflection vs the Navier series: the discrete point load's local
#: flexibility converges as ~h^1.5-2 (+6.5, +3.5, +1.8, +0.8 % at 7, 12, 19, 26 cells).
POINT_LOAD_RTOL = 0.025


@pytest.mark.parametrize("drive_patch", [False, True])
def test_static_driving_point_deflection_matches_navier(drive_patch):
    # 1.4 x 1.4 m, 80 kg SS plate, default mesh, 1 N at an off-centre point; Timoshenko's
    # centre value (alpha = 0.01160) is the same series at the centre.
    size, point = (1.4, 1.4), [0.5, 0.75]
    model = plate_model(size, 80.0, "simply_supported", drive_point=point)
    plant = compile_quietly(gen.plate_mjcf(model, analysis(), name="static",
                                           drive_patch=drive_patch))
    m = plant.model
    dofs = y_dofs(m)
    K = passive_stiffness(m, dofs)
    d = mujoco.MjData(m)
    d.ctrl[:] = plant.G[0]
    mujoco.mj_forward(m, d)
    w = np.linalg.solve(K, d.qfrc_actuator[dofs])
    design = gen.design(model, analysis())
    drive = design.drive
    x0, z0 = design.mesh.vertices[drive]
    w_drive = w[list(dofs).index(m.jnt_dofadr[m.joint(gen.vertex_joint(drive, "y")).id])]
    D = lam.equivalent_shell(PAPER).bending
    # the same load as the model's: the newton at the drive vertex, or shared over its ring
    shares = gen.drive_patch_weights(design.mesh, drive) if drive_patch else {drive: 1.0}
    load = [(*design.mesh.vertices[v], f) for v, f in shares.items()]
    ref = navier_point_deflection(*size, D, x0, z0, load=load)
    assert w_drive == pytest.approx(ref, rel=POINT_LOAD_RTOL)
    assert navier_point_deflection(1.0, 1.0, 1.0, 0.5, 0.5) == pytest.approx(0.01160, rel=1e-3)
