"""The payload on the cube's top plate: its six mount modes against a rigid body on springs
computed here (numpy only), rotation = angular velocity / (i w), the quaternion sensor map,
rigid mounts as the limit of stiff ones, a run-up with a payload, and the payload-free cube
unchanged."""

from __future__ import annotations

import copy
import hashlib

import numpy as np
import pytest
import scipy.linalg
from conftest import SCENARIOS

import satsim.modelgen.payload as payload_module
from satsim.analysis.frf import resultant, to_db
from satsim.modelgen import generate
from satsim.modelgen.box_mesh import box_mesh
from satsim.modelgen.cube import vertex_picker
from satsim.pipeline.runup import run_runup
from satsim.scenario import load_raw, validate
from satsim.scenario.load import set_path
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant

BASE = load_raw(SCENARIOS / "cube_elastic_payload.yaml")
#: A cube of 1e9 kg plates (5e6 kg per vertex at 4 cells) is a rigid ground for a 20 kg
#: payload: its own modes end below 1 Hz (0.73 Hz measured), the payload's start at 24.6 Hz,
#: and the base's compliance shifts them by about m_payload / m_vertex ~ 1e-5 (measured:
#: 4e-7). The tolerance leaves two decades for that.
HEAVY_PLATE_KG = 1e9
MOUNT_MODES_RTOL = 1e-4
#: rot = rate / (i w) holds exactly for the linear maps (both from the same state); what is
#: left is round-off of the finite-difference sensor maps.
INTEGRAL_RTOL = 1e-7
#: Rigid mounts vs 1e10 N/m mounts at the same points: median |dB| over 1-200 Hz of every
#: output (measured at 6 cells: at most 0.031 dB; 1e9 N/m: 0.15 dB, 1e8: 1.1 dB).
RIGID_LIMIT_DB = 0.1
#: Run-up order 1 vs the run's linear prediction away from resonance (the plate centres'
#: acceptance, tests/runup/test_cube_runup.py).
RUNUP_VS_LINEAR_TOL_DB = 1.0


def scenario(**changes):
    raw = copy.deepcopy(BASE)
    for key, value in changes.items():
        raw = set_path(raw, key.replace("__", "."), value)
    return validate(raw)


def linearised(sc):
    plant = compile_plant(generate(sc))
    return plant, linear.linearize(plant)


def rigid_body_on_springs(mass, inertia, com, points, k):
    """Natural frequencies (Hz) of a rigid body (mass, principal inertia along x, y, z about
    com) on springs of stiffness k along x, y and z at each of ``points`` (n x 3), to a fixed
    ground. Coordinates: translation t of the mass centre and small rotation theta; a point
    at r = p - com moves t + theta x r, so a spring along e stretches e.t + (r x e).theta."""
    K = np.zeros((6, 6))
    for p in points:
        r = p - com
        for e in np.eye(3):
            g = np.concatenate([e, np.cross(r, e)])
            K += k * np.outer(g, g)
    M = np.diag([mass, mass, mass, *inertia])
    return np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)) / (2 * np.pi)


CASES = {
    # the shipped payload: 3 mounts, a box, centred
    "shipped": {},
    # 5 mounts, inertia given, off centre, low mass centre
    "five_mounts": {"model__payload__size": None, "model__payload__inertia": [0.5, 0.8, 0.6],
                    "model__payload__position": [0.4, 0.62], "model__payload__height": 0.1,
                    "model__payload__mounts": {"count": 5, "radius": 0.12,
                                               "stiffness": 2.0e6, "damping": 0.0}},
}


@pytest.mark.parametrize("case", CASES)
def test_mount_modes_match_rigid_body_on_springs(case):
    # the Kirchhoff cube: no rotation joints, whose light high modes would top the spectrum
    sc = scenario(model__wheels=[], model__cube__cells=4, allow_implausible=True,  # 1e9 kg
                  model__cube__plate_mass=HEAVY_PLATE_KG, model__cube__shear="kirchhoff",
                  **CASES[case])
    p, L = sc.model.payload, sc.model.cube.size
    _, lin = linearised(sc)
    lam = scipy.linalg.eigh(0.5 * (lin.K + lin.K.T), 0.5 * (lin.M + lin.M.T), eigvals_only=True)
    f = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    # The reference, from the scenario's numbers only.
    x, z = np.array(p.position) * L
    a = 2 * np.pi * np.arange(p.mounts.count) / p.mounts.count
    points = np.column_stack([x + p.mounts.radius * np.cos(a), np.full(len(a), L),
                              z + p.mounts.radius * np.sin(a)])
    if p.inertia is not None:
        inertia = np.array(p.inertia)
    else:
        sa, sb, sc_ = p.size
        inertia = p.mass / 12 * np.array([sb**2 + sc_**2, sa**2 + sc_**2, sa**2 + sb**2])
    want = rigid_body_on_springs(p.mass, inertia, np.array([x, L + p.height, z]), points,
                                 p.mounts.stiffness)
    assert f[-7] < 0.1 * want[0]  # the cube's modes are far below: the top six are the payload's
    np.testing.assert_allclose(f[-6:], want, rtol=MOUNT_MODES_RTOL)
    if case == "shipped":  # the numbers the scenario's description quotes
        np.testing.assert_allclose(want, [24.57, 24.57, 70.28, 86.08, 147.72, 147.72], atol=0.01)


@pytest.fixture(scope="module")
def coarse_payload():
    sc = scenario(model__cube__cells=4)
    plant, lin = linearised(sc)
    return sc, plant, lin


def test_rotation_is_the_integral_of_the_angular_velocity(coarse_payload):
    _, plant, lin = coarse_payload
    f = np.linspace(1.0, 200.0, 60)
    H = linear.frf(lin, f)
    w = 2 * np.pi * f
    for axis in "xyz":
        rot = H[:, plant.output_index(f"rot_payload_{axis}")]
        rate = H[:, plant.output_index(f"rate_payload_{axis}")]
        np.testing.assert_allclose(rot, rate / (1j * w), rtol=INTEGRAL_RTOL)
        assert np.all(np.abs(rot) > 0)


def test_quaternion_vector_part_times_two_is_the_small_rotation(coarse_payload):
    """Sq of the framequat rows: 2 x (x, y, z) is the identity on the payload's hinges about
    x, y, z and zero on every other DOF."""
    _, plant, lin = coarse_payload
    m = plant.model
    adr = int(m.sensor("payload_quat").adr[0])
    dofs = [int(m.jnt_dofadr[m.joint(f"payload_r{a}").id]) for a in "xyz"]
    S = 2 * lin.Sq[adr + 1:adr + 4]
    np.testing.assert_allclose(S[:, dofs], np.eye(3), atol=1e-9)
    rest = np.delete(S, dofs, axis=1)
    assert np.abs(rest).max() < 1e-9
    np.testing.assert_allclose(lin.Sq[adr], 0.0, atol=1e-9)  # the scalar part is second order


def test_rigid_mounts_are_the_limit_of_stiff_mounts(monkeypatch):
    """A rigid mount carries the mount point's vertex; stiff springs from mount points placed
    at those vertices must converge to it."""
    cells = 6
    original = payload_module.payload_geometry

    def at_vertices(payload, L):
        g = original(payload, L)
        mesh = box_mesh(L, cells, 1.0)
        top = np.setdiff1d(mesh.face_vertices["top"], mesh.face_edge["top"])
        pick = vertex_picker(mesh, top)
        points = np.array([mesh.points[pick(p)] for p in g.mounts])
        return payload_module.PayloadGeometry(com=g.com, mounts=points, inertia=g.inertia,
                                              box=g.box)

    monkeypatch.setattr(payload_module, "payload_geometry", at_vertices)
    f = np.arange(1.0, 201.0)
    H = {}
    for label, mounts in (("rigid", {"radius": 0.15, "rigid": True}),
                          ("stiff", {"radius": 0.15, "stiffness": 1e10, "damping": 80.0})):
        # rigid mounts carry vertices: offered on the Kirchhoff cube only
        plant, lin = linearised(scenario(model__cube__cells=cells, model__cube__shear="kirchhoff",
                                         model__payload__mounts=mounts))
        assert lin.method.startswith("coloured")  # no equality constraint, no fallback
        H[label] = linear.frf(lin, f)
    err = np.median(np.abs(to_db(H["stiff"]) - to_db(H["rigid"])), axis=0)
    assert err.max() < RIGID_LIMIT_DB, dict(zip(plant.output_names, err.round(4)))


def test_payload_free_cube_is_unchanged():
    """The generated MJCF of the shipped cubes without a payload, byte for byte as before the
    payload existed (sha256 at 7a8ee87; change these only with a deliberate cube change: the
    elastic cube's since its free edges' end-corrected vertex masses and its joint springs at
    their points, interpolated between vertices). The Kirchhoff option (``shear: kirchhoff``),
which these digests pinned before the core's shear became the default."""
    want = {"cube_elastic": "9218e9ebbfe32a12ae2cdc58c740f8a17ca819975998881fc9a8a48648c205fb",
            "cube_rigid": "72fbf55fdf71b14be72bdd25f3e4efd0f47ba4e8a02225ede958ee3c7818ec2a"}
    for name, digest in want.items():
        raw = load_raw(SCENARIOS / f"{name}.yaml", ["model.cube.shear=kirchhoff",
                                                    "analysis.timestep_s=2.1739130434782608e-05"])
        xml = generate(validate(raw)).xml
        assert hashlib.sha256(xml.encode()).hexdigest() == digest, name


def test_cube_runup_with_payload_tracks_its_linear_prediction():
    """A short run-up of the coarse cube with the payload: the payload outputs are tracked,
    and away from resonance their order-1 resultants match the run's linear prediction
    within 1 dB (rigid bottom: the elastic one's broad modes leave no plateau far from one)."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "cube_rigid_runup.yaml"))
    raw["model"]["payload"] = copy.deepcopy(BASE["model"]["payload"])
    raw["model"]["cube"]["cells"] = 4
    raw["model"]["cube"]["shear"] = "kirchhoff"  # the run-up's check, as test_cube_runup.py
    a = raw["analysis"]
    a["timestep_s"] = 5e-5
    a["settle"] = {"initial_state": "linear_steady_state", "cycles": 0.0, "min_time_s": 0.25}
    # 1 s plateaus: with 0.5 s the coarse cube's lightly damped payload-plate modes near
    # 40 Hz still rang into the 50 Hz plateau (2.7 dB; 0.4 dB at 1 s)
    a["run_up"]["profile"] = {"kind": "stepped", "start_rpm": 1200.0, "stop_rpm": 6000.0,
                              "steps": 9, "duration_s": 9.0, "control": "prescribed"}
    raw["outputs"] = {"plot": False, "log": {"mcap": False, "rerun": False}}
    result = run_runup(validate(raw))
    names = list(result.output_names)
    far = ~result.near_resonance[:, 0]
    assert far.sum() >= 2, result.track.speed
    # Not rot: the free-floating cube's attitude drifts during a run-up (a ramp the order
    # tracking leaks into order 1: measured 8-16 dB above the steady-state prediction here,
    # while its derivative, the rate, tracks); docs/payload.md.
    assert np.all(np.isfinite(result.track.amplitude[:, 0, names.index("rot_payload_x")]))
    for kind in ("accel", "rate"):  # resultants, as the plate centres' run-up test
        cols = [names.index(f"{kind}_payload_{axis}") for axis in "xyz"]
        got = resultant(result.track.amplitude[far, 0], cols)
        want = resultant(result.linear[far, 0], cols)
        assert np.all(np.abs(to_db(got) - to_db(want)) < RUNUP_VS_LINEAR_TOL_DB), kind
