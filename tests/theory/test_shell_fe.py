"""Flat-shell finite element (satsim.theory.shell_fe) against patch tests and Kirchhoff plates."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from satsim.theory import cube_fe
from satsim.theory import fe_solve as fs
from satsim.theory import shell_fe as fe
from satsim.theory.convergence import fitted_order

#: Patch tests and in-plane pure bending are exact for DKQ / QM6: only round-off remains.
EXACT_RTOL = 1e-9
#: The brief's accuracy target at the fine mesh (32 x 32 quads; FV12 at 40 x 40).
FINE_RTOL = 5e-3
#: DKQ's rotations are quadratic (serendipity) with Kirchhoff constraints: energy and
#: eigenvalue errors fall as h^2. On the meshes used (8-32 per side) the fitted slope of
#: log |error| against log h is 2.0 +- 0.1 for every mode; 0.3 leaves room for pre-asymptotic
#: terms at the coarse end without accepting a first-order element.
EXPECTED_ORDER = 2.0
ORDER_TOL = 0.3
MESHES = (8, 16, 32)
#: Leissa (NASA SP-160), omega a^2 sqrt(rho_h / D); his Ritz values are upper bounds, high by at
#: most ~0.05 %, far inside FINE_RTOL.
LEISSA_CLAMPED = np.array([35.99, 73.41, 73.41, 108.27, 131.64, 132.24])
LEISSA_FREE_NU03 = np.array([13.468, 19.596, 24.270, 34.801, 34.801, 61.093])
#: Leissa SS-SS-SS-C square (one edge clamped).
LEISSA_SSSC = 23.65
#: Timoshenko & Woinowsky-Krieger: centre deflection of a clamped square plate under a central
#: point load, w = alpha P a^2 / D (tabulated 0.00560; series value 0.005612).
CLAMPED_POINT_ALPHA = 0.005612
#: A point load's deflection converges more slowly than the frequencies (log-singular
#: moments under the load); at 32 x 32 DKQ is within 0.5 %: 1 % tolerance.
POINT_LOAD_RTOL = 1e-2

UNIT = fe.Shell(bending=1.0, poisson=0.3, membrane=1e6, mass_per_area=1.0)


def lam(freq_hz, a=1.0, shell=UNIT):
    return 2 * np.pi * np.asarray(freq_hz) * a**2 * np.sqrt(shell.mass_per_area / shell.bending)


def square(n, shell=UNIT):
    mesh = fe.grid_mesh([0, 0, 0], [1, 0, 0], [0, 1, 0], n, n, "plate")
    return mesh, fe.assemble(mesh, shell)


def edge_nodes(mesh):
    p = mesh.nodes
    return np.flatnonzero(np.isclose(p[:, 0], 0) | np.isclose(p[:, 0], 1)
                          | np.isclose(p[:, 1], 0) | np.isclose(p[:, 1], 1))


def solve_modes(mesh, mats, fixed, count):
    keep = np.setdiff1d(np.arange(mesh.dof_count), fixed)
    k = fs.restrict(mats.stiffness, keep)
    m = fs.restrict(sp.diags(mats.mass), keep)
    return fs.modes(k, m, count)[0]


def plate_lambdas(n, boundary):
    """First six bending lambdas of the unit square; in-plane DOFs fixed (decoupled when flat)."""
    mesh, mats = square(n)
    inplane = fe.node_dofs(np.arange(len(mesh.nodes)), [0, 1, 5])
    edge = fe.node_dofs(edge_nodes(mesh), [2] if boundary == "ss" else [2, 3, 4])
    return lam(solve_modes(mesh, mats, np.union1d(inplane, edge), 6))


# ------------------------------------------------------------------------------ patch tests


def distorted_patch():
    """2 x 2 elements over [0, 2]^2 with the centre node moved off the grid."""
    mesh = fe.grid_mesh([0, 0, 0], [2, 0, 0], [0, 2, 0], 2, 2, "patch")
    nodes = mesh.nodes.copy()
    centre = np.flatnonzero(np.all(np.isclose(nodes[:, :2], 1.0), axis=1))[0]
    nodes[centre, :2] = (1.23, 0.81)
    return fe.ShellMesh(nodes, mesh.quads, mesh.part, mesh.part_names), centre


def solve_with_boundary(mats, ndof, fixed, values):
    free = np.setdiff1d(np.arange(ndof), fixed)
    k = mats.stiffness.tocsr()
    rhs = -k[free][:, fixed] @ values
    x = np.zeros(ndof)
    x[fixed] = values
    x[free] = fs.static(k[free][:, free], rhs)
    return x


def test_bending_patch_constant_curvature_is_exact():
    mesh, centre = distorted_patch()
    mats = fe.assemble(mesh, UNIT)
    a, b, c = 0.7, -0.3, 0.45  # w = (a x^2 + b y^2 + c x y) / 2

    def exact(p):
        x, y = p[:, 0], p[:, 1]
        w = 0.5 * (a * x**2 + b * y**2 + c * x * y)
        return np.column_stack([w, b * y + 0.5 * c * x, -(a * x + 0.5 * c * y)])

    boundary = np.setdiff1d(np.arange(len(mesh.nodes)), [centre])
    inplane = fe.node_dofs(np.arange(len(mesh.nodes)), [0, 1, 5])
    bend = fe.node_dofs(boundary, [2, 3, 4])
    fixed = np.concatenate([inplane, bend])
    values = np.concatenate([np.zeros(len(inplane)), exact(mesh.nodes[boundary]).ravel()])
    order = np.argsort(fixed)
    x = solve_with_boundary(mats, mesh.dof_count, fixed[order], values[order])
    got = x[fe.node_dofs([centre], [2, 3, 4])]
    np.testing.assert_allclose(got, exact(mesh.nodes[[centre]])[0], rtol=EXACT_RTOL,
                               atol=EXACT_RTOL)


def test_membrane_patch_linear_field_is_exact():
    mesh, centre = distorted_patch()
    mats = fe.assemble(mesh, UNIT)

    def exact(p):  # linear u, v; theta_z = the (constant) in-plane rotation
        x, y = p[:, 0], p[:, 1]
        u, v = 0.1 * x + 0.2 * y, -0.3 * x + 0.05 * y
        return np.column_stack([u, v, np.full_like(x, 0.5 * (-0.3 - 0.2))])

    boundary = np.setdiff1d(np.arange(len(mesh.nodes)), [centre])
    bend = fe.node_dofs(np.arange(len(mesh.nodes)), [2, 3, 4])
    inplane = fe.node_dofs(boundary, [0, 1, 5])
    fixed = np.concatenate([bend, inplane])
    values = np.concatenate([np.zeros(len(bend)), exact(mesh.nodes[boundary]).ravel()])
    order = np.argsort(fixed)
    x = solve_with_boundary(mats, mesh.dof_count, fixed[order], values[order])
    got = x[fe.node_dofs([centre], [0, 1, 5])]
    np.testing.assert_allclose(got, exact(mesh.nodes[[centre]])[0], rtol=EXACT_RTOL,
                               atol=EXACT_RTOL)


#: The drilling penalty against the bilinear field's rotation stiffens in-plane bending by
#: ~0.09 drill_factor on this strip (measured: 8.9e-5 at the default 1e-3, 8.9e-6 at 1e-4):
#: allow 1e-4 at the default.
DRILL_BENDING_RTOL = 1e-4


@pytest.mark.parametrize("drill", [0.0, UNIT.drill_factor])
def test_inplane_pure_bending_of_a_cantilever(drill):
    # Strip 4 x 0.5 (one element across), end couple M: tip v = M l^2 / (2 E t I) exactly for
    # QM6 rectangles (the incompatible modes carry the bending); theta_z fixed without drill.
    length, depth, moment = 4.0, 0.5, 3.0
    shell = fe.Shell(UNIT.bending, UNIT.poisson, UNIT.membrane, 1.0, drill_factor=drill)
    mesh = fe.grid_mesh([0, -depth / 2, 0], [length, 0, 0], [0, depth, 0], 8, 1, "beam")
    mats = fe.assemble(mesh, shell)
    p = mesh.nodes
    root = np.flatnonzero(np.isclose(p[:, 0], 0))
    tip = np.flatnonzero(np.isclose(p[:, 0], length))
    fixed = np.concatenate([fe.node_dofs(np.arange(len(p)), [2, 3, 4] if drill else [2, 3, 4, 5]),
                            fe.node_dofs(root, [0]),
                            fe.node_dofs(root[np.isclose(p[root, 1], -depth / 2)], [1])])
    # fix v at one root node only: the exact field has v(0, y) = -M nu y^2 / (2 E I)
    free = np.setdiff1d(np.arange(mesh.dof_count), fixed)
    load = np.zeros(mesh.dof_count)
    for i in tip:  # couple +-M/d at the tip nodes (the consistent load of a linear stress)
        load[6 * i] = -np.sign(p[i, 1]) * moment / depth
    k = mats.stiffness.tocsr()
    x = np.zeros(mesh.dof_count)
    x[free] = fs.static(k[free][:, free], load[free])
    e_t = UNIT.membrane * (1 - UNIT.poisson**2)
    inertia = depth**3 / 12
    v_root = x[6 * root + 1]
    v_tip = x[6 * tip + 1]
    # the exact plane-stress field has v(x, +-d/2) equal on both faces: v_tip - v_root = M l^2/2EI
    np.testing.assert_allclose(v_tip - v_root.mean(), moment * length**2 / (2 * e_t * inertia),
                               rtol=DRILL_BENDING_RTOL if drill else EXACT_RTOL)


# ------------------------------------------------------------------------------ plate modes


@pytest.mark.parametrize("boundary", ["ss", "clamped"])
def test_square_plate_modes_converge_at_second_order(boundary):
    ref = (np.pi**2 * np.array([2, 5, 5, 8, 10, 10]) if boundary == "ss" else LEISSA_CLAMPED)
    lams = np.array([plate_lambdas(n, boundary) for n in MESHES])
    err = lams / ref - 1
    print(f"\n{boundary} relative errors (rows n = {MESHES}):\n{np.array2string(err, precision=5)}")
    np.testing.assert_allclose(lams[-1], ref, rtol=FINE_RTOL)
    orders = [fitted_order(1.0 / np.array(MESHES), err[:, j]) for j in range(6)]
    print("observed orders", np.round(orders, 3))
    assert np.all(np.abs(np.array(orders) - EXPECTED_ORDER) < ORDER_TOL)


def test_nafems_fv12_free_plate_six_rigid_and_six_elastic_modes():
    # 10 x 10 x 0.05 m steel plate, all 6 DOF free (membrane and drilling included).
    e, nu, t, rho, a = 200e9, 0.3, 0.05, 8000.0, 10.0
    shell = fe.Shell(bending=e * t**3 / (12 * (1 - nu**2)), poisson=nu,
                     membrane=e * t / (1 - nu**2), mass_per_area=rho * t)
    results = []
    for n in (10, 20, 40):
        mesh = fe.grid_mesh([0, 0, 0], [a, 0, 0], [0, a, 0], n, n, "fv12")
        f = solve_modes(mesh, fe.assemble(mesh, shell), np.array([], int), 12)
        assert np.all(np.abs(f[:6]) < 1e-3 * f[6]), f[:7]
        results.append(lam(f[6:], a, shell))
    err = np.array(results) / LEISSA_FREE_NU03 - 1
    print("\nFV12 relative errors (n = 10, 20, 40):\n", np.array2string(err, precision=5))
    np.testing.assert_allclose(results[-1], LEISSA_FREE_NU03, rtol=FINE_RTOL)
    orders = [fitted_order(a / np.array([10, 20, 40]), err[:, j]) for j in range(6)]
    print("observed orders", np.round(orders, 3))
    assert np.all(np.abs(np.array(orders) - EXPECTED_ORDER) < ORDER_TOL)


def l_plate_lambdas(n):
    """Two unit squares joined rigidly at 90 deg along x; the other edges simply supported."""
    mesh = fe.merge([fe.grid_mesh([0, 0, 0], [1, 0, 0], [0, 0, 1], n, n, "a"),
                     fe.grid_mesh([0, 0, 0], [1, 0, 0], [0, 1, 0], n, n, "b")])
    p = mesh.nodes
    outer = np.flatnonzero(np.isclose(p[:, 0], 0) | np.isclose(p[:, 0], 1)
                           | np.isclose(p[:, 1], 1) | np.isclose(p[:, 2], 1))
    return lam(solve_modes(mesh, fe.assemble(mesh, UNIT), fe.node_dofs(outer, [0, 1, 2]), 2))


def test_l_plate_folded_joint_oracle():
    # A/D = 1e6 m^-2: the joint line does not move; antisymmetric mode = SS plate (2 pi^2),
    # symmetric mode = plate clamped at the joint (SS-SS-SS-C, Leissa 23.65).
    ref = np.array([2 * np.pi**2, LEISSA_SSSC])
    lams = np.array([l_plate_lambdas(n) for n in MESHES])
    err = lams / ref - 1
    print("\nL-plate relative errors (n = 8, 16, 32):\n", np.array2string(err, precision=5))
    np.testing.assert_allclose(lams[-1], ref, rtol=FINE_RTOL)
    orders = [fitted_order(1.0 / np.array(MESHES), err[:, j]) for j in range(2)]
    print("observed orders", np.round(orders, 3))
    assert np.all(np.abs(np.array(orders) - EXPECTED_ORDER) < ORDER_TOL)


# ----------------------------------------------------------------------------------- statics


def centre_deflection(n, boundary):
    mesh, mats = square(n)
    inplane = fe.node_dofs(np.arange(len(mesh.nodes)), [0, 1, 5])
    edge = fe.node_dofs(edge_nodes(mesh), [2] if boundary == "ss" else [2, 3, 4])
    fixed = np.union1d(inplane, edge)
    free = np.setdiff1d(np.arange(mesh.dof_count), fixed)
    centre = np.flatnonzero(np.all(np.isclose(mesh.nodes[:, :2], 0.5), axis=1))[0]
    load = np.zeros(mesh.dof_count)
    load[6 * centre + 2] = 1.0
    k = mats.stiffness.tocsr()
    x = np.zeros(mesh.dof_count)
    x[free] = fs.static(k[free][:, free], load[free])
    return x[6 * centre + 2]


def navier_point_load_alpha(nu_terms=400):
    """SS square, central unit load: w / (P a^2 / D) = 4 / pi^4 sum_{m,n odd} 1/(m^2 + n^2)^2."""
    m = np.arange(1, 2 * nu_terms, 2)
    return 4 / np.pi**4 * float(np.sum(1.0 / (m[:, None] ** 2 + m[None, :] ** 2) ** 2))


def test_point_load_static_deflection():
    assert centre_deflection(32, "ss") == pytest.approx(navier_point_load_alpha(),
                                                        rel=POINT_LOAD_RTOL)
    assert centre_deflection(32, "clamped") == pytest.approx(CLAMPED_POINT_ALPHA,
                                                             rel=POINT_LOAD_RTOL)


# ----------------------------------------------------------------------------------- box


def test_free_box_has_exactly_six_rigid_body_modes():
    mesh = cube_fe.box_mesh(1.0, 6, separate_bottom=False)
    f = solve_modes(mesh, fe.assemble(mesh, UNIT), np.array([], int), 8)
    assert np.all(np.abs(f[:6]) < 1e-4 * f[6]), f
    assert f[6] > 0.5 * f[7]


def test_acm_interpolation_reproduces_nodes_and_cubics_on_edges():
    a, b = 0.7, 0.4
    for (x, y), i in (((0, 0), 0), ((a, 0), 1), ((a, b), 2), ((0, b), 3)):
        row = fe.acm_deflection_row(a, b, x, y)
        np.testing.assert_allclose(row, np.eye(12)[3 * i], atol=1e-12)
    # w = x^3 on the edge y = 0 is a cubic with the right end slopes: reproduced exactly
    nodal = np.array([0, 0, 0, a**3, 0, -3 * a**2, a**3, 0, -3 * a**2, 0, 0, 0])
    assert fe.acm_deflection_row(a, b, 0.3, 0.0) @ nodal == pytest.approx(0.3**3, rel=1e-12)


# ------------------------------------------------------- transverse shear (issue 27)

#: A soft-core sandwich: S h^2 / D ~ 0.2 at 16 elements across a unit square.
SANDWICH = fe.Shell(bending=1.8e4, poisson=0.29, membrane=2.4e8, mass_per_area=50.0,
                    shear=(2.25e6, 3.27e6))
#: The Mindlin box with S x 1e6 against the DKQ box on the same mesh: both converge to the
#: Kirchhoff box at order 2 with different constants (measured: 1.7 % apart at 12 quads per
#: edge, 0.41 % at 24, i.e. 0.24 of it).
KIRCHHOFF_LIMIT_RTOL = 0.006
KIRCHHOFF_LIMIT_RATIO = 0.4


def test_mindlin_shell_on_a_flat_plate_is_the_plate_reference():
    """The shell's MITC4 (through its own frames, DOF map and assembly) equals
    satsim.theory.mindlin_plate on a hard simply supported plate, whose exact series
    tests/theory/test_mindlin_plate.py checks."""
    from satsim.theory import mindlin_plate as mp

    n = 12
    mesh = fe.grid_mesh([0, 0, 0], [1, 0, 0], [0, 1, 0], n, n, "plate")
    mats = fe.assemble(mesh, SANDWICH)
    p = mesh.nodes
    on_x = np.flatnonzero(np.isclose(p[:, 0], 0) | np.isclose(p[:, 0], 1))
    on_y = np.flatnonzero(np.isclose(p[:, 1], 0) | np.isclose(p[:, 1], 1))
    # hard support: w and the rotation about the edge's normal (theta_x on x = const edges)
    fixed = np.unique(np.concatenate([fe.node_dofs(np.arange(len(p)), [0, 1, 5]),
                                      fe.node_dofs(on_x, [2, 3]), fe.node_dofs(on_y, [2, 4])]))
    f = solve_modes(mesh, mats, fixed, 6)
    plate = mp.MindlinPlate(1.0, 1.0, mp.isotropic_d(1.8e4, 0.29), 2.25e6, 3.27e6, 50.0)
    np.testing.assert_allclose(f, mp.frequencies(plate, n, n, ("ss_hard",) * 4), rtol=1e-9)


def test_mindlin_box_reaches_the_kirchhoff_box_and_shear_lowers_it():
    """No locking on the folded box: with S x 1e6 the Mindlin box and the DKQ box approach
    each other as the mesh refines (the Kirchhoff box is their common limit); the real core
    lowers every mode."""
    stiff = fe.Shell(SANDWICH.bending, SANDWICH.poisson, SANDWICH.membrane,
                     SANDWICH.mass_per_area, shear=(2.25e12, 3.27e12))
    kirchhoff = fe.Shell(SANDWICH.bending, SANDWICH.poisson, SANDWICH.membrane,
                         SANDWICH.mass_per_area)
    gaps = []
    for n in (12, 24):
        mesh = cube_fe.box_mesh(1.0, n, separate_bottom=False)
        f_stiff, f_k = (solve_modes(mesh, fe.assemble(mesh, s), np.array([], int), 18)[6:]
                        for s in (stiff, kirchhoff))
        gaps.append(np.max(np.abs(f_stiff / f_k - 1)))
    assert gaps[1] < KIRCHHOFF_LIMIT_RTOL
    assert gaps[1] < KIRCHHOFF_LIMIT_RATIO * gaps[0]
    f_shear = solve_modes(mesh, fe.assemble(mesh, SANDWICH), np.array([], int), 18)[6:]
    assert np.all(f_shear < f_k)
