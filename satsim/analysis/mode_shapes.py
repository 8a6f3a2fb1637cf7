"""Mode shapes at the model's nodes: world translation of each node per mode (qpos0)."""

from __future__ import annotations

import mujoco
import numpy as np

from satsim.analysis.nodes import SITE_BASE, WORLD_VERTEX_BASE, Node, NodeRole


def node_jacobian(model: mujoco.MjModel, nodes: tuple[Node, ...]) -> np.ndarray:
    """(n_nodes x 3 x nv) world translation of each node per unit generalised displacement.

    Linearised at qpos0: body origins by ``mj_jac`` at the body's position, sites by
    ``mj_jacSite``; pinned vertices (attached to the world) and ground nodes do not move.
    Drive-pattern nodes are not material points and are rejected.
    """
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    out = np.zeros((len(nodes), 3, model.nv))
    jac = np.zeros((3, model.nv))
    for i, n in enumerate(nodes):
        if n.role is NodeRole.BODY:
            mujoco.mj_jac(model, d, jac, None, d.xpos[n.number], n.number)
        elif n.role is NodeRole.SITE:
            mujoco.mj_jacSite(model, d, jac, None, n.number - SITE_BASE)
        elif n.role in (NodeRole.VERTEX, NodeRole.GROUND):
            assert n.role is NodeRole.GROUND or n.number >= WORLD_VERTEX_BASE
            continue
        else:
            raise ValueError(f"node {n.number} ({n.role.value} {n.name!r}) is not a material "
                             "point; it has no mode-shape displacement")
        out[i] = jac
    return out


def node_displacements(model: mujoco.MjModel, nodes: tuple[Node, ...],
                       shapes: np.ndarray) -> np.ndarray:
    """(n_modes x n_nodes x 3) world translations (m per unit modal coordinate) of each node.

    Args:
      shapes: (nv x n_modes) mode shapes in generalised coordinates (``Modes.shapes``).
    """
    J = node_jacobian(model, nodes)
    return np.einsum("iak,km->mia", J, np.asarray(shapes, dtype=float))
