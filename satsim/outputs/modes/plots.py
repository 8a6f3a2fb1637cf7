"""PNG of plate mode shapes: contours of the normal (y) displacement over the flex vertices."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import matplotlib.tri as mtri
import mujoco
import numpy as np

from satsim.simulation.linear import Modes


def plate_normal_shapes(model: mujoco.MjModel, shapes: np.ndarray, *, flex: int = 0
                        ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normal displacement of every vertex of a flex lying in an x-z plane.

    Args:
      model: compiled model; vertex bodies move on slide joints along world axes, vertices
        attached to the world (pinned) do not move.
      shapes: (nv x k) mode shapes (generalised coordinates).

    Returns:
      xz (n x 2) vertex positions at qpos0, triangles (t x 3), w (n x k) y-displacements.
    """
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    adr, num = int(model.flex_vertadr[flex]), int(model.flex_vertnum[flex])
    xyz = data.flexvert_xpos[adr:adr + num]
    bodies = model.flex_vertbodyid[adr:adr + num]
    w = np.zeros((num, shapes.shape[1]))
    for i, body in enumerate(bodies):
        for j in range(model.body_jntadr[body], model.body_jntadr[body] + model.body_jntnum[body]):
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and abs(model.jnt_axis[j][1]) > 0.5:
                w[i] += shapes[model.jnt_dofadr[j]] * np.sign(model.jnt_axis[j][1])
    eadr, enum = int(model.flex_elemdataadr[flex]), int(model.flex_elemnum[flex])
    tri = model.flex_elem[eadr:eadr + 3 * enum].reshape(-1, 3)
    return xyz[:, [0, 2]].copy(), tri.copy(), w


def plot_mode_shapes(path: Path, model: mujoco.MjModel, modes: Modes, *, count: int = 6,
                     skip_below_hz: float | None = None, title: str = "") -> None:
    """Filled contours of the first ``count`` plate modes (normal displacement), one panel each.

    ``skip_below_hz``: leave out modes below this frequency (e.g. 0.1 for a free plate's
    rigid-body modes). Panels are titled with the mode number and frequency.
    """
    keep = np.arange(len(modes.frequencies_hz))
    if skip_below_hz is not None:
        keep = keep[modes.frequencies_hz[keep] >= skip_below_hz]
    keep = keep[:count]
    xz, tri, w = plate_normal_shapes(model, modes.shapes[:, keep])
    triang = mtri.Triangulation(xz[:, 0], xz[:, 1], tri)
    ncol = min(3, max(1, len(keep)))
    nrow = int(np.ceil(len(keep) / ncol)) or 1
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.6 * ncol, 3.4 * nrow + 0.4), squeeze=False)
    for k, ax in enumerate(axes.ravel()):
        if k >= len(keep):
            ax.axis("off")
            continue
        wk = w[:, k] / (np.max(np.abs(w[:, k])) or 1.0)
        ax.tricontourf(triang, wk, levels=np.linspace(-1, 1, 21), cmap="RdBu_r")
        ax.tricontour(triang, wk, levels=[0.0], colors="k", linewidths=0.8)
        ax.set_aspect("equal")
        ax.set_title(f"mode {keep[k] + 1}: {modes.frequencies_hz[keep[k]]:.2f} Hz", fontsize=9)
        ax.set_xlabel("x (m)", fontsize=8)
        ax.set_ylabel("z (m)", fontsize=8)
        ax.tick_params(labelsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
