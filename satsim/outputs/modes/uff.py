"""modes.uff: nodes (15), real mode shapes (55) and trace lines (82) of the linearised model.

Mode shapes are the linearised MuJoCo model's mass-normalised undamped modes (``Modes``),
mapped to world translations of every node (body origins, pinned vertices, sites) by the
kinematic Jacobians at qpos0. Layout and units: docs/uff.md.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

import satsim
from satsim.analysis.mode_shapes import node_displacements
from satsim.analysis.nodes import Node, model_nodes
from satsim.analysis.traces import Trace, model_traces
from satsim.outputs.uff_common import (
    DATA_TYPE,
    atomic_file,
    nodes_dataset,
    require_finite,
    text,
    units_dataset,
    write_sets,
)
from satsim.simulation.linear import Modes

#: UFF 55 record 6: structural model, normal-mode analysis, 3 translations per node.
MODEL_STRUCTURAL, ANALYSIS_NORMAL_MODE, DATA_3DOF_TRANSLATION = 1, 2, 2


def mode_damping(modes: Modes) -> tuple[np.ndarray, np.ndarray]:
    """(n,) viscous damping ratios to write and (n,) True where the ratio is undefined.

    Rigid-body modes and free spins (0 Hz) have no damping ratio (satsim reports inf or NaN);
    they are written as 0 and flagged in the dataset's ID line 4.
    """
    z = np.asarray(modes.damping_ratios, dtype=float)
    undefined = ~np.isfinite(z)
    return np.where(undefined, 0.0, z), undefined


def trace_datasets(traces: tuple[Trace, ...]) -> list[dict]:
    """Datasets 82, one per trace (numbered from 1)."""
    return [{"type": 82, "trace_num": i, "n_nodes": len(t.nodes), "color": 1 + (i % 15),
             "id": text(t.name, 80), "nodes": np.asarray(t.nodes, dtype=int)}
            for i, t in enumerate(traces, start=1)]


def mode_datasets(model: mujoco.MjModel, nodes: tuple[Node, ...], modes: Modes, *,
                  name: str) -> list[dict]:
    """Datasets 55: one per mode, translations (x, y, z) of every node.

    Raises:
      OutputError: a non-finite frequency or shape value (pyuff would write 0).
    """
    u = node_displacements(model, nodes, modes.shapes)  # (n_modes x n_nodes x 3)
    zeta, undefined = mode_damping(modes)
    numbers = np.array([n.number for n in nodes], dtype=int)
    out = []
    for k in range(len(modes.frequencies_hz)):
        f = float(modes.frequencies_hz[k])
        require_finite(np.array([f]), f"modes.uff: mode {k + 1} frequency")
        require_finite(u[k], f"modes.uff: mode {k + 1} shape")
        note = ("damping undefined (rigid-body mode or free spin), written 0" if undefined[k]
                else f"damping ratio {zeta[k]:.6g}")
        out.append({
            "type": 55, "id1": text(f"{name}: mode {k + 1} at {f:.6g} Hz", 80),
            "id2": text(f"linearised MuJoCo model, mass-normalised (satsim {satsim.__version__})",
                        80),
            "id3": "translations of body origins, pinned vertices and sites (m)",
            "id4": text(note, 80), "id5": "NONE",
            "model_type": MODEL_STRUCTURAL, "analysis_type": ANALYSIS_NORMAL_MODE,
            "data_ch": DATA_3DOF_TRANSLATION, "spec_data_type": DATA_TYPE["displacement"],
            "data_type": 2, "n_data_per_node": 3, "load_case": 1, "mode_n": k + 1,
            "freq": f, "modal_m": 1.0, "modal_damp_vis": float(zeta[k]), "modal_damp_his": 0.0,
            "node_nums": numbers, "r1": u[k, :, 0], "r2": u[k, :, 1], "r3": u[k, :, 2],
        })
    return out


def write_modes_uff(path: Path, model: mujoco.MjModel, modes: Modes, *, name: str) -> int:
    """Write ``path`` atomically: datasets 164, 15 (every node), 82 (traces), 55 (modes).

    Returns:
      The number of modes written.
    """
    nodes = model_nodes(model)
    sets = [units_dataset(), nodes_dataset(nodes), *trace_datasets(model_traces(model)),
            *mode_datasets(model, nodes, modes, name=name)]
    with atomic_file(Path(path)) as tmp:
        write_sets(tmp, sets)
    return len(modes.frequencies_hz)
