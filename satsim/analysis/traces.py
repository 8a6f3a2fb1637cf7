"""Trace lines of a model (UFF dataset 82): plate outlines, legs and body links as node lists."""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.analysis.nodes import body_node, site_nodes, vertex_node

#: Pen up in a trace's node list (UFF 82: move to the next node without drawing).
PEN_UP = 0


@dataclass(frozen=True)
class Trace:
    """One trace line: a name and node numbers, ``PEN_UP`` (0) between separate strokes."""

    name: str
    nodes: np.ndarray


def boundary_loops(triangles: np.ndarray) -> list[list[int]]:
    """Closed loops of a triangle mesh's boundary edges (edges of one triangle only).

    Args:
      triangles: (k x 3) vertex ids.
    Returns:
      Each loop as vertex ids, first vertex repeated at the end.
    """
    count: dict[tuple[int, int], int] = defaultdict(int)
    for tri in np.asarray(triangles, dtype=int):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            count[(min(a, b), max(a, b))] += 1
    nbr: dict[int, list[int]] = defaultdict(list)
    for (a, b), c in count.items():
        if c == 1:
            nbr[a].append(b)
            nbr[b].append(a)
    loops, seen = [], set()
    for start in sorted(nbr):
        if start in seen:
            continue
        loop, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [v for v in nbr[cur] if v != prev]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            loop.append(cur)
            if cur == start or cur in seen:
                break
            seen.add(cur)
        loops.append(loop)
    return loops


def _strokes(name: str, strokes: list[list[int]]) -> Trace | None:
    out: list[int] = []
    for s in strokes:
        if len(s) < 2:
            continue
        if out:
            out.append(PEN_UP)
        out.extend(s)
    return Trace(name, np.array(out, dtype=int)) if out else None


def model_traces(model: mujoco.MjModel) -> tuple[Trace, ...]:
    """Traces of every drawable part of the model, in node numbers (satsim.analysis.nodes).

    - one per 2-D flex: its outline (the boundary loops of its triangles), e.g. a plate's
      edges; each cube face is its own flex;
    - ``legs``: every tendon that runs through sites, site to site;
    - ``links``: parent body origin to child body origin, for bodies that are not flex
      vertices and whose parent is not the world (e.g. platform -> wheel).
    """
    d = mujoco.MjData(model)
    mujoco.mj_forward(model, d)
    traces = []
    for f in range(model.nflex):
        if int(model.flex_dim[f]) != 2:
            continue
        adr, num = int(model.flex_elemdataadr[f]), int(model.flex_elemnum[f])
        tri = np.asarray(model.flex_elem[adr:adr + 3 * num]).reshape(-1, 3)
        vadr = int(model.flex_vertadr[f])
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_FLEX, f) or f"flex{f}"
        loops = [[vertex_node(model, vadr + v) for v in loop] for loop in boundary_loops(tri)]
        t = _strokes(f"{name} outline", loops)
        if t is not None:
            traces.append(t)
    sites = site_nodes(model, d)
    legs = []
    for t in range(model.ntendon):
        adr, num = int(model.tendon_adr[t]), int(model.tendon_num[t])
        path = [int(sites[model.wrap_objid[w]]) for w in range(adr, adr + num)
                if model.wrap_type[w] == mujoco.mjtWrap.mjWRAP_SITE]
        legs.append(path)
    t = _strokes("legs", legs)
    if t is not None:
        traces.append(t)
    flex_bodies = set(np.asarray(model.flex_vertbodyid).tolist()) if model.nflex else set()
    links = [[body_node(int(model.body_parentid[b])), body_node(b)]
             for b in range(1, model.nbody)
             if b not in flex_bodies and int(model.body_parentid[b]) != 0]
    t = _strokes("links", links)
    if t is not None:
        traces.append(t)
    return tuple(traces)
