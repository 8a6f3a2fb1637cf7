"""Cube satellite: joined plates (rigid joints proven on the two-span oracle), wheel units,
time vs frequency domain, and the elastic bottom's effect."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import band_mean, to_db
from satsim.modelgen import laminate as lam
from satsim.modelgen.box_mesh import box_mesh
from satsim.modelgen.cube import add_box_faces
from satsim.modelgen.isolator import new_parts
from satsim.modelgen.mjcf import to_text
from satsim.modelgen.types import GeneratedModel
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.scenario.schema import Analysis, Laminate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant
from satsim.theory import laminate_clt as clt

#: Two-span plate oracle (reference.md §3): an L of two square plates, outer edges simply
#: supported, joint line held by the other plate's in-plane stiffness. Antisymmetric mode =
#: SS plate, omega a^2 sqrt(rho_h/D) = 2 pi^2; symmetric mode = plate clamped at the joint,
#: SS elsewhere: 23.65 (Leissa, C-S-S-S square). A hinge would give 2 pi^2 twice.
SS_SQUARE = 2 * np.pi**2
CSSS_SQUARE = 23.65
#: Measured at 8 / 12 / 16 / 20 cells: antisymmetric +0.51 / +0.38 / +0.26 / +0.17 %,
#: symmetric -0.55 / -0.45 / -0.45 / -0.51 % (the joint line's in-plane support is finite).
SS_TOL = 0.02
CSSS_TOL = 0.02


def l_joint_modes(n: int, *, size: float = 0.8, mass: float = 20.0):
    """Lowest frequency parameters omega a^2 sqrt(rho_h / D) of the rigidly joined L."""
    shell = lam.equivalent_shell(Laminate())
    rho_h = mass / size**2
    mesh = box_mesh(size, n, rho_h, faces_used=("bottom", "side_x0"))
    P = mesh.points
    edge = set(np.concatenate([mesh.face_edge[f] for f in mesh.faces]).tolist())
    joint = {i for i in edge if abs(P[i, 0]) < 1e-9 and abs(P[i, 1]) < 1e-9}
    ends = {i for i in joint if abs(P[i, 2]) < 1e-9 or abs(P[i, 2] - size) < 1e-9}
    parts = new_parts("L", Analysis(frequencies_hz=[1.0], integrator="Euler", timestep_s=1e-5))
    add_box_faces(parts, mesh, size, shell=shell, beta=0.0, radius=0.01,
                  pinned=frozenset((edge - joint) | ends))
    plant = compile_plant(GeneratedModel(name="L", xml=to_text(parts.root), inputs=(),
                                         outputs=()))
    f = linear.modes(linear.linearize(plant), 4).frequencies_hz
    return f * 2 * np.pi * size**2 * np.sqrt(rho_h / shell.bending)


@pytest.mark.parametrize("cells", [8, 12])
def test_rigid_joint_matches_two_span_plate(cells):
    f = l_joint_modes(cells)
    assert f[0] == pytest.approx(SS_SQUARE, rel=SS_TOL)
    assert f[1] == pytest.approx(CSSS_SQUARE, rel=CSSS_TOL)
    # The joint carries moment: the symmetric mode is far above the hinge value (2 pi^2).
    assert f[1] / f[0] > 1.15


def small_cube(joint: str, **analysis):
    raw = load_raw(SCENARIOS / f"cube_{joint}.yaml")
    raw["model"]["cube"]["cells"] = 6
    raw["analysis"].update(analysis)
    return validate(raw)


def test_free_cube_has_six_rigid_body_modes_plus_wheel_spins():
    sc = small_cube("rigid")
    md = linear.modes(build(sc)[2], 20)
    n_zero = int(np.sum(md.frequencies_hz < 0.1))
    assert n_zero == 6 + len(sc.model.wheels)
    assert md.frequencies_hz[n_zero] > 1.0


#: A coarse (6-cell) cube's short multisine against its FRF, for CI speed; the claim at the
#: default mesh (the main job within 0.12 dB) lives in `satsim verify` (case main_job).
COARSE_TD_VS_FD_DB = 1.0


@pytest.mark.parametrize("joint", ["rigid", "elastic"])
def test_coarse_6_cell_cube_time_domain_matches_frequency_domain_within_1_db(joint):
    sc = small_cube(joint, method="multisine",
                    frequencies_hz={"spacing": "linear", "start_hz": 10.0, "stop_hz": 200.0,
                                    "count": 20},
                    multisine={"resolution_hz": 10.0, "periods": 3})
    case = run_case(sc)
    for name in ("accel_top", "accel_side"):
        o = case.frf.output(name)
        lin_db = to_db(o.linear)
        err = np.abs(o.db - lin_db)
        # Anti-resonances (local minima of the linear curve) excepted.
        minima = np.zeros_like(err, dtype=bool)
        minima[1:-1] = (lin_db[1:-1] < lin_db[:-2]) & (lin_db[1:-1] < lin_db[2:])
        assert np.max(err[~minima]) < COARSE_TD_VS_FD_DB, (name, err)


def test_elastic_bottom_lowers_mean_acceleration():
    grid = {"spacing": "linear", "start_hz": 1.0, "stop_hz": 100.0, "count": 100}
    means = {}
    for joint in ("rigid", "elastic"):
        case = run_case(small_cube(joint, method="frequency_domain", frequencies_hz=grid))
        means[joint] = {s: band_mean(case.frf.freqs_hz, np.abs(case.frf.output(f"accel_{s}")
                                                                  .response), 1.0, 100.0)
                        for s in ("top", "side")}
    for s in ("top", "side"):
        assert means["elastic"][s] < means["rigid"][s], means


def test_local_plate_modes_lie_between_simply_supported_and_clamped():
    """The first mode dominated by the top plate, and by the +x side plate, of the (rigidly
    joined) cube lies between the single plate's SS and clamped fundamentals (its edges are
    held by the neighbouring plates: in-plane stiff, rotationally elastic)."""
    # the Kirchhoff option, as the two plate-theory bounds
    sc = validate(load_raw(SCENARIOS / "cube_rigid.yaml", ["model.cube.shear=kirchhoff"]))
    generated, plant, lin = build(sc)
    md = linear.modes(lin, 80)
    shares = linear.participation(plant.model, lin, md.shapes, generated.groups)
    cube = sc.model.cube
    shell = clt.equivalent_shell(cube.laminate)
    rho_h = cube.plate_mass / cube.size**2
    scale = np.sqrt(shell.bending / rho_h) / (2 * np.pi * cube.size**2)
    f_ss, f_clamped = SS_SQUARE * scale, 35.99 * scale  # Navier (1,1); Leissa clamped
    names = list(shares)
    dominant = np.array([names[k] for k in np.argmax([shares[g] for g in names], axis=0)])
    # The wheel units (6 x 6 rigid-body modes on their legs) come first, all below the plates.
    assert np.sum(dominant[md.frequencies_hz > 0.1] == "wheel units") >= 6 * len(sc.model.wheels)
    for face in ("top", "side_x1"):
        local = np.flatnonzero((dominant == face) & (md.frequencies_hz > 1.0))
        assert local.size, face
        f = md.frequencies_hz[local[0]]
        assert f_ss < f < f_clamped, (face, f, f_ss, f_clamped)
