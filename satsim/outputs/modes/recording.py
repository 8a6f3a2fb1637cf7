"""Rerun recording of mode shapes: each mode animated over one period on its own timeline.

``satsim modes FILE --rerun OUT.rrd``. Mode k lives under ``modes/mode_<kkk>`` and only on
the timeline ``mode_<kkk>`` (sequence = frame of one period), so choosing a timeline in the
viewer's time panel shows that mode alone; the undeformed traces (``reference``) and the mode
table (``info/modes``) are static. Plates are meshes coloured by displacement magnitude, other
nodes points, legs and links lines. ``rerun`` is imported only here.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from satsim.analysis.mode_shapes import node_displacements
from satsim.analysis.nodes import model_nodes, vertex_node
from satsim.analysis.traces import PEN_UP, model_traces
from satsim.outputs.modes.uff import mode_damping
from satsim.outputs.uff_common import atomic_file
from satsim.simulation.linear import Modes

#: Frames per animated period.
MODE_FRAMES = 24
#: Each mode is magnified so that its largest node displacement is this fraction of the
#: model size (MuJoCo's stat.extent).
MODE_MAGNIFY_FRACTION = 0.1
#: Colours: still (blue) to the mode's largest displacement (red), RGBA 0..255.
STILL_RGBA = np.array([40.0, 90.0, 200.0, 255.0])
MOVING_RGBA = np.array([230.0, 40.0, 30.0, 255.0])


def timeline(k: int) -> str:
    """Timeline name of mode ``k`` (1-based)."""
    return f"mode_{k:03d}"


def entity(k: int) -> str:
    """Entity path of mode ``k`` (1-based)."""
    return f"modes/{timeline(k)}"


def frame_phases(frames: int) -> np.ndarray:
    """(frames,) sin(2 pi i / frames): the modal coordinate over one period."""
    return np.sin(2 * np.pi * np.arange(frames) / frames)


def displacement_colours(magnitude: np.ndarray, peak: float) -> np.ndarray:
    """(... x 4) uint8 RGBA from STILL_RGBA (0) to MOVING_RGBA (``peak`` and above)."""
    s = np.clip(np.asarray(magnitude, dtype=float) / peak if peak > 0 else 0.0, 0.0, 1.0)
    return (STILL_RGBA + s[..., None] * (MOVING_RGBA - STILL_RGBA) + 0.5).astype(np.uint8)


def _strokes(nodes: np.ndarray) -> list[np.ndarray]:
    cuts = np.flatnonzero(nodes == PEN_UP)
    parts = [part[part != PEN_UP] for part in np.split(nodes, cuts)]
    return [part for part in parts if len(part) >= 2]


@dataclass(frozen=True)
class _Drawing:
    """What the recording draws of a model: node positions, lines, plate meshes, points."""

    nodes: list  # satsim.analysis.nodes model_nodes
    x0: np.ndarray  # (n_nodes x 3) undeformed node positions
    strokes: list[np.ndarray]  # node indices of each trace line
    flexes: list[tuple[str, np.ndarray, np.ndarray]]  # (name, triangles, node index per vertex)
    points: np.ndarray  # nodes on no plate
    extent: float  # model size (stat.extent)


def _plate_meshes(model: mujoco.MjModel, index: dict[int, int]
                  ) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, triangles, node index of each vertex) of every 2-D flex."""
    flexes = []
    for f in range(model.nflex):
        if int(model.flex_dim[f]) != 2:
            continue
        vadr, vnum = int(model.flex_vertadr[f]), int(model.flex_vertnum[f])
        adr, num = int(model.flex_elemdataadr[f]), int(model.flex_elemnum[f])
        tri = np.asarray(model.flex_elem[adr:adr + 3 * num], dtype=np.uint32).reshape(-1, 3)
        idx = np.array([index[vertex_node(model, vadr + v)] for v in range(vnum)])
        fname = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_FLEX, f) or f"flex{f}"
        flexes.append((fname, tri, idx))
    return flexes


def _drawing(model: mujoco.MjModel) -> _Drawing:
    """The nodes, trace lines, plate meshes and loose points of ``model``."""
    nodes = model_nodes(model)
    index = {n.number: i for i, n in enumerate(nodes)}
    traces = model_traces(model)
    strokes = [np.array([index[int(v)] for v in s]) for t in traces for s in _strokes(t.nodes)]
    flexes = _plate_meshes(model, index)
    on_flex = {int(i) for _, _, idx in flexes for i in idx}
    points = np.array([i for i in range(len(nodes)) if i not in on_flex], dtype=int)
    return _Drawing(nodes=nodes, x0=np.array([n.position for n in nodes]), strokes=strokes,
                    flexes=flexes, points=points, extent=float(model.stat.extent))


def _log_mode(rr, rec, k: int, disp: np.ndarray, dr: _Drawing, phase: np.ndarray) -> float:
    """Animate mode ``k`` (1-based, node displacements ``disp``); returns its magnification."""
    frames = len(phase)
    peak = float(np.max(np.linalg.norm(disp, axis=1), initial=0.0))
    scale = MODE_MAGNIFY_FRACTION * dr.extent / peak if peak > 0 else 0.0
    pos = dr.x0[None] + scale * phase[:, None, None] * disp[None]  # frames x n x 3
    mag = np.abs(phase)[:, None] * np.linalg.norm(disp, axis=1)[None]
    colours = displacement_colours(mag, peak)
    tl = timeline(k)
    idx = [rr.TimeColumn(tl, sequence=np.arange(frames))]
    root = entity(k)
    for fname, tri, vidx in dr.flexes:
        p = f"{root}/{rr.escape_entity_path_part(fname)}"
        rec.set_time(tl, sequence=0)
        rec.log(p, rr.Mesh3D.from_fields(triangle_indices=tri, face_rendering="DoubleSided"))
        rec.reset_time()
        rec.send_columns(p, indexes=idx, columns=rr.Mesh3D.columns(
            vertex_positions=pos[:, vidx].reshape(-1, 3),
            vertex_colors=colours[:, vidx].reshape(-1, 4)).partition([len(vidx)] * frames))
    points = dr.points
    if len(points):
        rec.send_columns(f"{root}/points", indexes=idx, columns=rr.Points3D.columns(
            positions=pos[:, points].reshape(-1, 3),
            colors=colours[:, points].reshape(-1, 4)).partition([len(points)] * frames))
    if dr.strokes:
        rec.send_columns(f"{root}/lines", indexes=idx, columns=rr.LineStrips3D.columns(
            strips=[pos[i, s] for i in range(frames) for s in dr.strokes]).partition(
                [len(dr.strokes)] * frames))
    return scale


def _mode_table(name: str, rows: list[str]) -> str:
    """The ``info/modes`` text: how to view the modes, then one table row per mode."""
    return "\n".join([
        f"# {name}: mode shapes",
        ("Choose a mode's timeline (`mode_<k>`) in the time panel and press play: one "
         "period, the displacement magnified as listed, colour = displacement "
         "(blue still, red the mode's largest)."), "",
        "| mode | timeline | frequency (Hz) | damping | magnified |",
        "|---|---|---|---|---|", *rows])


def write_mode_recording(path: Path, model: mujoco.MjModel, modes: Modes, *, name: str,
                         frames: int = MODE_FRAMES) -> int:
    """Write ``path`` (a Rerun .rrd) atomically; returns the number of modes recorded.

    Args:
      model: the compiled model the modes belong to.
      modes: ``Modes`` of its linearisation (shapes nv x n).
      name: recording name (the scenario).
      frames: frames per period.
    """
    import rerun as rr
    import rerun.blueprint as rrb

    dr = _drawing(model)
    u = node_displacements(model, dr.nodes, modes.shapes)  # (n_modes x n_nodes x 3)
    zeta, undefined = mode_damping(modes)
    phase = frame_phases(frames)

    rec = rr.RecordingStream("satsim", recording_id=f"{name}-modes", send_properties=False)
    rec.set_log_time_enabled(False)
    rec.set_log_tick_enabled(False)
    rows = []
    with atomic_file(Path(path)) as tmp:
        view = rrb.Blueprint(rrb.Horizontal(
            rrb.Spatial3DView(origin="/", name="mode shape (pick a mode_<k> timeline)"),
            rrb.TextDocumentView(origin="info", name="modes"), column_shares=[3, 1]),
            collapse_panels=False)
        rec.save(tmp, default_blueprint=view)
        try:
            rec.send_recording_name(f"{name}: mode shapes")
            rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Y_UP, static=True)
            if dr.strokes:
                rec.log("reference", rr.LineStrips3D([dr.x0[s] for s in dr.strokes],
                                                     colors=[[150, 150, 150, 255]],
                                                     radii=[0.002 * dr.extent]), static=True)
            for k in range(len(modes.frequencies_hz)):
                scale = _log_mode(rr, rec, k + 1, u[k], dr, phase)
                damp = "n/a" if undefined[k] else f"{100 * zeta[k]:.3g} %"
                rows.append(f"| {k + 1} | `{timeline(k + 1)}` | {modes.frequencies_hz[k]:.6g} | "
                            f"{damp} | {scale:.4g} |")
            rec.log("info/modes", rr.TextDocument(_mode_table(name, rows),
                                                  media_type="text/markdown"), static=True)
            rec.flush()
        finally:
            rec.disconnect()
    return len(modes.frequencies_hz)
