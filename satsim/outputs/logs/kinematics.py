"""Forward kinematics of logged frames: world poses, magnified poses, largest displacement."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.outputs.logs.model import ModelInfo


@dataclass(frozen=True)
class Poses:
    """World poses at each frame (n frames).

    Attributes:
      xpos: (n x nb x 3) positions (m) and xquat: (n x nb x 4) quaternions (w, x, y, z) of
        ``ModelInfo.bodies``; site_xpos: (n x nsite x 3) (m); flexvert: (n x nflexvert x 3) (m).
    """

    xpos: np.ndarray
    xquat: np.ndarray
    site_xpos: np.ndarray
    flexvert: np.ndarray


def poses(info: ModelInfo, qpos: np.ndarray, *, flex: bool = True) -> Poses:
    """Forward kinematics (``mj_kinematics``, and ``mj_flex`` if ``flex``) of each row of qpos
    (n x nq); without ``flex`` the vertex array is empty (n x 0 x 3)."""
    m = info.model
    d = mujoco.MjData(m)
    n = len(qpos)
    flex = flex and m.nflex > 0
    xpos = np.empty((n, len(info.bodies), 3))
    xquat = np.empty((n, len(info.bodies), 4))
    sites = np.empty((n, m.nsite, 3))
    verts = np.empty((n, m.nflexvert if flex else 0, 3))
    for k in range(n):
        d.qpos[:] = qpos[k]
        mujoco.mj_kinematics(m, d)
        if flex:
            mujoco.mj_flex(m, d)
            verts[k] = d.flexvert_xpos
        xpos[k] = d.xpos[info.bodies]
        xquat[k] = d.xquat[info.bodies]
        sites[k] = d.site_xpos
    return Poses(xpos, xquat, sites, verts)


def reference_vertices(info: ModelInfo) -> np.ndarray:
    """(nflexvert x 3) flex vertex positions at qpos0 (m)."""
    return poses(info, np.asarray(info.model.qpos0, dtype=float)[None, :]).flexvert[0]


def scaled_qpos(info: ModelInfo, qpos: np.ndarray, factor: float) -> np.ndarray:
    """qpos0 (+) factor * (qpos (-) qpos0) per row (n x nq); rotor DOFs keep their own angle.

    (+)/(-) are MuJoCo's ``mj_integratePos`` / ``mj_differentiatePos``, so free and ball
    joints scale their rotation vector.
    """
    m = info.model
    q0 = np.asarray(m.qpos0, dtype=float)
    out = np.empty_like(qpos)
    dq = np.empty(m.nv)
    scale = np.where(info.keep_dofs, 1.0, factor)
    for k in range(len(qpos)):
        mujoco.mj_differentiatePos(m, dq, 1.0, q0, qpos[k])
        q = q0.copy()
        mujoco.mj_integratePos(m, q, dq * scale, 1.0)
        out[k] = q
    return out


def max_displacement(info: ModelInfo, qpos: np.ndarray, true: Poses) -> float:
    """Largest distance (m) of a body origin, site or flex vertex from its reference position.

    The reference is qpos0 with the rotors turned to their angle of the frame, so a spinning
    wheel is not counted as a displacement (flex vertices: their positions at qpos0).
    """
    if not len(qpos):
        return 0.0
    q0 = np.asarray(info.model.qpos0, dtype=float)[None, :]
    ref = poses(info, scaled_qpos(info, qpos, 0.0) if info.keep_dofs.any() else q0, flex=False)
    rigid = np.concatenate([true.xpos - ref.xpos, true.site_xpos - ref.site_xpos], axis=1)
    out = float(np.max(np.linalg.norm(rigid, axis=-1), initial=0.0))
    if true.flexvert.shape[1]:
        moved = true.flexvert - reference_vertices(info)[None]
        out = max(out, float(np.max(np.linalg.norm(moved, axis=-1))))
    return out
