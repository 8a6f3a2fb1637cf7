"""Fixed tendons whose spring-dashpot is exactly linear: their K and C read from the compiled model.

A MuJoCo fixed tendon over slide or hinge joints has length L = sum_j coef_j q_j, and a plain
spring-dashpot on it (no limit, friction loss, armature or spring dead band) adds
f = -k (L - L_0) - b dL/dt to the generalised force through the constant Jacobian a (the coefs):
its stiffness and damping are k a a^T and b a a^T, with nothing to difference. satsim's shells
bend through thousands of such tendons (``modelgen.bending``), and differencing them cost most
of each inverse-dynamics call and most of the colours (4.2 ms and 68 colours per call on the
12-cell cube; 2.6 ms and 42 without them). ``linearize`` takes them from here, differences a
copy of the model without them (``without``), and checks the sum against MuJoCo's inverse
dynamics of the whole model along a random direction.

Tendons that something else reads or drives (a sensor, an actuator, an equality) stay in the
differenced model, so sensor maps and drive inputs are never split.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.sparse

from satsim.simulation.sparsity import tendon_wraps


@dataclass(frozen=True)
class LinearTendons:
    """The exactly linear fixed tendons of a model.

    Attributes:
      ids: tendon indices.
      jacobian: (len(ids) x nv) sparse, dL/dq (the tendon's joint coefficients).
      stiffness, damping: (len(ids),) N/m (N m/rad) and N s/m, as MuJoCo applies them (zero
        where the model's spring or damper flag is off).
    """

    ids: np.ndarray
    jacobian: scipy.sparse.csr_matrix
    stiffness: np.ndarray
    damping: np.ndarray

    def matrices(self) -> tuple[scipy.sparse.csr_matrix, scipy.sparse.csr_matrix]:
        """(K, C) they add to d(qfrc_inverse)/d(q, v): a^T diag(k) a and a^T diag(b) a."""
        J = self.jacobian
        return ((J.T @ scipy.sparse.diags(self.stiffness) @ J).tocsr(),
                (J.T @ scipy.sparse.diags(self.damping) @ J).tocsr())


def _referenced(m: mujoco.MjModel) -> set[int]:
    """Tendons a sensor, actuator or equality constraint reads or drives."""
    tendon = int(mujoco.mjtObj.mjOBJ_TENDON)
    out = {int(m.sensor_objid[s]) for s in range(m.nsensor) if m.sensor_objtype[s] == tendon}
    out |= {int(m.sensor_refid[s]) for s in range(m.nsensor) if m.sensor_reftype[s] == tendon}
    out |= {int(m.actuator_trnid[a, 0]) for a in range(m.nu)
            if m.actuator_trntype[a] == int(mujoco.mjtTrn.mjTRN_TENDON)}
    for e in range(m.neq):
        if m.eq_type[e] == int(mujoco.mjtEq.mjEQ_TENDON):
            out |= {int(m.eq_obj1id[e]), int(m.eq_obj2id[e])}
    return out


def linear_fixed_tendons(m: mujoco.MjModel) -> LinearTendons:
    """Every fixed tendon over slide/hinge joints with a plain linear spring-dashpot that no
    sensor, actuator or equality refers to."""
    scalar = np.isin(m.jnt_type, [int(mujoco.mjtJoint.mjJNT_SLIDE),
                                  int(mujoco.mjtJoint.mjJNT_HINGE)])
    wrap_tendon, wrap = tendon_wraps(m)
    wrap_ok = m.wrap_type[wrap] == int(mujoco.mjtWrap.mjWRAP_JOINT)
    wrap_ok &= scalar[np.where(wrap_ok, m.wrap_objid[wrap], 0)]
    ok = np.ones(m.ntendon, bool)
    np.logical_and.at(ok, wrap_tendon, wrap_ok)
    ok &= np.asarray(m.tendon_num) > 0
    ok &= np.asarray(m.tendon_limited) == 0
    ok &= np.asarray(m.tendon_frictionloss) == 0
    ok &= np.asarray(m.tendon_armature) == 0
    spring = np.asarray(m.tendon_lengthspring).reshape(m.ntendon, 2)
    ok &= spring[:, 0] == spring[:, 1]  # a dead band [L0, L1] is not linear
    ok[list(_referenced(m))] = False
    ids = np.flatnonzero(ok)
    keep = ok[wrap_tendon]
    row_of = np.full(m.ntendon, -1)
    row_of[ids] = np.arange(len(ids))
    dof = m.jnt_dofadr[m.wrap_objid[wrap[keep]]]
    J = scipy.sparse.csr_matrix((m.wrap_prm[wrap[keep]], (row_of[wrap_tendon[keep]], dof)),
                                shape=(len(ids), m.nv))
    flags = int(m.opt.disableflags)
    k = (np.zeros(len(ids)) if flags & int(mujoco.mjtDisableBit.mjDSBL_SPRING)
         else np.asarray(m.tendon_stiffness)[ids].astype(float))
    b = (np.zeros(len(ids)) if flags & int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
         else np.asarray(m.tendon_damping)[ids].astype(float))
    return LinearTendons(ids=ids, jacobian=J, stiffness=k, damping=b)


def without(m: mujoco.MjModel, tendons: LinearTendons) -> mujoco.MjModel:
    """A copy of ``m`` in which ``tendons`` have no path, stiffness or damping (every other
    element unchanged): what is left to difference."""
    out = copy.copy(m)
    out.tendon_num[tendons.ids] = 0
    out.tendon_stiffness[tendons.ids] = 0.0
    out.tendon_damping[tendons.ids] = 0.0
    return out
