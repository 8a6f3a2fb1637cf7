"""Flywheel on the 6-leg isolator: MuJoCo vs the analytic rigid body on axial legs."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from conftest import SCENARIOS

from satsim.analysis.frf import TRUST_THRESHOLD_DB, to_db
from satsim.modelgen import generate
from satsim.modelgen.isolator import isolator_geometry
from satsim.modelgen.types import GroundReactionTerm, OutputSpec
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.simulation.plant import compile_plant
from satsim.theory import hexapod as hx
from satsim.theory.wheel_unit import documented_unit

#: Issue acceptance: MuJoCo's six modes vs the analytic 6-DOF eigenproblem.
MODES_REL_TOL = 0.005
#: Low-frequency transmissibility must be 0 dB (statics: all force goes to the ground).
LOW_FREQ_TOL_DB = 0.1
#: Time domain vs the linearised FRF of the same model.
DWELL_VS_LINEAR_TOL_DB = 0.5


def analytic_modes(model) -> np.ndarray:
    """Six frequencies of platform + wheel on the legs, from the scenario numbers alone.

    The wheel sits on a frictionless hinge: its polar inertia does not follow rotations about
    its spin axis (the hinge DOF's momentum stays zero), so it is left out of the body.
    """
    iso, w = model.isolator, model.flywheel
    geo = documented_unit(iso, w)  # docs/wheel_unit.md, not the generator's geometry
    a = geo.spin_axis
    wheel_inertia = geo.wheel_transverse * (np.eye(3) - np.outer(a, a))
    mass, com, inertia = hx.combine_bodies([
        (iso.platform_mass, geo.platform_com, geo.platform_inertia),
        (w.mass, geo.wheel_center, wheel_inertia)])
    M = hx.rigid_mass_matrix(mass, com, inertia, com)
    K = hx.leg_matrix(geo.base, geo.platform, com, iso.leg_stiffness)
    return hx.natural_frequencies(M, K)


GEOMETRIES = [
    {},  # the shipped geometry
    {"isolator": {"base_radius": 0.2, "platform_radius": 0.07, "height": 0.12,
                  "base_pair_angle_deg": 35.0, "platform_pair_angle_deg": 10.0,
                  "leg_stiffness": 2.0e5, "platform_mass": 0.7},
     "flywheel": {"mass": 5.0, "radius": 0.09, "thickness": 0.04, "mount_angle_deg": 45.0,
                  "mount_axis": "z"}},
    {"flywheel": {"mount_angle_deg": 90.0, "mount_axis": "x", "mass": 12.0}},
]


def iso_scenario(changes: dict):
    raw = load_raw(SCENARIOS / "isolator_rigid.yaml")
    for section, values in changes.items():
        raw["model"][section] = {**raw["model"][section], **values}
    return validate(raw)


@pytest.mark.parametrize("changes", GEOMETRIES, ids=["paper", "other", "tilted90"])
def test_modes_match_analytic_rigid_body(changes):
    scenario = iso_scenario(changes)
    _, _, lin = build(scenario)
    f = linear.modes(lin).frequencies_hz
    assert f[0] < 1e-3  # the free wheel spin
    np.testing.assert_allclose(f[1:], analytic_modes(scenario.model), rtol=MODES_REL_TOL)


@pytest.mark.parametrize("changes", GEOMETRIES, ids=["paper", "other", "tilted90"])
def test_generator_builds_the_documented_geometry(changes):
    model = iso_scenario(changes).model
    got = isolator_geometry(model.isolator, model.flywheel)
    want = documented_unit(model.isolator, model.flywheel)
    for field in ("base", "platform", "platform_com", "wheel_center", "spin_axis"):
        np.testing.assert_allclose(getattr(got, field), getattr(want, field), atol=1e-12,
                                   err_msg=field)


def test_default_unit_numbers_by_hand():
    """docs/wheel_unit.md's default numbers, worked by hand: wheel centre 0.08 + 0.012 + 0.01 +
    0.03 upright, + 0.12 sin 45 + 0.03 cos 45 tilted, + 0.12 at 90 deg; legs 0.13224 m."""
    for angle, axis, y in ((0.0, "x", 0.132), (45.0, "x", 0.208066), (90.0, "x", 0.222),
                           (-45.0, "z", 0.208066)):
        scenario = iso_scenario({"flywheel": {"mount_angle_deg": angle, "mount_axis": axis}})
        geo = isolator_geometry(scenario.model.isolator, scenario.model.flywheel)
        assert geo.wheel_center == pytest.approx([0.0, y, 0.0], abs=1e-6)
    geo = isolator_geometry(iso_scenario({}).model.isolator, iso_scenario({}).model.flywheel)
    assert geo.base[0] == pytest.approx([0.157569, 0.0, -0.027784], abs=1e-6)  # 0.16 at -10 deg
    assert geo.platform[0] == pytest.approx([0.064279, 0.08, -0.076604], abs=1e-6)  # 0.1, -50
    assert np.linalg.norm(geo.platform - geo.base, axis=1) == pytest.approx([0.13224] * 6,
                                                                             abs=1e-5)


def test_paper_geometry_fundamental_near_14_hz():
    f = analytic_modes(iso_scenario({}).model)
    assert 13.0 < f[0] < 15.0  # the paper: "about 14 Hz"


def test_leg_stiffness_matrix_is_mujocos():
    """The analytic sum k n n^T (with moment arms) equals MuJoCo's linearised stiffness."""
    scenario = iso_scenario({})
    _, _, lin = build(scenario)
    iso = scenario.model.isolator
    geo = documented_unit(iso, scenario.model.flywheel)
    # MuJoCo's free joint: translation of the body origin (platform com) in world axes and
    # rotation in the body frame (world-aligned here).
    K_theory = hx.leg_matrix(geo.base, geo.platform, geo.platform_com, iso.leg_stiffness)
    np.testing.assert_allclose(lin.K[:6, :6], K_theory, rtol=1e-6, atol=1e-6 * K_theory.max())


def test_leg_forces_equal_momentum_balance():
    """Two routes to the force into the ground agree: the legs' spring-dashpot forces and
    Newton's law for everything that moves (drive - dP/dt)."""
    scenario = iso_scenario({})
    gen = generate(scenario)
    extra = tuple(OutputSpec(f"newton_{a}", "N/N", (GroundReactionTerm(c),))
                  for c, a in enumerate("xyz"))
    plant = compile_plant(dataclasses.replace(gen, outputs=gen.outputs + extra))
    lin = linear.linearize(plant)
    freqs = np.geomspace(1, 200, 50)
    for j, axis in enumerate("xyz"):
        H = linear.frf(lin, freqs, plant.input_index(f"drive_{axis}"))
        for a in "xyz":
            legs = H[:, plant.output_index(f"leg_force_{a}")]
            newton = H[:, plant.output_index(f"newton_{a}")]
            np.testing.assert_allclose(legs, newton, rtol=1e-5, atol=1e-7)


def test_transmissibility_time_domain():
    raw = load_raw(SCENARIOS / "isolator_rigid.yaml")
    freqs = np.geomspace(1.0, 200.0, 16)
    raw["analysis"]["frequencies_hz"] = freqs.tolist()
    result = run_case(validate(raw))
    for axis in "xyz":
        o = result.frf.output(f"transmissibility_{axis}")
        assert abs(o.db[0]) < LOW_FREQ_TOL_DB
        # No anti-resonance in these curves (single-stage isolator): compare everywhere.
        err = np.abs(o.db - to_db(o.linear))
        assert np.max(err) < DWELL_VS_LINEAR_TOL_DB, (axis, err)
        assert np.max(o.transient_db) < TRUST_THRESHOLD_DB  # every line trusted
