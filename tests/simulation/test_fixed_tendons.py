"""Exactly linear fixed tendons (satsim.simulation.fixed_tendons), against hand-computed k a a^T.

The whole-model check (coloured linearisation with these tendons taken exactly, against MuJoCo's
per-DOF differences of every element) is tests/simulation/test_sparse_linear.py::test_coloured_equals_per_dof.
"""

from __future__ import annotations

import mujoco
import numpy as np

from satsim.simulation import fixed_tendons, sparsity

#: Three slide joints; tendon "plain" is linear, the others must stay differenced: a dead band,
#: a sensed tendon, a limited one, and one with friction loss.
XML = """
<mujoco>
  <worldbody>
    <body><joint name="a" type="slide" axis="1 0 0"/><geom size=".1" mass="1"/>
      <body><joint name="b" type="slide" axis="0 1 0"/><geom size=".1" mass="1"/>
        <body><joint name="c" type="hinge" axis="0 0 1"/><geom size=".1" mass="1"/></body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="plain" stiffness="300" damping="7">
      <joint joint="a" coef="1.5"/><joint joint="c" coef="-2"/></fixed>
    <fixed name="deadband" stiffness="10" springlength="0 0.1"><joint joint="a" coef="1"/></fixed>
    <fixed name="sensed" stiffness="10"><joint joint="b" coef="1"/></fixed>
    <fixed name="limited" stiffness="10" range="-1 1"><joint joint="b" coef="1"/></fixed>
    <fixed name="friction" stiffness="10" frictionloss="0.1"><joint joint="c" coef="1"/></fixed>
    <fixed name="plain2" stiffness="50"><joint joint="b" coef="3"/></fixed>
  </tendon>
  <sensor><tendonpos tendon="sensed"/></sensor>
</mujoco>
"""


def _model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(XML)


def _name(m, t):
    return mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_TENDON, int(t))


def test_only_plain_linear_tendons_are_taken():
    m = _model()
    lin = fixed_tendons.linear_fixed_tendons(m)
    assert [_name(m, t) for t in lin.ids] == ["plain", "plain2"]


def test_stiffness_and_damping_are_k_a_at():
    m = _model()
    K, C = fixed_tendons.linear_fixed_tendons(m).matrices()
    a, a2 = np.array([1.5, 0.0, -2.0]), np.array([0.0, 3.0, 0.0])
    np.testing.assert_allclose(K.toarray(), 300 * np.outer(a, a) + 50 * np.outer(a2, a2),
                               rtol=1e-15)
    np.testing.assert_allclose(C.toarray(), 7 * np.outer(a, a), rtol=1e-15)


def test_disabled_springs_and_dampers_give_nothing():
    m = _model()
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_SPRING)
    m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
    K, C = fixed_tendons.linear_fixed_tendons(m).matrices()
    assert K.nnz == 0 or not np.any(K.toarray())
    assert C.nnz == 0 or not np.any(C.toarray())


def test_without_removes_their_forces_and_keeps_the_rest():
    """MuJoCo's own passive force: the cut copy loses exactly -K q of the taken tendons."""
    m = _model()
    lin = fixed_tendons.linear_fixed_tendons(m)
    cut = fixed_tendons.without(m, lin)
    q = np.array([0.01, -0.02, 0.03])
    forces = []
    for model in (m, cut):
        d = mujoco.MjData(model)
        d.qpos[:] = q
        mujoco.mj_forward(model, d)
        forces.append(d.qfrc_passive.copy())
    K, _ = lin.matrices()
    np.testing.assert_allclose(forces[0] - forces[1], -K @ q, rtol=1e-12, atol=1e-14)
    # The original is untouched, and the cut copy's remaining wraps are still found.
    assert m.tendon_num[lin.ids].min() > 0
    tendon, wrap = sparsity.tendon_wraps(cut)
    assert sorted({_name(cut, t) for t in tendon}) == ["deadband", "friction", "limited", "sensed"]
    assert np.all(cut.wrap_objid[wrap] == m.wrap_objid[wrap])
