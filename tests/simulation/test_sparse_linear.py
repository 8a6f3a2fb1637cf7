"""Sparse frequency domain (issue 8): coloured finite differences and the Krylov projection.

References: MuJoCo's own per-DOF finite differences (mjd_inverseFD) for the linearisation, and
one sparse factorisation per frequency for the projected FRF.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import scipy.sparse
from conftest import SCENARIOS

from satsim.modelgen import generate
from satsim.scenario import load_raw, validate
from satsim.simulation import krylov, linear, sparsity
from satsim.simulation.plant import compile_plant

#: Coloured and per-DOF centred differences evaluate the same functions at points that differ
#: by round-off only: they agree to a few ulp of the largest entry.
COLOURED_RTOL = 1e-12
#: Projected FRF against direct solves: the projection accepts a frequency at a relative
#: residual of krylov.RTOL = 1e-6, and the states' error is of that order or below (at the
#: former 1e-4: 1.5e-5 on the 5-cell elastic cube, 4e-7 on the 12-cell cube; at 1e-6: 3e-7
#: on the 12-cell cube). Held to the solver's own tolerance.
PROJECTION_RTOL = krylov.RTOL

CASES = {
    "cube_elastic_5": ("cube_elastic", ["model.cube.cells=5"]),
    "cube_rigid_4": ("cube_rigid", ["model.cube.cells=4"]),
    "plate_elastic_7x8": ("plate_elastic", ["model.plate.mesh=[7,8]"]),
    "plate_rigid_7x8": ("plate_rigid", ["model.plate.mesh=[7,8]"]),  # isolator; subtree sensor
}


def plant_of(name: str, overrides: list[str]):
    scenario = validate(load_raw(SCENARIOS / f"{name}.yaml", overrides))
    return compile_plant(generate(scenario))


@pytest.mark.parametrize("case", sorted(CASES))
def test_coloured_equals_per_dof(case):
    plant = plant_of(*CASES[case])
    fast = linear.linearize(plant)
    ref = linear.linearize(plant, coloured=False)
    assert fast.method.startswith("coloured"), fast.method
    n_colours = int(fast.method.split("(")[1].split()[0])
    assert n_colours < plant.model.nv / 2  # the point of it
    for field in ("K", "C", "Sq", "Sv", "Sa", "B"):
        a, b = getattr(fast, field), getattr(ref, field)
        scale = max(np.abs(b).max(), 1e-300)
        assert np.abs(a - b).max() <= COLOURED_RTOL * scale, field


def test_colouring_is_valid():
    """No row of the pattern holds two columns of one colour."""
    plant = plant_of("cube_elastic", ["model.cube.cells=5"])
    pat = sparsity.inverse_dynamics_pattern(plant.model)
    P = scipy.sparse.vstack([pat.force, pat.sensor]).tocsr()
    colour = sparsity.colour_columns(P)
    for i in range(P.shape[0]):
        cols = P.indices[P.indptr[i]:P.indptr[i + 1]]
        assert len(set(colour[cols])) == len(cols)


def test_unknown_parts_fall_back_to_per_dof():
    """A model with contacts on has no pattern: linearize differences every DOF and says so."""
    plant = plant_of("plate_elastic", ["model.plate.mesh=[7,8]"])
    m = plant.model
    m.opt.disableflags &= ~int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    assert sparsity.inverse_dynamics_pattern(m) is None
    assert linear.linearize(plant).method.startswith("finite differences per DOF")


@pytest.mark.parametrize("case", ["cube_elastic_5", "plate_elastic_7x8"])
def test_projection_equals_direct_solves(case):
    plant = plant_of(*CASES[case])
    lin = linear.linearize(plant)
    freqs = np.arange(1.0, 201.0, 2.0)
    K, M, C = lin.sparse
    proj = krylov.project(K, M, C, lin.B, freqs)
    assert proj is not None
    assert len(proj.shifts_hz) < len(freqs) / 5
    direct = np.stack([linear.solve_dynamic(lin, f, lin.B.astype(complex)) for f in freqs])
    err = np.linalg.norm(proj.states - direct, axis=(1, 2)) / np.linalg.norm(direct, axis=(1, 2))
    assert err.max() < PROJECTION_RTOL
    # frf_all takes the projection for these sizes and gives the same outputs.
    h = linear.frf_all(lin, freqs)
    w = 2 * np.pi * freqs
    s = (np.einsum("sn,fni->fsi", lin.Sq, direct)
         + 1j * w[:, None, None] * np.einsum("sn,fni->fsi", lin.Sv, direct)
         - (w**2)[:, None, None] * np.einsum("sn,fni->fsi", lin.Sa, direct))
    ref = np.einsum("os,fsi->foi", lin.W0, s) + 1j * w[:, None, None] * np.einsum(
        "os,fsi->foi", lin.W1, s) + lin.Wu[None]
    assert np.abs(h - ref).max() <= PROJECTION_RTOL * np.abs(ref).max()


#: Per-line output error relative to the line itself (not the channel's peak) at the
#: projection tolerance calibrate uses (calibrate.model.krylov.RTOL = 1e-6): measured 8e-6 on
#: the 12-cell cube's 200 lines (4e-2 at krylov.RTOL = 1e-4, at lines 60-70 dB below the peak).
LINE_RTOL = 1e-4


def _outputs(lin, states, freqs):
    return linear.outputs_of(lin, states, freqs)


def test_projection_from_a_nearby_basis():
    """A system 1 % stiffer at its boundary, projected from the first one's basis: as exact
    as a fresh projection (its own residual check), with fewer factorisations; from its own
    basis fewer still. Both against direct solves, line by line."""
    name, sets = CASES["cube_elastic_5"]
    a = linear.linearize(plant_of(name, sets))
    b = linear.linearize(plant_of(name, [*sets, "model.cube.elastic.normal_stiffness=343400"]))
    freqs = np.arange(1.0, 201.0, 2.0)
    fresh = krylov.project(*a.sparse, a.B, freqs, rtol=krylov.RTOL)
    near = krylov.project(*b.sparse, b.B, freqs, rtol=krylov.RTOL, basis=fresh.basis)
    own = krylov.project(*b.sparse, b.B, freqs, rtol=krylov.RTOL, basis=near.basis)
    alone = krylov.project(*b.sparse, b.B, freqs, rtol=krylov.RTOL)
    assert len(near.shifts_hz) < len(alone.shifts_hz)
    # From its own basis: factorisations only where that basis held a line as a shift, its
    # residual at round-off (2e-6 at 1 Hz) above the tolerance.
    assert set(own.shifts_hz) <= set(freqs[near.residual > krylov.RTOL])
    assert len(own.shifts_hz) < len(near.shifts_hz)
    direct = np.stack([linear.solve_dynamic(b, f, b.B.astype(complex)) for f in freqs])
    ref = _outputs(b, direct, freqs)
    for proj in (near, own):
        assert proj.residual[~np.isin(freqs, proj.shifts_hz)].max() <= krylov.RTOL
        h = _outputs(b, proj.states, freqs)
        assert np.max(np.abs(h - ref) / np.abs(ref)) < LINE_RTOL


def test_sparse_linearisation_is_the_dense_one():
    """linearize(dense=False) leaves M, K, C sparse on a mesh: the same matrices, the same
    frequency response."""
    plant = plant_of(*CASES["cube_elastic_5"])
    full, lean = linear.linearize(plant), linear.linearize(plant, dense=False)
    assert scipy.sparse.issparse(lean.K) and not scipy.sparse.issparse(full.K)
    for field in ("M", "K", "C"):
        np.testing.assert_array_equal(getattr(lean, field).toarray(), getattr(full, field))
    freqs = np.arange(1.0, 201.0, 5.0)
    np.testing.assert_array_equal(linear.frf_all(lean, freqs), linear.frf_all(full, freqs))


#: About wheels spinning at 800 rad/s the velocity terms are no longer quadratic-free: the
#: coloured perturbations (several DOFs at once) and the per-DOF ones differ by the centred
#: difference's third-order term, ~(eps * 800 rad/s)^2 relative (2e-11 measured, 8-cell cube).
SPINNING_RTOL = 1e-9


def spinning_plant(name: str, overrides: list[str]):
    from satsim.modelgen import runup_model

    scenario = validate(load_raw(SCENARIOS / f"{name}.yaml", overrides))
    return compile_plant(runup_model(scenario).generated)


def test_coloured_equals_per_dof_spinning():
    """About six spinning balanced wheels (the run-up's and speed map's linearisation; the
    cube's momentum sensor is exact there): coloured, and equal to MuJoCo's per-DOF."""
    from satsim.simulation import spinning

    plant = spinning_plant("cube_rigid_runup", ["model.cube.cells=4"])
    fast = spinning.linearize_spinning(plant, 800.0)
    ref = spinning.linearize_spinning(plant, 800.0, coloured=False)
    assert fast.method.startswith("coloured"), fast.method
    assert ref.method.startswith("finite differences per DOF")
    for field in ("K", "C", "Sq", "Sv", "Sa", "B"):
        a, b = getattr(fast, field), getattr(ref, field)
        scale = max(np.abs(b).max(), 1e-300)
        assert np.abs(a - b).max() <= SPINNING_RTOL * scale, field


def test_spinning_unbalanced_falls_back_to_per_dof():
    """A physically unbalanced rotor moves the centre of mass as it spins: the momentum
    sensor's rows at zero velocity are wrong there, and the directional check must say so."""
    from satsim.simulation import spinning

    plant = spinning_plant("cube_rigid_runup",
                           ["model.cube.cells=4", "excitation.imbalance.method=physical",
                            "excitation.imbalance.static=1e-3"])
    lin = spinning.linearize_spinning(plant, 800.0)
    assert lin.method.startswith("finite differences per DOF"), lin.method
