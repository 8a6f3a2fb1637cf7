"""Meshes of the six faces of a box whose edges carry shared, uniformly spaced vertices.

Pure numpy/scipy, no MuJoCo. A near-equilateral staggered mesh cannot have matching
vertices on all twelve edges of a box (the row spacing h sqrt(3)/2 and the column spacing h
cannot agree around a corner), so each face is the staggered lattice inside, plus the
edges' own uniformly spaced vertices, Delaunay-triangulated: the interior stays
near-equilateral, the strip along each edge is irregular. Vertices are identified by position,
so faces that meet on an edge share its vertices (unless an edge is kept apart).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from satsim.modelgen.plate_mesh import lumped_masses

#: Lattice points closer than this (in cells) to a face edge are dropped (the edge has its own).
EDGE_CLEARANCE = 0.55
#: Triangles with an area below this fraction of an equilateral cell triangle are dropped.
SLIVER_FRACTION = 1e-3

# Face name -> (fixed axis, its value as a fraction of L, u axis, v axis); 3D point of (u, v).
FACES = {
    "bottom": (1, 0.0, 0, 2),
    "top": (1, 1.0, 0, 2),
    "side_x0": (0, 0.0, 2, 1),
    "side_x1": (0, 1.0, 2, 1),
    "side_z0": (2, 0.0, 0, 1),
    "side_z1": (2, 1.0, 0, 1),
}


def face_point(face: str, u: np.ndarray, v: np.ndarray, L: float) -> np.ndarray:
    """(n x 3) world points of face coordinates (u, v) in [0, L]^2."""
    fixed, value, ua, va = FACES[face]
    p = np.zeros((len(u), 3))
    p[:, fixed] = value * L
    p[:, ua] = u
    p[:, va] = v
    return p


def face_points_2d(L: float, n: int, *, center: bool) -> tuple[np.ndarray, np.ndarray]:
    """(points (m x 2), boundary mask (m,)) of one face: n uniform segments on each edge, the
    staggered lattice (base h = L/n, rows h sqrt(3)/2) inside, optionally a vertex at the
    centre (sensor point)."""
    h = L / n
    s = np.linspace(0.0, L, n + 1)
    edge = np.vstack([np.column_stack([s, np.zeros_like(s)]), np.column_stack([s, np.full_like(s, L)]),
                      np.column_stack([np.zeros_like(s[1:-1]), s[1:-1]]),
                      np.column_stack([np.full_like(s[1:-1], L), s[1:-1]])])
    dz = h * np.sqrt(3.0) / 2.0
    rows = int(np.floor(L / dz))
    z0 = 0.5 * (L - rows * dz)  # centre the rows
    pts = []
    for j in range(rows + 1):
        z = z0 + j * dz
        shift = 0.5 * h if j % 2 else 0.0
        for x in np.arange(shift, L + 1e-12, h):
            pts.append((x, z))
    inner = np.array(pts)
    clear = EDGE_CLEARANCE * h
    keep = ((inner[:, 0] > clear) & (inner[:, 0] < L - clear)
            & (inner[:, 1] > clear) & (inner[:, 1] < L - clear))
    inner = inner[keep]
    if center:
        c = np.array([[L / 2, L / 2]])
        inner = inner[np.linalg.norm(inner - c, axis=1) > 0.5 * h]
        inner = np.vstack([inner, c])
    points = np.vstack([edge, inner])
    boundary = np.zeros(len(points), dtype=bool)
    boundary[:len(edge)] = True
    return points, boundary


def triangulate(points: np.ndarray, h: float) -> np.ndarray:
    """(t x 3) counter-clockwise triangles (in (u, v)) of the Delaunay triangulation."""
    T = Delaunay(points).simplices
    p = points[T]
    cross = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
             - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    T = T[np.abs(cross) > 2 * SLIVER_FRACTION * (np.sqrt(3) / 4) * h**2]
    cross = cross[np.abs(cross) > 2 * SLIVER_FRACTION * (np.sqrt(3) / 4) * h**2]
    T[cross < 0] = T[cross < 0][:, [0, 2, 1]]
    return T


@dataclass(frozen=True)
class BoxMesh:
    """Vertices shared by the faces of a box.

    Attributes:
      points: (n x 3) world positions (m).
      mass: (n,) area-lumped vertex masses (kg), summed over the faces that share a vertex.
      faces: {face: (t x 3) triangles as global vertex indices, counter-clockwise in (u, v)}.
      face_vertices: {face: (k,) global indices of the face's vertices}.
      edge: {(face, i): True} for vertices on that face's edges (per face, global index i).
      centers: {face: global index of its centre vertex} for faces meshed with one.
      cell: h = L / n (m).
    """

    points: np.ndarray
    mass: np.ndarray
    faces: dict[str, np.ndarray]
    face_vertices: dict[str, np.ndarray]
    face_edge: dict[str, np.ndarray]
    centers: dict[str, int]
    cell: float


def box_mesh(L: float, n: int, rho_h: float, *, separate: tuple[str, ...] = (),
             centers: tuple[str, ...] = (), faces_used: tuple[str, ...] = tuple(FACES)) -> BoxMesh:
    """Mesh the faces of an L-cube, n segments per edge.

    Args:
      L: edge length (m); n: segments per edge; rho_h: mass per area of every face (kg/m^2).
      separate: faces whose edge vertices are their own (not shared with neighbours).
      centers: faces that get a vertex at their centre.
      faces_used: which of the six faces to mesh (all by default).
    """
    h = L / n
    index: dict[tuple, int] = {}
    points: list[np.ndarray] = []
    faces, face_vertices, face_edge, center_ids = {}, {}, {}, {}
    masses: dict[int, float] = {}
    for face in faces_used:
        pts2, on_edge = face_points_2d(L, n, center=face in centers)
        T = triangulate(pts2, h)
        p3 = face_point(face, pts2[:, 0], pts2[:, 1], L)
        ids = np.empty(len(pts2), dtype=int)
        for k, p in enumerate(p3):
            own = face in separate or not on_edge[k]
            key = (face,) + tuple(np.round(p / h * 1e6).astype(int)) if own else \
                tuple(np.round(p / h * 1e6).astype(int))
            if key not in index:
                index[key] = len(points)
                points.append(p)
            ids[k] = index[key]
        m = lumped_masses(pts2, T, rho_h)
        for k, i in enumerate(ids):
            masses[i] = masses.get(i, 0.0) + float(m[k])
        faces[face] = ids[T]
        face_vertices[face] = ids
        face_edge[face] = ids[on_edge]
        if face in centers:
            center_ids[face] = int(ids[-1])
    P = np.array(points)
    return BoxMesh(points=P, mass=np.array([masses[i] for i in range(len(P))]), faces=faces,
                   face_vertices=face_vertices, face_edge=face_edge, centers=center_ids, cell=h)


def edge_struts(mesh: BoxMesh, L: float, *, skip: tuple[str, ...] = ()) -> list[tuple[int, int]]:
    """Vertex pairs (a, b) that tie the rotation of two faces meeting on an edge.

    For every vertex E shared by two faces (corners left out), the vertex of each face
    nearest E + d n (n the face's inward direction normal to the edge, d = h sqrt(3)/2);
    a stiff strut between the two closes the triangle E-a-b, so the angle between the faces
    at E cannot change: the joint carries bending moment. Faces in ``skip`` get no struts.
    """
    h = mesh.cell
    d = h * np.sqrt(3.0) / 2.0
    center = np.full(3, L / 2)
    struts = []
    owners: dict[int, list[str]] = {}
    for face, ids in mesh.face_edge.items():
        for i in ids:
            owners.setdefault(int(i), []).append(face)
    for e, fs in owners.items():
        if len(fs) != 2 or any(f in skip for f in fs):
            continue
        p = mesh.points[e]
        if np.sum((np.abs(p) < 1e-9 * L) | (np.abs(p - L) < 1e-9 * L)) >= 3:
            continue  # a corner of the box
        pair = []
        for face in fs:
            fixed = FACES[face][0]
            # Inward direction in the face plane, normal to the edge: towards the face centre,
            # along the face axis in which E sits on the boundary.
            fc = center.copy()
            fc[fixed] = mesh.points[mesh.face_vertices[face][0], fixed]
            to_c = fc - p
            to_c[fixed] = 0.0
            axes = [a for a in range(3) if a != fixed]
            on = [a for a in axes if abs(p[a]) < 1e-9 * L or abs(p[a] - L) < 1e-9 * L]
            direction = np.zeros(3)
            direction[on[0]] = np.sign(to_c[on[0]])
            target = p + d * direction
            cand = np.setdiff1d(mesh.face_vertices[face], mesh.face_edge[face])
            j = cand[np.argmin(np.linalg.norm(mesh.points[cand] - target, axis=1))]
            pair.append(int(j))
        struts.append((pair[0], pair[1]))
    return struts
