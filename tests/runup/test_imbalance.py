"""Wheel disturbance model and the imbalanced rotor: closed forms, point masses, rigid mount."""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.excitation.imbalance import (
    WheelDisturbance,
    disturbance_model,
    order_phasors,
    wheel_loads,
)
from satsim.modelgen import generate, rotor
from satsim.pipeline.runup import run_runup
from satsim.scenario import load_raw, validate
from satsim.scenario.schema import Imbalance
from satsim.theory.wheel_unit import documented_mount_frame, documented_unit

#: Issue acceptance: rigid-mount force U_s Omega^2 and torque U_d Omega^2 (both methods).
RIGID_AMPLITUDE_REL_TOL = 0.005
#: Phase of the rigid-mount loads against the wheel angle (deg): the control hold is
#: compensated to well below this (measured < 1e-3 deg).
RIGID_PHASE_TOL_DEG = 0.05
#: (a) applied vs (b) physical on a rigid mount, sample by sample through speed changes
#: (the tangential U dOmega/dt terms are ~5 % of the loads there; measured 2e-4).
APPLIED_VS_PHYSICAL_REL_TOL = 2e-3
#: Closed-form identities evaluated in double precision.
EXACT_REL_TOL = 1e-10

RPM = 2 * np.pi / 60


def point_mass_loads(phi, w, alpha, static, dynamic, radius=0.1, height=0.05):
    """Loads on the housing from point masses on a massless rotor (Newton, no formulas shared
    with excitation.imbalance): mass m0 at radius r on +x (m0 r = U_s), and two masses m1 at
    (r, 0, h) and (-r, 0, -h) (2 m1 r h = U_d), each loading the housing with -m a."""
    pts = [(static / radius, np.array([radius, 0.0, 0.0]))]
    m1 = dynamic / (2 * radius * height)
    pts += [(m1, np.array([radius, 0.0, height])), (m1, np.array([-radius, 0.0, -height]))]
    out = np.zeros((len(phi), 6))
    for k, (p, W, A) in enumerate(zip(phi, w, alpha)):
        c, s = np.cos(p), np.sin(p)
        R = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
        for m, r0 in pts:
            r = R @ r0
            acc = np.cross([0, 0, A], r) + np.cross([0, 0, W], np.cross([0, 0, W], r))
            f = -m * acc
            out[k, :3] += f
            out[k, 3:] += np.cross(r, f)
    out[:, 5] = 0.0  # the axial torque is the motor's reaction, not an imbalance load
    return out


def test_loads_equal_point_mass_reactions():
    rng = np.random.default_rng(3)
    phi = rng.uniform(0, 50, 20)
    w = rng.uniform(50, 900, 20)
    alpha = rng.uniform(-2e3, 2e3, 20)
    dist = disturbance_model(Imbalance(static=1.5e-6, dynamic=2.2e-7))
    got = wheel_loads(dist, phi, w, alpha)
    want = point_mass_loads(phi, w, alpha, 1.5e-6, 2.2e-7)
    np.testing.assert_allclose(got, want, rtol=EXACT_REL_TOL,
                               atol=EXACT_REL_TOL * np.abs(want).max())


def test_order_phasors_reproduce_constant_speed_loads():
    imb = Imbalance(harmonics=[{"harmonic": 2.0, "radial_force": 3e-7, "axial_force": 1e-7,
                                "radial_torque": 2e-8},
                               {"harmonic": 3.7, "radial_force": 1e-7}], seed=5)
    dist = disturbance_model(imb)
    w = 500.0
    phi = np.linspace(0, 4 * np.pi, 97)
    loads = wheel_loads(dist, phi, w, 0.0)
    total = sum(np.imag(order_phasors(dist, h, w)[None, :] * np.exp(1j * h * phi)[:, None])
                for h in dist.orders())
    np.testing.assert_allclose(loads, total, atol=EXACT_REL_TOL * np.abs(loads).max())
    assert dist.orders() == (1.0, 2.0, 3.7)


def test_harmonic_phases_come_from_the_seed():
    table = [{"harmonic": 2.0, "radial_force": 1e-7}, {"harmonic": 3.0, "axial_force": 1e-7}]
    a = disturbance_model(Imbalance(harmonics=table, seed=1)).phases
    b = disturbance_model(Imbalance(harmonics=table, seed=1)).phases
    c = disturbance_model(Imbalance(harmonics=table, seed=2)).phases
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    assert np.all((a >= 0) & (a < 2 * np.pi))


def test_defaults_are_the_hr12_table():
    imb = Imbalance()
    assert (imb.static, imb.dynamic) == (1.5e-6, 2.2e-7)
    assert "HR12" in imb.source


def documented_frame(scenario) -> np.ndarray:
    """docs/runup.md's mount frame of the scenario's wheel (not read from the generated XML)."""
    model = scenario.model
    return documented_mount_frame(documented_unit(model.isolator, model.flywheel).spin_axis)


@pytest.mark.parametrize("dynamic", [2.2e-7, 0.0])
def test_physical_rotor_mass_properties(dynamic):
    """The compiled rotor: com at U_s / m on its x, tensor about the com with J_xz = -U_d
    (the balanced wheel's mass and solid-cylinder inertia as docs/wheel_unit.md gives them)."""
    scenario = validate(load_raw(SCENARIOS / "isolator_rigid.yaml"))
    wheel = scenario.model.flywheel
    geo = documented_unit(scenario.model.isolator, wheel)
    root = ET.fromstring(generate(scenario).xml)
    rotor.set_rotor_imbalance(root, 1.5e-6, dynamic)
    m = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    b = m.body(rotor.WHEEL).id
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, m.body_iquat[b])
    R = R.reshape(3, 3)
    J = R @ np.diag(m.body_inertia[b]) @ R.T
    want = np.diag([geo.wheel_transverse, geo.wheel_transverse, geo.wheel_polar])
    want[0, 2] = want[2, 0] = -dynamic
    assert m.body_mass[b] == pytest.approx(wheel.mass, rel=EXACT_REL_TOL)
    np.testing.assert_allclose(m.body_ipos[b], [1.5e-6 / wheel.mass, 0, 0], rtol=EXACT_REL_TOL)
    np.testing.assert_allclose(J, want, rtol=0, atol=1e-9 * dynamic + 1e-16)


def rigid_scenario(method: str, *, control: str = "prescribed", flywheel: dict | None = None,
                   harmonics=None):
    """The isolator_runup scenario on three speed plateaus (1000, 4500, 8000 rpm)."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["run_up"] = {
        "profile": {"kind": "stepped", "start_rpm": 1000.0, "stop_rpm": 8000.0,
                    "duration_s": 0.6, "steps": 3, "control": control},
        "orders": [1.0] if harmonics is None else [1.0, 2.0]}
    raw["analysis"]["settle"] = {"initial_state": "rest", "cycles": 0.0, "min_time_s": 0.02}
    raw["excitation"]["imbalance"]["method"] = method
    if harmonics is not None:
        raw["excitation"]["imbalance"]["harmonics"] = harmonics
    if flywheel:
        raw["model"]["flywheel"] = {**raw["model"]["flywheel"], **flywheel}
    return validate(raw)


TILTED = {"mount_angle_deg": 45.0, "mount_axis": "z", "mass": 5.0, "radius": 0.09}


@pytest.mark.parametrize("method", ["applied", "physical"])
@pytest.mark.parametrize("control,flywheel", [("prescribed", None), ("torque", TILTED)],
                         ids=["upright-prescribed", "tilted-torque"])
def test_rigid_mount_loads_are_imbalance_times_speed_squared(method, control, flywheel):
    """At 1000, 4500 and 8000 rpm the mount carries a force U_s Omega^2 and a torque
    U_d Omega^2 turning with the wheel (order 1), in phase with the rotor's offset mass."""
    scenario = rigid_scenario(method, control=control, flywheel=flywheel)
    result = run_runup(scenario, mount="rigid")
    frame = documented_frame(scenario)
    imb = scenario.excitation.imbalance
    track = result.track
    np.testing.assert_allclose(track.rpm, [1000, 4500, 8000], rtol=1e-6)
    for k, w in enumerate(track.speed):
        A = track.amplitude[k, 0]
        force, torque = frame.T @ A[:3], frame.T @ A[3:]  # mount-frame components
        # F = U_s W^2 (cos phi, sin phi), T = U_d W^2 (-sin phi, cos phi): Im(X e^{i phi}).
        want_f = imb.static * w**2 * np.array([1j, 1.0])
        want_t = imb.dynamic * w**2 * np.array([-1.0, 1j])
        np.testing.assert_allclose(np.abs(force[:2]), np.abs(want_f),
                                   rtol=RIGID_AMPLITUDE_REL_TOL)
        np.testing.assert_allclose(np.abs(torque[:2]), np.abs(want_t),
                                   rtol=RIGID_AMPLITUDE_REL_TOL)
        phase = np.degrees(np.angle(np.concatenate([force[:2] / want_f, torque[:2] / want_t])))
        assert np.max(np.abs(phase)) < RIGID_PHASE_TOL_DEG, phase
        assert abs(force[2]) < 1e-6 * abs(want_f[0])  # no axial force from imbalance


def test_applied_and_physical_agree_through_speed_changes():
    rec = {m: run_runup(rigid_scenario(m), mount="rigid").record for m in ("applied", "physical")}
    a, b = rec["applied"], rec["physical"]
    np.testing.assert_array_equal(a.time_s, b.time_s)
    # An upright wheel (spin axis y): force x, z and torque x, z carry the imbalance; the
    # axial torque y is the motor's reaction, the same in both.
    cols = [0, 2, 3, 5]
    scale = np.max(np.abs(a.outputs[:, cols]), axis=0)
    err = np.max(np.abs(a.outputs[:, cols] - b.outputs[:, cols]), axis=0) / scale
    assert np.max(err) < APPLIED_VS_PHYSICAL_REL_TOL, err


def test_harmonic_table_reaches_the_mount():
    """A Masterson-Miller harmonic (h = 2, radial force C) appears at order 2 as C Omega^2,
    also with the physical rotor (the table is applied as loads beside it)."""
    C = 4e-7
    scenario = rigid_scenario("physical", harmonics=[{"harmonic": 2.0, "radial_force": C}])
    result = run_runup(scenario, mount="rigid")
    frame = documented_frame(scenario)
    for k, w in enumerate(result.track.speed):
        force = frame.T @ result.track.amplitude[k, 1, :3]
        np.testing.assert_allclose(np.abs(force[:2]), C * w**2, rtol=RIGID_AMPLITUDE_REL_TOL)


def test_disturbance_without_imbalance_keeps_harmonics():
    d = WheelDisturbance(1e-6, 1e-7, np.array([2.0]), np.array([[1e-7, 0, 0]]), np.zeros((1, 3)))
    assert d.without_imbalance().orders() == (2.0,)
    assert d.orders() == (1.0, 2.0)
