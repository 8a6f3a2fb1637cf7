"""The cube's speed-map reference (satsim.theory.cube_speed_map and the spinning wheels,
imbalance loads and payload of satsim.theory.cube_fe) against hand models."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from satsim.scenario.schema import Laminate
from satsim.theory import cube_fe as C
from satsim.theory import cube_speed_map as S
from satsim.theory import laminate_clt as clt
from satsim.theory import shell_fe as fe
from satsim.theory import spinning_hexapod as sh
from satsim.theory.hexapod import rigid_mass_matrix
from satsim.theory.wheel_unit import documented_mount_frame, documented_unit, spin_axis
from satsim.theory.wheel_unit_fe import Flywheel

#: A box of 1e6 kg plates (26000 times the sandwich's mass per area) whose bending and membrane
#: stiffness are 1e10 and 1e8 times the sandwich's: a free rigid body ~4e5 times the unit's
#: (or payload's) mass with its plate modes above 15 kHz, so what stands on it stands on rigid
#: ground to ~1e-5 (the payload's modes: 4e-6 measured), while the largest stiffness entries
#: (~1e16) leave the mounts' 1e6 N/m above round-off (membrane x 1e11: 3e-4 scatter).
HEAVY = 1e6
BENDING_SCALE = 1e10
MEMBRANE_SCALE = 1e8
RIGID_GROUND_RTOL = 1e-5
#: Reduced (modes to 3x the top speed + load, damping and gyroscopic residuals) against the
#: direct solve, relative to each quantity's largest value over the speeds: measured 1.3e-3
#: (top plate centre, 6 cells, with shear; modes to 5x: 1.7e-4), the reference being held to
#: ~1e-2 of satsim.
REDUCED_RTOL = 3e-3
SIZE = 1.145


def stiff_box(wheels=(), payload=None, cells=4) -> C.CubeSpec:
    es = clt.equivalent_shell(Laminate())
    shell = fe.Shell(bending=BENDING_SCALE * es.bending, poisson=es.poisson,
                     membrane=MEMBRANE_SCALE * es.membrane, mass_per_area=HEAVY)
    return C.CubeSpec(size=SIZE, plate_mass=HEAVY * SIZE**2, shell=shell, cells=cells,
                      damping_ratio=0.0, wheels=tuple(wheels), payload=payload)


TILTED = Flywheel(mount_angle_deg=35.0, mount_axis="z")


def spinning_platform(iso, wheel):
    """docs/wheel_unit.md's geometry (theory/wheel_unit.py) as the analytic spinning platform."""
    geo = documented_unit(iso, wheel)
    return geo, sh.SpinningPlatform(geo.base, geo.platform, iso.leg_stiffness, iso.leg_damping,
                                    iso.platform_mass, geo.platform_com, geo.platform_inertia,
                                    wheel.mass, geo.wheel_center, geo.spin_axis,
                                    geo.wheel_polar, geo.wheel_transverse)


@pytest.mark.parametrize("rpm", [1500.0, 4200.0, 7900.0])
def test_spinning_unit_on_rigid_ground_matches_the_spinning_platform(rpm):
    """Gyroscopic matrix and imbalance loads of the FE cube against theory/spinning_hexapod
    (platform + free rotor, G = -I_p Omega [a x]), a tilted wheel at three speeds."""
    spec = stiff_box([C.WheelUnit(position=(0.5, 0.5), flywheel=TILTED)])
    system = C.build_system(spec)
    loads = C.imbalance_loads(spec, system)[0]
    w = rpm * S.RAD_S_PER_RPM
    G = system.gyroscopic[0]
    a = (system.stiffness - w**2 * system.mass + 1j * w * (system.damping + w * G)).toarray()
    body = system.first_unit_dof
    geo, plat = spinning_platform(spec.isolator, TILTED)
    e1, e2, _ = documented_mount_frame(spin_axis(TILTED)).T
    for load, force, torque in ((loads[0], e1 - 1j * e2, np.zeros(3)),
                                (loads[1], np.zeros(3), e2 + 1j * e1)):
        x = np.linalg.solve(a, load)[body:body + 6]
        X, _ = sh.forced_response(plat, w, w / (2 * np.pi), geo.wheel_center, force, torque)
        theta = X[3:6]
        u = X[:3] + np.cross(theta, geo.wheel_center - plat.origin)
        want = np.concatenate([u, theta])
        np.testing.assert_allclose(x, want, rtol=0, atol=RIGID_GROUND_RTOL * np.abs(want).max())


def test_the_wrong_spin_sense_fails_the_check_above():
    """The same comparison with G flipped (the rotor spinning the other way) misses the
    spinning platform by far more than the tolerance: the check can fail."""
    spec = stiff_box([C.WheelUnit(position=(0.5, 0.5), flywheel=TILTED)])
    system = C.build_system(spec)
    load = C.imbalance_loads(spec, system)[0, 0]
    w = 4200 * S.RAD_S_PER_RPM
    a = system.stiffness - w**2 * system.mass + 1j * w * (system.damping - w * system.gyroscopic[0])
    x = np.linalg.solve(a.toarray(), load)[system.first_unit_dof:system.first_unit_dof + 6]
    geo, plat = spinning_platform(spec.isolator, TILTED)
    e1, e2, _ = documented_mount_frame(spin_axis(TILTED)).T
    X, _ = sh.forced_response(plat, w, w / (2 * np.pi), geo.wheel_center, e1 - 1j * e2,
                              np.zeros(3))
    want = np.concatenate([X[:3] + np.cross(X[3:6], geo.wheel_center - plat.origin), X[3:6]])
    assert np.abs(x - want).max() > 100 * RIGID_GROUND_RTOL * np.abs(want).max()


def test_payload_on_rigid_ground_has_the_rigid_body_on_springs_modes():
    """The payload's six mount modes on the stiff box against a 6 x 6 hand model (spring
    mounts at the nominal points, x, y, z each)."""
    pl = C.PayloadUnit(mass=20.0, inertia=(0.4, 0.3, 0.5), position=(0.4, 0.55), height=0.25,
                       mount_count=4, mount_radius=0.15, mount_stiffness=1.3e6)
    system = C.build_system(stiff_box(payload=pl))
    # dense generalised eigenproblem (deterministic; the massless rotations give infinite
    # eigenvalues): the box's rigid modes sit near 0 Hz, its plates' above 100 kHz
    lam = scipy.linalg.eigvals(system.stiffness.toarray(), system.mass.toarray())
    lam = lam[np.isfinite(lam)].real
    f = np.sqrt(np.abs(lam)) / (2 * np.pi)
    got = f[(f > 1.0) & (f < 1e4)]
    assert len(got) == 6, np.sort(f)[:20]
    c = pl.centre(SIZE)
    M = rigid_mass_matrix(pl.mass, c, np.diag(pl.inertia), c)
    K = np.zeros((6, 6))
    for p in pl.mount_points(SIZE):
        for axis in np.eye(3):
            row = np.concatenate([axis, np.cross(p - c, axis)])
            K += pl.mount_stiffness * np.outer(row, row)
    want = np.sqrt(np.sort(np.linalg.eigvals(np.linalg.solve(M, K)).real)) / (2 * np.pi)
    np.testing.assert_allclose(np.sort(got), want, rtol=RIGID_GROUND_RTOL)


def test_reduced_matches_direct_and_worst_any_phase_is_the_closed_form():
    es = clt.equivalent_shell(Laminate())
    shell = fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                     mass_per_area=50.0 / SIZE**2, shear=clt.transverse_shear(Laminate()))
    pl = C.PayloadUnit(mass=20.0, inertia=(0.4, 0.3, 0.5), position=(0.5, 0.5), height=0.25,
                       mount_count=3, mount_radius=0.15, mount_stiffness=1.3e6,
                       mount_damping=80.0)
    wheels = [C.WheelUnit((0.3, 0.3)), C.WheelUnit((0.7, 0.4), TILTED)]
    spec = C.CubeSpec(size=SIZE, plate_mass=50.0, shell=shell, cells=6, bottom_joint="elastic",
                      wheels=tuple(wheels), payload=pl)
    rpm = np.linspace(1000.0, 8000.0, 15)
    system = C.build_system(spec)
    red = S.SpinningCube(spec, rpm.max(), 1.5e-6, 2.2e-7, system=system).responses(rpm)
    direct = S.SpinningCube(spec, rpm.max(), 1.5e-6, 2.2e-7, method="direct",
                            system=system).responses(rpm)
    assert set(red.static) == set(S.QUANTITIES)
    for q in S.QUANTITIES:
        for part in ("static", "dynamic"):
            r, d = getattr(red, part)[q], getattr(direct, part)[q]
            np.testing.assert_allclose(r, d, rtol=0, atol=REDUCED_RTOL * np.abs(d).max())
        F, D = direct.static[q], direct.dynamic[q]
        inner = np.sum(np.conj(F) * D, axis=-1)
        closed = np.sqrt(np.sum(abs(F) ** 2 + abs(D) ** 2, axis=-1) + 2 * abs(inner)).sum(axis=1)
        np.testing.assert_allclose(direct.worst_any_phase(q), closed, rtol=1e-6)


def test_imbalance_loads_follow_satsims_documented_phasors():
    """The reference's load phasors are docs/runup.md's (satsim.excitation.imbalance's
    order_phasors, Im convention in the mount frame e1, e2, a): Re phasor = -i R L, so the
    coherent sums over wheel angles and relative phases compare like with like."""
    from conftest import SCENARIOS

    from satsim.excitation.imbalance import disturbance_model, order_phasors
    from satsim.scenario import load_scenario

    imb = load_scenario(SCENARIOS / "cube_elastic_speedmap.yaml").excitation.imbalance
    dist = disturbance_model(imb)
    spec = stiff_box([C.WheelUnit(position=(0.5, 0.5), flywheel=TILTED)])
    system = C.build_system(spec)
    loads = C.imbalance_loads(spec, system)[0]
    body = slice(system.first_unit_dof, system.first_unit_dof + 6)
    R = documented_mount_frame(spin_axis(TILTED))
    for delta in (0.0, 1.3):
        L = order_phasors(dist, 1.0, 1.0, dynamic_phase=delta)
        want = np.concatenate([-1j * R @ L[:3], -1j * R @ L[3:]])
        got = imb.static * loads[0, body] + np.exp(1j * delta) * imb.dynamic * loads[1, body]
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
