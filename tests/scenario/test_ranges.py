"""Plausible ranges of the dimensional fields (issue 31, satsim.scenario.ranges): every
dimensional number of the schema has one, the shipped scenarios sit inside them, a value
outside is refused naming the field, value and range unless ``allow_implausible`` is set, and
the likely-cause hint of a numerical failure names the outlying field."""

from __future__ import annotations

import types
import typing

import pydantic
import pytest
from conftest import SCENARIOS

from satsim.errors import ScenarioError
from satsim.scenario import load_raw, validate
from satsim.scenario.ranges import RANGES, Plausible, likely_cause, ranged_values
from satsim.scenario.schema import Scenario

#: Float fields that are not dimensional magnitudes (their own bounds in the schema): ratios,
#: fractions (positions on a plate), angles, scale factors, counts of periods (bounded), the
#: time step (bounded by the stability check).
DIMENSIONLESS = {"nu12", "base_pair_angle_deg", "platform_pair_angle_deg", "mount_angle_deg",
                 "rotary_inertia_scale", "position", "face_layup_deg", "timestep_s",
                 "phases_deg", "dynamic_phase_deg", "values", "periods"}


def _float_fields(model: type[pydantic.BaseModel], seen: set) -> list[tuple[str, object]]:
    """(field name, annotation) of every float-valued field reachable from ``model``."""
    out = []

    def leaves(t):
        origin = typing.get_origin(t)
        if origin in (typing.Union, types.UnionType, list, tuple, dict, typing.Annotated):
            for a in typing.get_args(t):
                yield from leaves(a)
        else:
            yield t

    for name, info in model.model_fields.items():
        for t in leaves(info.annotation):
            if isinstance(t, type) and issubclass(t, pydantic.BaseModel):
                if t not in seen:
                    seen.add(t)
                    out += _float_fields(t, seen)
            elif t is float:
                out.append((name, info))
    return out


def test_every_dimensional_float_field_has_a_plausible_range():
    missing = set()
    for name, info in _float_fields(Scenario, set()):
        has = any(isinstance(m, Plausible) for m in info.metadata) or "Plausible(" in repr(
            info.annotation)
        if not has and name not in DIMENSIONLESS:
            missing.add(name)
    assert not missing, f"float fields with no plausible range: {sorted(missing)}"


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.yaml")), ids=lambda p: p.stem)
def test_shipped_scenarios_sit_inside_every_range(path):
    sc = validate(load_raw(path))
    assert not sc.allow_implausible
    for where, value, p in ranged_values(sc):
        assert p.contains(value), (where, value)


# (override path, value just outside, value inside, range kind) on a lumped chain / cube.
EDGES = [
    ("lumped_2stage.yaml", "model.chain.1.mass", 2e6, 5e5, "mass"),
    ("lumped_2stage.yaml", "model.chain.1.mass", 5e-7, 2e-6, "mass"),
    ("lumped_2stage.yaml", "model.chain.0.stiffness", 2e12, 5e11, "stiffness"),
    ("lumped_2stage.yaml", "model.chain.0.damping", 2e8, 0.0, "damping"),
    ("cube_elastic.yaml", "model.cube.size", 200.0, 50.0, "length"),
    ("cube_elastic.yaml", "model.cube.damping.ratio", 1.0, 0.5, "damping_ratio"),
    ("cube_elastic.yaml", "model.cube.laminate.ply.e1", 3e12, 1e12, "modulus"),
    ("cube_elastic.yaml", "analysis.force_amplitude_n", 2e6, 1e5, "force"),
]


@pytest.mark.parametrize("name, key, outside, inside, kind", EDGES,
                         ids=[f"{k}={o:g}" for _, k, o, _, _ in EDGES])
def test_outside_refused_naming_field_value_and_range_unless_allowed(name, key, outside,
                                                                     inside, kind):
    p = RANGES[kind]
    validate(load_raw(SCENARIOS / name, [f"{key}={inside!r}"]))
    with pytest.raises(ScenarioError) as err:
        validate(load_raw(SCENARIOS / name, [f"{key}={outside!r}"]))
    text = str(err.value)
    shown = key.replace(".0.", "[0].").replace(".1.", "[1].")
    assert text.startswith(f"{shown}: {p.show(outside)} is outside the plausible range"), text
    assert f"allowed: {p.show(p.low)} to {p.show(p.high)}" in text and "allow_implausible" in text
    sc = validate(load_raw(SCENARIOS / name, [f"{key}={outside!r}", "allow_implausible=true"]))
    assert sc.allow_implausible


def test_hard_limits_hold_even_when_implausible_values_are_allowed():
    with pytest.raises(ScenarioError, match=r"model.chain\[1\].mass: -1.0 is out of range"):
        validate(load_raw(SCENARIOS / "lumped_2stage.yaml",
                          ["model.chain.1.mass=-1.0", "allow_implausible=true"]))


def test_likely_cause_names_the_field_orders_away_from_its_kind():
    # lumped_3stage_y: 18.3, 31.7, 8 kg; the plate at 9e5 kg is 4.6 orders above the others'
    # median (12 kg), the only value 4 or more orders from its kind's median.
    sc = validate(load_raw(SCENARIOS / "lumped_3stage_y.yaml", ["model.chain.1.mass=9e5"]))
    hint = likely_cause(sc)
    assert hint is not None and hint.startswith(
        "model.chain[1].mass = 900000 kg is 5 orders of magnitude above the other kg values"), hint
    assert likely_cause(validate(load_raw(SCENARIOS / "lumped_3stage_y.yaml"))) is None
    sc = validate(load_raw(SCENARIOS / "lumped_3stage_y.yaml", ["model.chain.1.mass=1e30",
                                                                "allow_implausible=true"]))
    assert likely_cause(sc).startswith("model.chain[1].mass = 1e+30 kg is outside")
