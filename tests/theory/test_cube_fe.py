"""FE reference of the cube satellite (satsim.theory.cube_fe) against hand calculations."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
import scipy.sparse as sp

from satsim.scenario import load_scenario
from satsim.scenario.schema import Laminate
from satsim.theory import cube_fe as C
from satsim.theory import fe_solve as fs
from satsim.theory import laminate_clt as clt
from satsim.theory import shell_fe as fe
from satsim.theory import wheel_unit_fe as W

#: Rigid-body modes of the free box: eigenvalues are round-off of K (~1e-9 of the largest
#: entry), i.e. frequencies ~1e-3 Hz at most against a first elastic mode > 5 Hz.
RIGID_BODY_HZ = 1e-2
#: Plates 1e4 times stiffer than the real shell: their own modes sit ~100 x higher, so the
#: bottom's rigid modes on the springs differ from the rigid-plate values by ~(1/100)^2.
STIFF = 1e4
STIFF_RTOL = 2e-4
#: The hand 6 x 6 and the module's unit differ only by round-off (different reference point).
HAND_RTOL = 1e-9
#: Reduced FRF (modes to 3x the band + static and damping residuals) against the direct
#: solve: measured 3e-6 of each output's peak at 6 cells; 1e-4 leaves room for other meshes
#: while still catching a missing residual (4e-4 without the damping residuals).
REDUCED_RTOL = 1e-4
#: Clamped square, central point load (Timoshenko & Woinowsky-Krieger, series 0.005612); a
#: 24 x 24 DKQ mesh is within ~0.5 % (tests/theory/test_shell_fe.py at 32): 1 %.
CLAMPED_POINT_ALPHA = 0.005612
POINT_LOAD_RTOL = 1e-2

SIZE = 1.145
PLATE_MASS = 50.0


@pytest.fixture(scope="module")
def shell() -> fe.Shell:
    es = clt.equivalent_shell(Laminate())
    return fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                    mass_per_area=PLATE_MASS / SIZE**2)


def spec(shell, cells, joint="rigid", wheels=(), **kw):
    return C.CubeSpec(size=SIZE, plate_mass=PLATE_MASS, shell=shell, cells=cells,
                      bottom_joint=joint, wheels=tuple(wheels), **kw)


def bottom_only(system, interior=False):
    """DOFs of the nodes of the bottom plate, or of the nodes only the bottom plate holds."""
    mesh = system.mesh
    bottom = mesh.part == mesh.part_names.index("bottom")
    nodes = np.unique(mesh.quads[bottom])
    if interior:
        nodes = np.setdiff1d(nodes, mesh.quads[~bottom])
    return fe.node_dofs(nodes)


# ----------------------------------------------------------------------------- geometry


def test_perimeter_arc_runs_from_the_origin_corner():
    L = SIZE
    for arc, point, side in ((0.5, (0.5, 0, 0), "side_z0"), (1.5, (1, 0, 0.5), "side_x1"),
                             (2.5, (0.5, 0, 1), "side_z1"), (3.5, (0, 0, 0.5), "side_x0"),
                             (0.25, (0.25, 0, 0), "side_z0"), (3.75, (0, 0, 0.25), "side_x0")):
        p, s = C.perimeter_point(L, arc * L)
        np.testing.assert_allclose(p, L * np.array(point), atol=1e-12)
        assert s == side


@pytest.mark.parametrize("cells", [5, 6])
def test_sensors_follow_rigid_motion_exactly(shell, cells):
    # A rigid rotation plus translation is in every interpolation space used (bilinear
    # in-plane, ACM normal): the sensor reads it exactly, also off the nodes (odd cells).
    s = C.build_system(spec(shell, cells, "elastic"))
    theta, t = np.array([0.3, -0.2, 0.5]), np.array([1.0, 2.0, -0.5])
    x = np.zeros(s.stiffness.shape[0])
    p = s.mesh.nodes
    x[:s.mesh.dof_count] = np.column_stack([t + np.cross(theta, p),
                                            np.tile(theta, (len(p), 1))]).ravel()
    points = np.array([[SIZE / 2, SIZE, SIZE / 2], [SIZE, SIZE / 2, SIZE / 2]])
    expected = (t + np.cross(theta, points)).ravel()
    np.testing.assert_allclose(s.outputs @ x, expected, rtol=1e-12, atol=1e-12)


def test_total_mass(shell):
    units = [C.WheelUnit((0.3, 0.4)), C.WheelUnit((0.7, 0.6), W.Flywheel(mount_angle_deg=45))]
    s = C.build_system(spec(shell, 4, "elastic", units))
    trans = s.mass.diagonal()[:s.mesh.dof_count].reshape(-1, 6)[:, :3]
    np.testing.assert_allclose(trans.sum(axis=0), 6 * PLATE_MASS, rtol=1e-12)
    body = W.Hexapod().platform_mass + W.Flywheel().mass
    for u in range(2):
        block = s.mass[s.mesh.dof_count + 6 * u:, s.mesh.dof_count + 6 * u:].toarray()[:3, :3]
        np.testing.assert_allclose(block, body * np.eye(3), rtol=1e-12)


# -------------------------------------------------------------------------------- modes


@pytest.mark.parametrize("joint", ["rigid", "elastic"])
def test_free_box_has_six_rigid_body_modes(shell, joint):
    units = [C.WheelUnit((0.3, 0.4), W.Flywheel(mount_angle_deg=45, mount_axis="z"))]
    m = C.cube_modes(spec(shell, 6, joint, units), 8)
    f = m.frequencies_hz
    assert np.all(np.abs(f[:6]) < RIGID_BODY_HZ), f
    assert f[6] > 1.0


def spring_positions(count):
    """The arc rule written again: (x, z) of point k at arc (k + 1/2) 4 L / count."""
    out = []
    for k in range(count):
        s = (k + 0.5) * 4 * SIZE / count
        edge, r = int(s // SIZE), s % SIZE
        out.append([(r, 0.0), (SIZE, r), (SIZE - r, SIZE), (0.0, SIZE - r)][edge])
    return np.array(out)


def test_stiff_bottom_on_springs_matches_a_hand_mass_spring(shell):
    cells = 8
    s = C.build_system(spec(shell.scaled(STIFF), cells, "elastic"))
    keep = bottom_only(s)
    f, _ = fs.modes(fs.restrict(s.stiffness, keep), fs.restrict(s.mass, keep), 6)
    e = C.ElasticJoint()
    m, h = PLATE_MASS, SIZE / cells
    # lumped nodal masses on a uniform grid: inertia by the trapezoid rule, exact + L h^2 / 6
    i_rock = m * (SIZE**2 / 12 + h**2 / 6)
    kn = e.normal_stiffness / e.normal_points
    ki = e.inplane_stiffness / (e.inplane_points / 2)
    pn = spring_positions(e.normal_points) - SIZE / 2
    pi = spring_positions(e.inplane_points) - SIZE / 2
    px, pz = pi[0::2], pi[1::2]  # x springs at even k, z springs at odd k
    stiff = [e.normal_stiffness, e.inplane_stiffness, e.inplane_stiffness,
             kn * np.sum(pn[:, 1] ** 2), kn * np.sum(pn[:, 0] ** 2),
             ki * (np.sum(px[:, 1] ** 2) + np.sum(pz[:, 0] ** 2))]
    inertia = [m, m, m, i_rock, i_rock, 2 * i_rock]
    hand = np.sort(np.sqrt(np.array(stiff) / np.array(inertia)) / (2 * np.pi))
    np.testing.assert_allclose(f, hand, rtol=STIFF_RTOL)


def test_free_stiff_box_bottom_bounces_on_the_reduced_mass(shell):
    # Bottom (50 kg) against the other five faces (250 kg) on the vertical springs.
    m = C.cube_modes(spec(shell.scaled(STIFF), 6, "elastic"), 12)
    k = C.ElasticJoint().normal_stiffness
    f_hand = np.sqrt(k * (1 / PLATE_MASS + 1 / (5 * PLATE_MASS))) / (2 * np.pi)
    f = m.frequencies_hz[6:]
    assert np.min(np.abs(f / f_hand - 1)) < STIFF_RTOL, (f, f_hand)


#: The breathing mode against the clamped plate on the same mesh: with membranes 1e3 times
#: stiffer the edges barely move (the real membrane lowers the mode by 0.9 %); 1e-3.
BREATHING_RTOL = 1e-3


def test_breathing_mode_of_the_rigid_box_is_the_clamped_plate(shell):
    # All six faces bulging in (or out) together: by symmetry no edge rotates and, with stiff
    # membranes, no edge moves, so each face is a clamped plate. It is the box's first
    # non-degenerate elastic mode.
    cells = 12
    stiff_membrane = fe.Shell(shell.bending, shell.poisson, 1e3 * shell.membrane, 1.0)
    m = C.cube_modes(spec(stiff_membrane, cells, "rigid"), 16)
    single = [g[0] for g in m.groups if len(g) == 1 and g[0] >= 6]
    f_box = m.frequencies_hz[single[0]]
    plate = fe.grid_mesh([0, 0, 0], [SIZE, 0, 0], [0, SIZE, 0], cells, cells, "plate")
    mats = fe.assemble(plate, fe.Shell(shell.bending, shell.poisson, shell.membrane,
                                       PLATE_MASS / SIZE**2))
    p = plate.nodes
    edge = np.flatnonzero(np.isclose(p[:, 0], 0) | np.isclose(p[:, 0], SIZE)
                          | np.isclose(p[:, 1], 0) | np.isclose(p[:, 1], SIZE))
    fixed = np.union1d(fe.node_dofs(np.arange(len(p)), [0, 1, 5]), fe.node_dofs(edge))
    keep = np.setdiff1d(np.arange(plate.dof_count), fixed)
    f_plate = fs.modes(fs.restrict(mats.stiffness, keep), fs.restrict(sp.diags(mats.mass), keep),
                       1)[0][0]
    assert f_box == pytest.approx(f_plate, rel=BREATHING_RTOL)


# ----------------------------------------------------------------------------- wheel unit


def hand_unit(mount_deg, axis):
    """The default unit written out by hand: legs, body inertia about the centre of mass."""
    k, rb, rp, hgt = 50_000.0, 0.16, 0.10, 0.08
    base_deg = [-10, 10, 110, 130, 230, 250]
    plat_deg = [-50, 50, 70, 170, 190, 290]

    def pt(r, a, y):
        return np.array([r * np.cos(np.radians(a)), y, r * np.sin(np.radians(a))])

    base = np.array([pt(rb, a, 0.0) for a in base_deg])
    plat = np.array([pt(rp, a, hgt) for a in plat_deg])
    t = np.radians(mount_deg)
    spin = (np.array([0, np.cos(t), np.sin(t)]) if axis == "x"
            else np.array([-np.sin(t), np.cos(t), 0]))
    y_w = 0.08 + 0.012 + 0.01 + 0.12 * abs(np.sin(t)) + 0.03 * abs(np.cos(t))
    y_p = 0.08 + 0.006
    mass = 9.5
    com = np.array([0, (1.5 * y_p + 8.0 * y_w) / mass, 0])
    i_p = np.diag([1.5 * (3 * 0.01 + 0.012**2) / 12, 0.5 * 1.5 * 0.01,
                   1.5 * (3 * 0.01 + 0.012**2) / 12])
    i_w = 8.0 * (3 * 0.12**2 + 0.06**2) / 12 * (np.eye(3) - np.outer(spin, spin))
    inertia = i_p + i_w
    for mi, yi in ((1.5, y_p), (8.0, y_w)):
        d = np.array([0, yi, 0]) - com
        inertia = inertia + mi * (d @ d * np.eye(3) - np.outer(d, d))
    mm = np.block([[mass * np.eye(3), np.zeros((3, 3))], [np.zeros((3, 3)), inertia]])
    n = (plat - base) / np.linalg.norm(plat - base, axis=1, keepdims=True)
    j = np.hstack([n, np.cross(plat - com, n)])
    return mm, k * j.T @ j, base, plat


@pytest.mark.parametrize("mount_deg, axis", [(0.0, "x"), (45.0, "z"), (-45.0, "x"),
                                             (90.0, "z")])
def test_wheel_unit_on_rigid_ground_matches_hand_six_by_six(mount_deg, axis):
    iso, wheel = W.Hexapod(), W.Flywheel(mount_angle_deg=mount_deg, mount_axis=axis)
    mm, kk, base, plat = hand_unit(mount_deg, axis)
    np.testing.assert_allclose(W.base_points(iso), base, atol=1e-12)
    np.testing.assert_allclose(W.platform_points(iso), plat, atol=1e-12)
    m_fe, k_fe, _ = W.unit_on_ground(iso, wheel)
    f_fe = np.sqrt(scipy.linalg.eigh(k_fe, m_fe, eigvals_only=True)) / (2 * np.pi)
    f_hand = np.sqrt(scipy.linalg.eigh(kk, mm, eigvals_only=True)) / (2 * np.pi)
    np.testing.assert_allclose(f_fe, f_hand, rtol=HAND_RTOL)


def test_upright_wheel_unit_vertical_and_torsion_closed_forms():
    # Spin axis along y: the vertical and torsion modes decouple (three-fold symmetry);
    # torsion sees only the platform's polar inertia (the wheel spins freely).
    iso = W.Hexapod()
    m_fe, k_fe, _ = W.unit_on_ground(iso, W.Flywheel())
    f = np.sqrt(scipy.linalg.eigh(k_fe, m_fe, eigvals_only=True)) / (2 * np.pi)
    _, _, base, plat = hand_unit(0.0, "x")
    d = plat - base
    ell = np.linalg.norm(d, axis=1)
    f_vert = np.sqrt(6 * 50_000 * np.mean((0.08 / ell) ** 2) / 9.5) / (2 * np.pi)
    n = d / ell[:, None]
    k_tor = 50_000 * np.sum(np.cross(plat, n)[:, 1] ** 2)
    f_tor = np.sqrt(k_tor / (0.5 * 1.5 * 0.1**2)) / (2 * np.pi)
    for target in (f_vert, f_tor):
        assert np.min(np.abs(f / target - 1)) < HAND_RTOL


# --------------------------------------------------------------------------------- statics


def test_wheel_static_deflection_on_a_fixed_bottom(shell):
    # Bottom plate held: a unit vertical force at the wheel centre deflects it by
    # (K_unit^-1)_yy of the hand 6 x 6 (reference point moved to the wheel centre).
    s = C.build_system(spec(shell, 6, "rigid", [C.WheelUnit((0.37, 0.55))]))
    body = s.mesh.dof_count + np.arange(6)
    x = fs.static(fs.restrict(s.stiffness, body), np.array([0, 1.0, 0, 0, 0, 0]))
    _, kk, _, _ = hand_unit(0.0, "x")
    com_to_wheel = 0.132 - (1.5 * 0.086 + 8.0 * 0.132) / 9.5
    # translation at the wheel centre = u_com + theta x r: force through the wheel centre
    t = np.eye(6)
    t[:3, 3:] = -W.skew(np.array([0, com_to_wheel, 0]))
    compliance = t @ np.linalg.inv(kk) @ t.T
    assert x[1] == pytest.approx(compliance[1, 1], rel=1e-9)


def test_bottom_clamped_by_held_sides_point_load(shell):
    # Sides and top held, shared edge nodes included: the bottom is a clamped plate.
    # (Holding the sides but not the shared edge leaves the edge rotation to one row of side
    # elements, a rotational spring 4 D / h: +16 % at 8 cells, as a beam with end springs.)
    cells = 24
    s = C.build_system(spec(shell, cells, "rigid"))
    keep = bottom_only(s, interior=True)
    centre = np.flatnonzero(np.all(np.isclose(s.mesh.nodes, [SIZE / 2, 0, SIZE / 2]), axis=1))
    load = np.zeros(s.stiffness.shape[0])
    load[6 * centre[0] + 1] = 1.0
    x = fs.static(fs.restrict(s.stiffness, keep), load[keep])
    w = x[np.flatnonzero(keep == 6 * centre[0] + 1)[0]]
    assert w == pytest.approx(CLAMPED_POINT_ALPHA * SIZE**2 / shell.bending, rel=POINT_LOAD_RTOL)


# ------------------------------------------------------------------------------------ FRFs


def test_reduced_frf_equals_direct(shell):
    sc = load_scenario("scenarios/cube_elastic.yaml")
    cube = C.spec_from_model(sc.model, shell, 6)
    system = C.build_system(cube)
    f = np.arange(1.0, 201.0, 7.0)
    direct = C.accel_frf(cube, f, "direct", system=system)
    reduced = C.accel_frf(cube, f, "reduced", system=system)
    scale = np.abs(direct).max(axis=0)
    assert np.max(np.abs(reduced - direct) / scale) < REDUCED_RTOL


def test_spec_from_scenario_reads_the_elastic_joint(shell):
    sc = load_scenario("scenarios/cube_elastic.yaml")
    cube = C.spec_from_model(sc.model, shell, 8)
    assert cube.bottom_joint == "elastic" and len(cube.wheels) == 6
    assert cube.elastic.normal_points == 60 and cube.elastic.inplane_points == 64
    assert cube.wheels[0].flywheel.mount_angle_deg == 90.0
    assert C.stiffness_damping_beta(cube) == pytest.approx(2 * 0.005 / (2 * np.pi * 50))
    damping_plate = C.build_system(C.spec_from_model(sc.model, shell, 4, wheels=False))
    assert sp.issparse(damping_plate.damping)
