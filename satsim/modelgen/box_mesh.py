"""Meshes of the six faces of a box: staggered near-equilateral lattices sharing their edges.

Pure numpy, no MuJoCo. Each face is the staggered lattice of ``satsim.modelgen.plate_mesh``
(rows of triangles, every other row shifted by half a cell, half triangles at the row ends),
laid along one of the face's two axes. Every edge of such a face carries vertices at a
uniform spacing L / N_a, whether the edge is a row (an unshifted first or last row: the row
count across the face is even) or a column of row ends (every row ends on it). So with one
count N_x, N_y, N_z per world axis all faces that meet on an edge have the same vertices there,
and vertices are identified by position (faces share them, unless an edge is kept apart).

A box cannot have equilateral rows on all faces (the row spacing h sqrt(3)/2 would have to
equal h on some face): :func:`lattice_counts` picks (N_x, N_y, N_z) that keep every face's
row spacing within a few % of equilateral (the bending model tolerates that: on a 1 m plate
at 20 cells, aspect 0.945 or 1.04 moves the first six modes by < 0.35 %, docs/cube.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from satsim.modelgen.plate_mesh import end_corrected_masses, lumped_masses, staggered_rows

_SQRT3_2 = np.sqrt(3.0) / 2.0

# Face name -> (fixed axis, its value as a fraction of L, row axis, column axis).
# Rows run along the row axis; the column axis counts rows (an even number).
FACES = {
    "bottom": (1, 0.0, 0, 2),
    "top": (1, 1.0, 0, 2),
    "side_x0": (0, 0.0, 2, 1),
    "side_x1": (0, 1.0, 2, 1),
    "side_z0": (2, 0.0, 0, 1),
    "side_z1": (2, 1.0, 0, 1),
}


def face_aspects(counts: tuple[int, int, int]) -> dict[str, float]:
    """Row spacing over the equilateral row height, (L/N_col) / ((L/N_row) sqrt(3)/2), per
    face, for counts (N_x, N_y, N_z)."""
    return {face: counts[row] / (_SQRT3_2 * counts[col])
            for face, (_, _, row, col) in FACES.items()}


def lattice_counts(cells: int) -> tuple[int, int, int]:
    """(N_x, N_y, N_z): N_x within one of ``cells``, N_y and N_z even (the rows across every
    face are even in number, so its first and last rows are unshifted), the largest deviation
    of any face's aspect from 1 as small as possible (ties: N_x nearest ``cells``)."""
    best = None
    for nx in range(max(2, cells - 1), cells + 2):
        for ny in range(2, 4 * cells + 4, 2):
            for nz in range(2, 4 * cells + 4, 2):
                dev = max(abs(a - 1) for a in face_aspects((nx, ny, nz)).values())
                key = (round(dev, 9), abs(nx - cells), nx, ny, nz)
                if best is None or key < best:
                    best = key
    return best[2], best[3], best[4]


def face_point(face: str, u: np.ndarray, v: np.ndarray, L: float) -> np.ndarray:
    """(n x 3) world points of face coordinates (u along the row axis, v along the column
    axis), both in [0, L]."""
    fixed, value, ra, ca = FACES[face]
    p = np.zeros((len(u), 3))
    p[:, fixed] = value * L
    p[:, ra] = u
    p[:, ca] = v
    return p


def face_lattice(L: float, n_row: int, n_col: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(points (m x 2) in (u, v), triangles (t x 3), edge mask (m,)) of one face: n_row bases
    along u, n_col (even) row spacings along v, first row unshifted, half triangles at ends."""
    if n_col % 2:
        raise ValueError(f"rows across a face must be even in number, got {n_col}")
    V, T, _ = staggered_rows(0.0, L, n_row, L * np.arange(n_col + 1) / n_col,
                             first_shifted=False, ends="half")
    tol = 1e-9 * L
    edge = ((V[:, 0] < tol) | (V[:, 0] > L - tol) | (V[:, 1] < tol) | (V[:, 1] > L - tol))
    return V, T, edge


@dataclass(frozen=True)
class BoxMesh:
    """Vertices shared by the faces of a box.

    Attributes:
      points: (n x 3) world positions (m).
      mass: (n,) area-lumped vertex masses (kg), summed over the faces that share a vertex.
      faces: {face: (t x 3) triangles as global vertex indices}.
      face_vertices: {face: (k,) global indices of the face's vertices}.
      face_edge: {face: global indices of the vertices on that face's edges}.
      counts: (N_x, N_y, N_z) segments along each world axis.
      cell: the mean triangle base (m).
    """

    points: np.ndarray
    mass: np.ndarray
    faces: dict[str, np.ndarray]
    face_vertices: dict[str, np.ndarray]
    face_edge: dict[str, np.ndarray]
    counts: tuple[int, int, int]
    cell: float


def free_lines(face: str, L: float, separate: tuple[str, ...], faces_used: tuple[str, ...]
               ) -> list[tuple[int, float]]:
    """The face's free edges as (face coordinate 0 = u or 1 = v, value) lines: every edge of a
    ``separate`` face, and an edge shared with a separate or absent face (no fold there)."""
    _, _, ra, ca = FACES[face]
    lines = []
    for coord, world in ((0, ra), (1, ca)):
        for frac in (0.0, 1.0):
            other = next(f for f, (fx, val, _, _) in FACES.items() if fx == world and val == frac)
            if face in separate or other in separate or other not in faces_used:
                lines.append((coord, frac * L))
    return lines


def box_mesh(L: float, cells: int, rho_h: float, *, separate: tuple[str, ...] = (),
             faces_used: tuple[str, ...] = tuple(FACES)) -> BoxMesh:
    """Mesh the faces of an L-cube with about ``cells`` triangle bases per edge.

    Args:
      L: edge length (m); cells: target bases per edge (:func:`lattice_counts`);
      rho_h: mass per area of every face (kg/m^2).
      separate: faces whose edge vertices are their own (not shared with neighbours).
      faces_used: which of the six faces to mesh (all by default).
    """
    counts = lattice_counts(cells)
    index: dict[tuple, int] = {}
    points: list[np.ndarray] = []
    faces, face_vertices, face_edge = {}, {}, {}
    masses: dict[int, float] = {}
    scale = 1e6 * max(counts) / L  # positions rounded to 1e-6 of the finest spacing
    for face in faces_used:
        _, _, ra, ca = FACES[face]
        pts2, tri, on_edge = face_lattice(L, counts[ra], counts[ca])
        p3 = face_point(face, pts2[:, 0], pts2[:, 1], L)
        ids = np.empty(len(pts2), dtype=int)
        for k, p in enumerate(p3):
            key = tuple(np.round(p * scale).astype(int))
            if face in separate or not on_edge[k]:
                key = (face,) + key
            if key not in index:
                index[key] = len(points)
                points.append(p)
            ids[k] = index[key]
        m = end_corrected_masses(pts2, lumped_masses(pts2, tri, rho_h),
                                 free_lines(face, L, separate, faces_used))
        for k, i in enumerate(ids):
            masses[i] = masses.get(i, 0.0) + float(m[k])
        faces[face] = ids[tri]
        face_vertices[face] = ids
        face_edge[face] = ids[on_edge]
    P = np.array(points)
    return BoxMesh(points=P, mass=np.array([masses[i] for i in range(len(P))]), faces=faces,
                   face_vertices=face_vertices, face_edge=face_edge, counts=counts,
                   cell=L / float(np.mean(counts)))


def point_weights(mesh: BoxMesh, face: str, point: np.ndarray) -> dict[int, float]:
    """{vertex: barycentric weight} of the face triangle containing ``point`` (3,): the
    vertex itself (weight 1) when the point is a vertex."""
    P = mesh.points
    d = np.linalg.norm(P[mesh.face_vertices[face]] - point, axis=1)
    k = int(np.argmin(d))
    if d[k] <= 1e-9 * mesh.cell:
        return {int(mesh.face_vertices[face][k]): 1.0}
    fixed = FACES[face][0]
    axes = [a for a in range(3) if a != fixed]
    for tri in mesh.faces[face]:
        q = P[tri][:, axes]
        x = np.asarray(point)[axes]
        T = np.column_stack([q[1] - q[0], q[2] - q[0]])
        l12 = np.linalg.solve(T, x - q[0])
        lam = np.array([1 - l12.sum(), l12[0], l12[1]])
        if np.all(lam >= -1e-12):
            return {int(v): float(w) for v, w in zip(tri, lam) if w > 1e-12}
    raise ValueError(f"point {point} is not on face {face}")
