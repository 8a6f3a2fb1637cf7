"""Structural sparsity of MuJoCo's inverse dynamics, and a column colouring for finite differences.

The generalised force on DOF i depends on the position (and velocity) of DOF j only where an
element of the model couples them: a kinematic chain (ancestor and descendant DOFs), a tendon
(every DOF its path moves), an actuator transmission, or a flex element (the vertices of one
triangle, and the two triangles beside an edge where the flex bends). Columns whose
rows never meet can be perturbed together: one inverse-dynamics evaluation then gives all of them
(Curtis-Powell-Reid). A model part this module does not know (contacts, equality constraints,
nodal flexes, body transmissions, subtree sensors at non-zero velocity) returns ``None``: the
caller then differences every DOF on its own.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.sparse

_OBJ = mujoco.mjtObj
#: Objects whose sensors depend only on the kinematic chain of the body they are attached to.
_CHAIN_OBJECTS = tuple(int(o) for o in (_OBJ.mjOBJ_SITE, _OBJ.mjOBJ_BODY, _OBJ.mjOBJ_XBODY,
                                        _OBJ.mjOBJ_GEOM, _OBJ.mjOBJ_CAMERA))
#: Sensors that read the whole subtree of a body (momentum, centre of mass).
SUBTREE_SENSORS = tuple(int(t) for t in (mujoco.mjtSensor.mjSENS_SUBTREELINVEL,
                                         mujoco.mjtSensor.mjSENS_SUBTREECOM,
                                         mujoco.mjtSensor.mjSENS_SUBTREEANGMOM))


@dataclass(frozen=True)
class Pattern:
    """Which (row, DOF) pairs may be non-zero in the inverse-dynamics Jacobians.

    Attributes:
      force: (nv x nv) bool, symmetric: d qfrc_inverse_i / d (q_j, v_j).
      sensor: (nsensordata x nv) bool: d sensordata_i / d (q_j, v_j, a_j).
      subtree_rows: sensordata rows of subtree sensors (linear momentum), handled apart: they
        read every DOF below their body.
    """

    force: scipy.sparse.csr_matrix
    sensor: scipy.sparse.csr_matrix
    subtree_rows: np.ndarray


def body_chain_dofs(m: mujoco.MjModel) -> list[np.ndarray]:
    """For each body, the DOFs of the body and all its ancestors."""
    chains: list[np.ndarray] = [np.zeros(0, dtype=int)]
    for b in range(1, m.nbody):
        own = np.arange(m.body_dofadr[b], m.body_dofadr[b] + m.body_dofnum[b], dtype=int)
        chains.append(np.union1d(chains[m.body_parentid[b]], own))
    return chains


def _all_tendon_dofs(m: mujoco.MjModel, chains: list[np.ndarray]) -> list[np.ndarray | None]:
    """DOFs of every tendon; fixed tendons over scalar joints (the bending and edge-spring
    tendons of the shells, thousands of them) in one vectorised pass."""
    out: list[np.ndarray | None] = [None] * m.ntendon
    if m.ntendon == 0:
        return out
    joint = int(mujoco.mjtWrap.mjWRAP_JOINT)
    scalar = np.isin(m.jnt_type, [int(mujoco.mjtJoint.mjJNT_SLIDE), int(mujoco.mjtJoint.mjJNT_HINGE)])
    wrap_tendon, wrap = tendon_wraps(m)
    wrap_ok = m.wrap_type[wrap] == joint
    wrap_ok &= scalar[np.where(wrap_ok, m.wrap_objid[wrap], 0)]
    fixed = np.ones(m.ntendon, bool)
    np.logical_and.at(fixed, wrap_tendon, wrap_ok)
    dof = m.jnt_dofadr[np.where(wrap_ok, m.wrap_objid[wrap], 0)]
    starts = np.cumsum(m.tendon_num) - m.tendon_num  # where each tendon's wraps start in `wrap`
    for t in range(m.ntendon):
        if m.tendon_num[t] == 0:
            out[t] = np.zeros(0, dtype=int)
        elif fixed[t]:
            out[t] = np.unique(dof[starts[t]:starts[t] + m.tendon_num[t]])
        else:
            out[t] = _tendon_dofs(m, t, chains)
    return out


def tendon_wraps(m: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray]:
    """(tendon, wrap index) of every wrap of every tendon, tendon by tendon. Read through
    ``tendon_adr``: a model whose tendon paths were cut (``fixed_tendons.without``) keeps its
    wrap arrays, so the wraps are not simply 0..nwrap-1."""
    num = np.asarray(m.tendon_num)
    tendon = np.repeat(np.arange(m.ntendon), num)
    first = np.cumsum(num) - num
    return tendon, np.repeat(np.asarray(m.tendon_adr), num) + np.arange(len(tendon)) - first[tendon]


def _tendon_dofs(m: mujoco.MjModel, t: int, chains: list[np.ndarray]) -> np.ndarray | None:
    dofs = [np.zeros(0, dtype=int)]
    for w in range(m.tendon_adr[t], m.tendon_adr[t] + m.tendon_num[t]):
        kind, obj = int(m.wrap_type[w]), int(m.wrap_objid[w])
        if kind == int(mujoco.mjtWrap.mjWRAP_JOINT):
            dofs.append(_joint_dofs(m, obj))
        elif kind == int(mujoco.mjtWrap.mjWRAP_SITE):
            dofs.append(chains[m.site_bodyid[obj]])
        elif kind in (int(mujoco.mjtWrap.mjWRAP_SPHERE), int(mujoco.mjtWrap.mjWRAP_CYLINDER)):
            dofs.append(chains[m.geom_bodyid[obj]])
        elif kind == int(mujoco.mjtWrap.mjWRAP_PULLEY):
            continue
        else:
            return None
    return np.unique(np.concatenate(dofs))


def _joint_dofs(m: mujoco.MjModel, j: int) -> np.ndarray:
    n = {int(mujoco.mjtJoint.mjJNT_FREE): 6, int(mujoco.mjtJoint.mjJNT_BALL): 3}.get(int(m.jnt_type[j]), 1)
    return np.arange(m.jnt_dofadr[j], m.jnt_dofadr[j] + n, dtype=int)


def _actuator_dofs(m: mujoco.MjModel, a: int, chains, tendons) -> np.ndarray | None:
    kind, (obj, ref) = int(m.actuator_trntype[a]), (int(i) for i in m.actuator_trnid[a])
    if kind in (int(mujoco.mjtTrn.mjTRN_JOINT), int(mujoco.mjtTrn.mjTRN_JOINTINPARENT)):
        return _joint_dofs(m, obj)
    if kind == int(mujoco.mjtTrn.mjTRN_TENDON):
        return tendons[obj]
    if kind == int(mujoco.mjtTrn.mjTRN_SITE):
        dofs = chains[m.site_bodyid[obj]]
        return dofs if ref < 0 else np.union1d(dofs, chains[m.site_bodyid[ref]])
    return None


def _flex_cliques(m: mujoco.MjModel, chains) -> list[np.ndarray] | None:
    """DOF sets coupled by flex elements: each element, and each pair sharing an edge."""
    out = []
    for f in range(m.nflex):
        if int(m.flex_interp[f]) != 0:
            return None
        dim = int(m.flex_dim[f])
        elems = m.flex_elem[m.flex_elemdataadr[f]:
                            m.flex_elemdataadr[f] + m.flex_elemnum[f] * (dim + 1)].reshape(-1, dim + 1)
        bodies = m.flex_vertbodyid[m.flex_vertadr[f]: m.flex_vertadr[f] + m.flex_vertnum[f]]
        groups = [set(e) for e in elems.tolist()]
        # Only flex bending couples the two triangles beside an edge (a stretch-only flex
        # has no bending data; satsim's shells bend through tendons).
        bends = m.flex_bending.size > 0 and int(m.flex_bendingadr[f]) >= 0
        if dim == 2 and bends:
            by_edge: dict[tuple[int, int], list[int]] = {}
            for k, e in enumerate(elems.tolist()):
                for i in range(3):
                    by_edge.setdefault(tuple(sorted((e[i], e[(i + 1) % 3]))), []).append(k)
            for ks in by_edge.values():
                groups.append(set().union(*(set(elems[k].tolist()) for k in ks)))
        elif dim == 3:
            return None
        for g in groups:
            out.append(np.unique(np.concatenate([chains[bodies[v]] for v in g])))
    return out


def _chain_of(m: mujoco.MjModel, objtype: int, obj: int, chains) -> np.ndarray:
    """DOFs of the kinematic chain carrying a site, body, geom or camera."""
    body = {int(_OBJ.mjOBJ_SITE): m.site_bodyid, int(_OBJ.mjOBJ_GEOM): m.geom_bodyid,
            int(_OBJ.mjOBJ_CAMERA): m.cam_bodyid}.get(objtype)
    return chains[int(body[obj]) if body is not None else obj]


def _sensor_rows(m: mujoco.MjModel, chains, tendons, actuators):
    """Row supports of the sensors, or None where a sensor is not understood."""
    rows: list[tuple[int, np.ndarray]] = []
    subtree = []
    for s in range(m.nsensor):
        adr, dim = int(m.sensor_adr[s]), int(m.sensor_dim[s])
        kind, objtype, obj = int(m.sensor_type[s]), int(m.sensor_objtype[s]), int(m.sensor_objid[s])
        if kind in SUBTREE_SENSORS:
            subtree.extend(range(adr, adr + dim))
            continue
        if objtype in _CHAIN_OBJECTS:
            dofs = _chain_of(m, objtype, obj, chains)
        elif objtype == int(_OBJ.mjOBJ_JOINT):
            dofs = _joint_dofs(m, obj)
        elif objtype == int(_OBJ.mjOBJ_TENDON):
            dofs = tendons[obj]
        elif objtype == int(_OBJ.mjOBJ_ACTUATOR):
            dofs = actuators[obj]
        else:
            return None
        reftype, ref = int(m.sensor_reftype[s]), int(m.sensor_refid[s])
        if reftype != int(_OBJ.mjOBJ_UNKNOWN) and ref >= 0:
            if reftype not in _CHAIN_OBJECTS:
                return None
            dofs = np.union1d(dofs, _chain_of(m, reftype, ref, chains))
        rows.extend((i, dofs) for i in range(adr, adr + dim))
    return rows, np.array(subtree, dtype=int)


def _csr(n_rows: int, n_cols: int, entries: list[tuple[np.ndarray, np.ndarray]]):
    if not entries:
        return scipy.sparse.csr_matrix((n_rows, n_cols), dtype=bool)
    r = np.concatenate([a for a, _ in entries])
    c = np.concatenate([b for _, b in entries])
    A = scipy.sparse.coo_matrix((np.ones(len(r), dtype=bool), (r, c)), shape=(n_rows, n_cols))
    return A.tocsr().astype(bool)


def inverse_dynamics_pattern(m: mujoco.MjModel) -> Pattern | None:
    """The structural pattern of the model's inverse-dynamics Jacobians, or None if unknown."""
    contact_off = int(m.opt.disableflags) & int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
    if m.neq > 0 or not contact_off:
        return None
    chains = body_chain_dofs(m)
    tendons = _all_tendon_dofs(m, chains)
    if any(t is None for t in tendons):
        return None
    actuators = [_actuator_dofs(m, a, chains, tendons) for a in range(m.nu)]
    if any(a is None for a in actuators):
        return None
    flex = _flex_cliques(m, chains)
    sensors = _sensor_rows(m, chains, tendons, actuators)
    if flex is None or sensors is None:
        return None
    cliques = [chains[b] for b in range(1, m.nbody)] + tendons + actuators + flex
    entries = [(np.repeat(c, len(c)), np.tile(c, len(c))) for c in cliques if len(c)]
    entries.append((np.arange(m.nv), np.arange(m.nv)))
    force = _csr(m.nv, m.nv, entries)
    rows, subtree = sensors
    sensor = _csr(m.nsensordata, m.nv,
                  [(np.full(len(d), i), d) for i, d in rows if len(d)])
    return Pattern(force=force, sensor=sensor, subtree_rows=subtree)


def colour_columns(pattern: scipy.sparse.csr_matrix) -> np.ndarray:
    """Greedy colouring of the columns so that no row has two columns of one colour.

    Columns are taken largest row-overlap first (a good greedy order); returns (n_cols,) ints.
    """
    P = scipy.sparse.csc_matrix(pattern, dtype=np.int32)
    overlap = (P.T @ P).tocsr()  # columns j, k conflict where they share a row
    n = overlap.shape[0]
    order = np.argsort(-np.diff(overlap.indptr), kind="stable")
    colour = np.full(n, -1, dtype=int)
    for j in order:
        used = colour[overlap.indices[overlap.indptr[j]:overlap.indptr[j + 1]]]
        taken = np.zeros(len(used) + 1, dtype=bool)
        taken[used[(used >= 0) & (used <= len(used))]] = True
        colour[j] = int(np.argmin(taken))
    return colour
