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
    dynamic_phases,
    load_phasors,
    order_phasors,
    split_load_phasors,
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


def point_mass_loads(phi, w, alpha, static, dynamic, radius=0.1, height=0.05, delta=0.0):
    """Loads on the housing from point masses on a massless rotor (Newton, no formulas shared
    with excitation.imbalance): mass m0 at radius r on +x (m0 r = U_s), and two masses m1 at
    (r cos delta, r sin delta, h) and the opposite point (2 m1 r h = U_d: the couple turned
    by delta about the axis), each loading the housing with -m a."""
    pts = [(static / radius, np.array([radius, 0.0, 0.0]))]
    m1 = dynamic / (2 * radius * height)
    top = np.array([radius * np.cos(delta), radius * np.sin(delta), height])
    pts += [(m1, top), (m1, -top)]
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


@pytest.mark.parametrize("delta_deg", [0.0, 37.0, -135.0, 270.0])
def test_loads_equal_point_mass_reactions(delta_deg):
    rng = np.random.default_rng(3)
    phi = rng.uniform(0, 50, 20)
    w = rng.uniform(50, 900, 20)
    alpha = rng.uniform(-2e3, 2e3, 20)
    dist = disturbance_model(Imbalance(static=1.5e-6, dynamic=2.2e-7))
    delta = np.radians(delta_deg)
    got = wheel_loads(dist, phi, w, alpha, dynamic_phase=delta)
    want = point_mass_loads(phi, w, alpha, 1.5e-6, 2.2e-7, delta=delta)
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


def test_delta_zero_is_todays_loads():
    """delta = 0 (the default) gives docs/runup.md's table exactly: force U_s Omega^2 (i, 1),
    torque U_d Omega^2 (-1, i) along (e1, e2), the couple in the static imbalance's plane."""
    dist = disturbance_model(Imbalance())
    us, ud, w = dist.static, dist.dynamic, 640.0
    want = np.array([1j * us, us, 0, -ud, 1j * ud, 0]) * w**2
    np.testing.assert_array_equal(order_phasors(dist, 1.0, w), want)
    # the time-domain loads at the default carry the same table: their DFT over a turn
    phi = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    dft = 2j * np.mean(wheel_loads(dist, phi, w, 0.0) * np.exp(-1j * phi)[:, None], axis=0)
    np.testing.assert_allclose(dft, want, atol=1e-9 * np.abs(want).max())
    # wheel k at phase p_k: its phasors are the table turned by e^{i p_k}
    phases = np.array([0.0, 1.3])
    np.testing.assert_allclose(load_phasors(dist, 1.0, w, phases),
                               np.concatenate([want * np.exp(1j * p) for p in phases]),
                               atol=1e-12 * np.abs(want).max())
    scenario = validate(load_raw(SCENARIOS / "cube_rigid_runup.yaml"))
    np.testing.assert_array_equal(dynamic_phases(scenario), np.zeros(6))


def dft_phasors(dist, order: int, w: float, angle: float, delta: float) -> np.ndarray:
    """(6,) L of loads(phi) = Im(L e^{i h phi}) from wheel_loads sampled over a turn
    (plain DFT: L = 2 i mean(y e^{-i h phi}); integer orders only), the wheel at
    ``angle`` + phi."""
    phi = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    y = wheel_loads(dist, angle + phi, w, 0.0, dynamic_phase=delta)
    return 2j * np.mean(y * np.exp(-1j * order * phi)[:, None], axis=0)


def test_split_equals_load_phasors_and_the_sampled_loads():
    """L_w(delta_w) = F_w + e^{i delta_w} D_w: equal to load_phasors at random deltas and to
    a DFT of the time-domain loads; F does not depend on delta; D is the dynamic imbalance
    alone (an order-1 harmonic table with a radial torque shares its channels)."""
    table = [{"harmonic": 1.0, "radial_force": 2e-8, "radial_torque": 5e-9},
             {"harmonic": 2.0, "radial_force": 3e-7, "axial_force": 1e-7,
              "radial_torque": 2e-8}]
    dist = disturbance_model(Imbalance(harmonics=table, seed=4))
    rng = np.random.default_rng(8)
    phases, deltas = rng.uniform(0, 2 * np.pi, 3), rng.uniform(-2 * np.pi, 2 * np.pi, 3)
    w = 700.0
    for h in (1, 2):
        split = split_load_phasors(dist, h, w, phases)
        assert split.fixed.shape == split.dynamic.shape == (3, 6)
        combined = split.fixed + np.exp(1j * deltas)[:, None] * split.dynamic
        scale = np.abs(combined).max()
        np.testing.assert_allclose(combined.reshape(-1),
                                   load_phasors(dist, h, w, phases, dynamic_phases=deltas),
                                   rtol=0, atol=EXACT_REL_TOL * scale)
        np.testing.assert_allclose(split.combine(deltas), combined.reshape(-1), rtol=0,
                                   atol=EXACT_REL_TOL * scale)
        for k in range(3):
            np.testing.assert_allclose(combined[k], dft_phasors(dist, h, w, phases[k],
                                                                deltas[k]),
                                       rtol=0, atol=EXACT_REL_TOL * scale)
            # F alone: the loads without the dynamic imbalance (at any delta)
            no_dyn = WheelDisturbance(dist.static, 0.0, dist.harmonics, dist.coefficients,
                                      dist.phases)
            np.testing.assert_allclose(split.fixed[k], dft_phasors(no_dyn, h, w, phases[k],
                                                                   deltas[k]),
                                       rtol=0, atol=EXACT_REL_TOL * scale)
        if h == 2:
            assert not np.any(split.dynamic)
    only_dyn = WheelDisturbance(0.0, dist.dynamic, np.zeros(0), np.zeros((0, 3)),
                                np.zeros((0, 3)))
    D = split_load_phasors(dist, 1, w, phases).dynamic
    for k in range(3):
        np.testing.assert_allclose(D[k], dft_phasors(only_dyn, 1, w, phases[k], 0.0),
                                   rtol=0, atol=EXACT_REL_TOL * np.abs(D).max())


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


@pytest.mark.parametrize("dynamic,delta_deg", [(2.2e-7, 0.0), (0.0, 0.0), (2.2e-7, 115.0),
                                               (2.2e-7, -60.0)])
def test_physical_rotor_mass_properties(dynamic, delta_deg):
    """The compiled rotor: com at U_s / m on its x, tensor about the com with
    J_xz = -U_d cos delta, J_yz = -U_d sin delta (the balanced wheel's mass and
    solid-cylinder inertia as docs/wheel_unit.md gives them)."""
    scenario = validate(load_raw(SCENARIOS / "isolator_rigid.yaml"))
    wheel = scenario.model.flywheel
    geo = documented_unit(scenario.model.isolator, wheel)
    root = ET.fromstring(generate(scenario).xml)
    delta = np.radians(delta_deg)
    rotor.set_rotor_imbalance(root, 1.5e-6, dynamic, dynamic_phase=delta)
    m = mujoco.MjModel.from_xml_string(ET.tostring(root, encoding="unicode"))
    b = m.body(rotor.WHEEL).id
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, m.body_iquat[b])
    R = R.reshape(3, 3)
    J = R @ np.diag(m.body_inertia[b]) @ R.T
    want = np.diag([geo.wheel_transverse, geo.wheel_transverse, geo.wheel_polar])
    want[0, 2] = want[2, 0] = -dynamic * np.cos(delta)
    want[1, 2] = want[2, 1] = -dynamic * np.sin(delta)
    assert m.body_mass[b] == pytest.approx(wheel.mass, rel=EXACT_REL_TOL)
    np.testing.assert_allclose(m.body_ipos[b], [1.5e-6 / wheel.mass, 0, 0], rtol=EXACT_REL_TOL)
    np.testing.assert_allclose(J, want, rtol=0, atol=1e-9 * dynamic + 1e-16)


def rigid_scenario(method: str, *, control: str = "prescribed", flywheel: dict | None = None,
                   harmonics=None, dynamic_phase_deg: float = 0.0):
    """The isolator_runup scenario on three speed plateaus (1000, 4500, 8000 rpm)."""
    raw = copy.deepcopy(load_raw(SCENARIOS / "isolator_runup.yaml"))
    raw["analysis"]["run_up"] = {
        "profile": {"kind": "stepped", "start_rpm": 1000.0, "stop_rpm": 8000.0,
                    "duration_s": 0.6, "steps": 3, "control": control},
        "orders": [1.0] if harmonics is None else [1.0, 2.0]}
    raw["analysis"]["settle"] = {"initial_state": "rest", "cycles": 0.0, "min_time_s": 0.02}
    raw["excitation"]["imbalance"]["method"] = method
    raw["excitation"]["imbalance"]["dynamic_phase_deg"] = dynamic_phase_deg
    if harmonics is not None:
        raw["excitation"]["imbalance"]["harmonics"] = harmonics
    if flywheel:
        raw["model"]["flywheel"] = {**raw["model"]["flywheel"], **flywheel}
    return validate(raw)


TILTED = {"mount_angle_deg": 45.0, "mount_axis": "z", "mass": 5.0, "radius": 0.09}


@pytest.mark.parametrize("method", ["applied", "physical"])
@pytest.mark.parametrize("control,flywheel,delta_deg",
                         [("prescribed", None, 0.0), ("torque", TILTED, 120.0)],
                         ids=["upright-prescribed", "tilted-torque-delta120"])
def test_rigid_mount_loads_are_imbalance_times_speed_squared(method, control, flywheel,
                                                            delta_deg):
    """At 1000, 4500 and 8000 rpm the mount carries a force U_s Omega^2 and a torque
    U_d Omega^2 turning with the wheel (order 1), in phase with the rotor's offset mass (the
    torque turned by the dynamic imbalance's delta)."""
    scenario = rigid_scenario(method, control=control, flywheel=flywheel,
                              dynamic_phase_deg=delta_deg)
    result = run_runup(scenario, mount="rigid")
    frame = documented_frame(scenario)
    imb = scenario.excitation.imbalance
    track = result.track
    np.testing.assert_allclose(track.rpm, [1000, 4500, 8000], rtol=1e-6)
    for k, w in enumerate(track.speed):
        A = track.amplitude[k, 0]
        force, torque = frame.T @ A[:3], frame.T @ A[3:]  # mount-frame components
        # F = U_s W^2 (cos phi, sin phi), T = U_d W^2 (-sin, cos)(phi + delta): Im(X e^{i phi}).
        want_f = imb.static * w**2 * np.array([1j, 1.0])
        want_t = imb.dynamic * w**2 * np.array([-1.0, 1j]) * np.exp(1j * np.radians(delta_deg))
        np.testing.assert_allclose(np.abs(force[:2]), np.abs(want_f),
                                   rtol=RIGID_AMPLITUDE_REL_TOL)
        np.testing.assert_allclose(np.abs(torque[:2]), np.abs(want_t),
                                   rtol=RIGID_AMPLITUDE_REL_TOL)
        phase = np.degrees(np.angle(np.concatenate([force[:2] / want_f, torque[:2] / want_t])))
        assert np.max(np.abs(phase)) < RIGID_PHASE_TOL_DEG, phase
        assert abs(force[2]) < 1e-6 * abs(want_f[0])  # no axial force from imbalance


@pytest.mark.parametrize("delta_deg", [0.0, -100.0])
def test_applied_and_physical_agree_through_speed_changes(delta_deg):
    rec = {m: run_runup(rigid_scenario(m, dynamic_phase_deg=delta_deg), mount="rigid").record
           for m in ("applied", "physical")}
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
