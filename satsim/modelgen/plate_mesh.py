"""Near-equilateral staggered triangle mesh of a rectangular plate, with lumped masses and supports.

Pure numpy, no MuJoCo. Plate coordinates (x, z) in metres, x in [0, a], z in [0, b]; the
plate normal is +y. Rows of vertices run along x; every other row is shifted by half a cell,
so the interior triangles are (near-)equilateral (``mesh_aspect`` within ``ASPECT_TOLERANCE``
of 1): the bending model's dispersion correction is derived on that lattice
(``satsim.modelgen.bending``). Every row has a vertex on the edges x = 0 and x = a: shifted
rows end in half triangles, so all four edges are straight lines of vertices.

Why "half" row ends (``staggered_rows`` also builds "tall" ones, kept for comparisons): with
satsim's bending model, measured on the 1 m plate at 20 cells, half ends give simply supported
modes within 0.35 %, clamped within 0.8 % and free (NAFEMS FV12) within 1.2 % of Kirchhoff
theory (lumped masses; 0.5 % with the end-corrected ones); tall ends (a triangle spanning two
rows at each shifted row's end) leave free-edge modes up to 2 % high that do not converge
(docs/plate.md §2).

Boundary constructions (``pinned`` vertices are welded to the ground):

* simply supported: every vertex on the four edges pinned; edge rotations free.
* clamped: the same mesh and pins, and every boundary edge listed in ``clamped_edges`` (its
  normal slope held at zero by the bending model).
* free and elastic: nothing pinned.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from satsim.scenario.schema import Boundary, Plate

#: Default density (``model.plate.cells``): triangle bases across sqrt(a b). 24 on the paper
#: plate gives [24, 28]: first six modes within 0.3 % (SS), 0.6 % (clamped) of Kirchhoff
#: theory, and NAFEMS FV12 (free) within 0.4 % of Kirchhoff, 0.9 % of the benchmark's values
#: (bench/plate_bending.py, end-corrected edge masses; 20 cells: 0.4 / 0.8 / 0.5 / 1.0 %).
DEFAULT_CELLS = Plate.model_fields["cells"].default

#: Row height over the equilateral row height, |dz / (h sqrt(3)/2) - 1|, above which a mesh is
#: rejected: the bending model's dispersion correction is derived on the equilateral lattice
#: (on other lattices it leaves part of the O(h^2) error).
ASPECT_TOLERANCE = 0.03

_SQRT3_2 = np.sqrt(3.0) / 2.0
#: Aspect deviation recommended_mesh aims for (well inside ASPECT_TOLERANCE).
_GOOD_ASPECT = 0.015
_GEOM_EPS = 1e-9  # relative tolerance for "on this line" tests (fraction of a cell)


@dataclass(frozen=True)
class PlateMesh:
    """Triangle mesh of a plate with its supports and lumped masses.

    Attributes:
      vertices: (n x 2) plate coordinates (x, z), m, in [0, a] x [0, b].
      triangles: (t x 3) vertex indices, ordered so that each triangle's normal is +y.
      pinned: (n,) True for vertices welded to the ground.
      mass: (n,) kg, area-lumped (a third of each adjacent triangle's area times rho_h),
        end-corrected along edges that move (free, elastic: :func:`end_corrected_masses`);
        masses of pinned vertices are not used by the model.
      perimeter: (p,) indices of the vertices on the true plate edges (x = 0, a or z = 0, b),
        in order around the perimeter starting at (0, 0) along z = 0.
      perimeter_s: (p,) arc length of each perimeter vertex from (0, 0), m.
      center: index of the vertex at (a/2, b/2).
      size: (a, b), m.
      cell: (h, dz): triangle base and row spacing, m.
      ends: "half" or "tall".
      light_corners: True when a moving plate corner ends a shifted row: that corner vertex
        carries 1/12 of an interior vertex's mass, which raises omega_max (free and elastic
        plates whose first row is shifted; see :func:`recommended_mesh`).
      clamped_edges: boundary edges (i, j), i < j, whose normal slope is held at zero.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    pinned: np.ndarray
    mass: np.ndarray
    perimeter: np.ndarray
    perimeter_s: np.ndarray
    center: int
    size: tuple[float, float]
    cell: tuple[float, float]
    ends: str
    light_corners: bool = False
    clamped_edges: frozenset[tuple[int, int]] = frozenset()

    @property
    def free(self) -> np.ndarray:
        """(m,) indices of the vertices that move."""
        return np.flatnonzero(~self.pinned)

    def nearest(self, point: tuple[float, float] | np.ndarray, *, moving: bool = True) -> int:
        """Index of the vertex nearest ``point`` (x, z), among moving ones if ``moving``."""
        d = np.linalg.norm(self.vertices - np.asarray(point, float), axis=1)
        if moving:
            d = np.where(self.pinned, np.inf, d)
        return int(np.argmin(d))


def mesh_aspect(a: float, b: float, nx: int, ny: int) -> float:
    """Row spacing over the equilateral row height: (b / ny) / ((a / nx) sqrt(3) / 2)."""
    return (b / ny) / ((a / nx) * _SQRT3_2)


def center_row_parity(boundary: Boundary) -> int:
    """Parity ny must have for a vertex row at z = b/2: 0 (even) for every boundary."""
    del boundary  # every boundary lays its rows on [0, b]
    return 0


def recommended_mesh(a: float, b: float, boundary: Boundary, *, cells: int) -> tuple[int, int]:
    """[nx, ny] with about ``cells`` triangle bases across sqrt(a b) (the side of the square of
    equal area, so the mesh resolves the same number of modes whatever the aspect ratio), the
    parity of ny the boundary needs (see :func:`center_row_parity`) and near-equilateral rows.

    Candidates: every nx up to 4x the target, each with its most equilateral allowed ny.
    Preferred in turn: |aspect - 1| <= ``_GOOD_ASPECT`` within +-30 % of the target nx, then
    within ``ASPECT_TOLERANCE`` anywhere; among those, no light corners, then the nx closest to
    the target. The result always passes :func:`mesh_problems`.

    Raises:
      ValueError: no nx up to 4x the target gives a near-equilateral mesh.
    """
    boundary = Boundary(boundary)
    target = cells * np.sqrt(a / b)
    parity = center_row_parity(boundary)
    candidates = []
    for nx in range(2, int(np.ceil(4 * target)) + 2):
        ideal = b / ((a / nx) * _SQRT3_2)
        nys = [n for n in range(max(2, int(np.floor(ideal)) - 1), int(np.ceil(ideal)) + 2)
               if n % 2 == parity]
        ny = min(nys, key=lambda n: abs(mesh_aspect(a, b, nx, n) - 1))
        dev = abs(mesh_aspect(a, b, nx, ny) - 1)
        candidates.append((dev, light_corners(nx, ny, boundary), abs(nx - target), nx, ny))
    near = [c for c in candidates if c[0] <= _GOOD_ASPECT and abs(c[3] - target) <= 0.3 * target]
    ok = near or [c for c in candidates if c[0] <= ASPECT_TOLERANCE]
    if not ok:
        raise ValueError(f"no near-equilateral mesh of about {cells} cells for a {a:g} x {b:g} m "
                         "plate")
    best = min(ok, key=lambda c: (c[1], c[2], c[0]))
    return best[3], best[4]


def _first_row_shifted(nx: int, ny: int, boundary: Boundary) -> bool:
    """Row 0 is shifted when that is what puts a vertex at the centre (see :func:`plate_mesh`)."""
    del boundary  # every boundary lays its rows on [0, b]
    center_row, center_unshifted = ny // 2, nx % 2 == 0
    return (center_row % 2 == 1) == center_unshifted


def light_corners(nx: int, ny: int, boundary: Boundary) -> bool:
    """True when a free or elastic plate's corners end shifted rows (see PlateMesh)."""
    return (boundary in (Boundary.FREE, Boundary.ELASTIC)
            and _first_row_shifted(nx, ny, boundary))


def mesh_problems(a: float, b: float, nx: int, ny: int, boundary: Boundary) -> list[str]:
    """Reasons the mesh [nx, ny] is unusable for this plate (empty list when it is fine)."""
    boundary = Boundary(boundary)
    problems = []
    parity = center_row_parity(boundary)
    if ny % 2 != parity:
        kind = "odd" if parity else "even"
        problems.append(
            f"ny = {ny} puts no vertex row at the plate centre for a {boundary.value} plate: "
            f"ny must be {kind} (e.g. {ny - 1} or {ny + 1})")
    asp = mesh_aspect(a, b, nx, ny)
    if abs(asp - 1) > ASPECT_TOLERANCE:
        ideal = b / ((a / nx) * _SQRT3_2)
        rec = recommended_mesh(a, b, boundary, cells=max(4, round(nx * np.sqrt(b / a))))
        problems.append(
            f"[{nx}, {ny}] gives row spacing / equilateral row height = {asp:.3f}; allowed "
            f"1 +- {ASPECT_TOLERANCE:g} (equilateral rows for nx = {nx}: ny = {ideal:.1f}; "
            f"recommended mesh of this density: [{rec[0]}, {rec[1]}])")
    return problems


def staggered_rows(x0: float, x1: float, nx: int, z_rows: np.ndarray, *, first_shifted: bool,
                   ends: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Staggered rows of triangles over [x0, x1] at heights ``z_rows``.

    Unshifted rows have vertices x0 + i h (i = 0..nx); shifted rows x0 + (i + 1/2) h
    (i = 0..nx-1), plus the end vertices x0 and x1 when ``ends == "half"``. With
    ``ends == "tall"`` a shifted first or last row still gets end vertices and half triangles
    (a tall triangle needs a row on both sides), so the corners are never cut.

    Returns:
      vertices (n x 2), triangles (t x 3, +y normal), row index of each vertex (n,).
    """
    if ends not in ("half", "tall"):
        raise ValueError(f"ends {ends!r}: allowed are 'half', 'tall'")
    h = (x1 - x0) / nx
    z_rows = np.asarray(z_rows, float)
    last = len(z_rows) - 1
    verts: list[tuple[float, float]] = []
    row_of: list[int] = []
    rows: list[tuple[list[int], bool, bool]] = []  # (indices, shifted, has end vertices)
    for j, z in enumerate(z_rows):
        shifted = (j % 2 == 1) != first_shifted
        with_ends = shifted and (ends == "half" or j in (0, last))
        if shifted:
            xs = x0 + (np.arange(nx) + 0.5) * h
            if with_ends:
                xs = np.concatenate([[x0], xs, [x1]])
        else:
            xs = x0 + np.arange(nx + 1) * h
        rows.append((list(range(len(verts), len(verts) + len(xs))), shifted, with_ends))
        verts.extend((float(x), float(z)) for x in xs)
        row_of.extend([j] * len(xs))
    tris: list[tuple[int, int, int]] = []
    for (r0, s0, e0), (r1, _, e1) in itertools.pairwise(rows):
        U, S, S_ends = (r1, r0, e0) if s0 else (r0, r1, e1)  # U unshifted, S shifted
        if S_ends:
            core = S[1:-1]
            tris.append((U[0], S[1], S[0]))
            tris.append((U[-1], S[-1], S[-2]))
        else:
            core = S
        for i in range(nx):
            tris.append((U[i], U[i + 1], core[i]))
        for i in range(nx - 1):
            tris.append((core[i], U[i + 1], core[i + 1]))
    for j in range(1, last):
        S, shifted, with_ends = rows[j]
        if shifted and not with_ends:
            below, above = rows[j - 1][0], rows[j + 1][0]
            tris.append((below[0], S[0], above[0]))
            tris.append((below[-1], above[-1], S[-1]))
    V = np.array(verts)
    T = _orient(V, np.array(tris, dtype=int))
    return V, T, np.array(row_of, dtype=int)


def _orient(V: np.ndarray, T: np.ndarray) -> np.ndarray:
    """Reorder triangles so that (p1 - p0) x (p2 - p0) points along +y for p = (x, 0, z)."""
    p = V[T]
    cross_y = ((p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
               - (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]))
    T = T.copy()
    flip = cross_y < 0
    T[flip] = T[flip][:, [0, 2, 1]]
    return T


def triangle_areas(V: np.ndarray, T: np.ndarray) -> np.ndarray:
    """(t,) areas (m^2)."""
    p = V[T]
    return 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))


def lumped_masses(V: np.ndarray, T: np.ndarray, rho_h: float) -> np.ndarray:
    """(n,) vertex masses (kg): rho_h (kg/m^2) times a third of each adjacent triangle's area."""
    share = triangle_areas(V, T) * rho_h / 3.0
    m = np.zeros(len(V))
    for k in range(3):
        np.add.at(m, T[:, k], share)
    return m


#: End-corrected trapezoidal rule, in layer spacings: the weights of the first two vertex
#: layers from an edge (the trapezoid's are 1/2, 1, then 1) that cancel its O(h^2) end error
#: -(h^2 / 12) f'(0) (Euler-Maclaurin: sum (w_k - 1) = -1/2, sum k (w_k - 1) = 1/12).
END_WEIGHTS = np.array([5.0 / 12.0, 13.0 / 12.0])


def end_corrected_masses(V: np.ndarray, m: np.ndarray, lines: list[tuple[int, float]]
                         ) -> np.ndarray:
    """Lumped masses redistributed along free edges to cancel their O(h^2) end error there.

    Area-lumped masses integrate linear fields over each triangle exactly, but as a rule
    across an edge their error on int rho |u|^2 is O(h^2) times d|u|^2/dn there: zero on a
    pinned edge (u = 0), large on a free or spring-held one, where w and its slope are largest
    (the free 1 m plate at 12 cells: lumped masses hold 1.015-1.064 times int rho_h w^2 of its
    first ten modes, which come out up to 2.8 % low). Across the rows the corrected rule's end
    error is O(h^3); across the row ends (layers that alternate between the rows) an O(h^2)
    term remains with a constant about 9 times smaller (tests/modelgen/test_end_masses.py).

    Along each free edge the vertices lie on layers parallel to it at a uniform spacing s
    (the rows, or the half-offset columns at the row ends, of the staggered lattice); the
    mass of the first two layers is redistributed between them as :data:`END_WEIGHTS` (5/12 :
    13/12 of the interior layer), each layer scaled uniformly. Their sum is unchanged, so the
    face's mass is exact; edges are treated one after another (corners).

    Args:
      V: (n x 2) vertex coordinates of one flat face (m).
      m: (n,) its lumped masses (kg).
      lines: free edges as (coordinate index 0 or 1, value): the line V[:, axis] == value.
    Raises:
      ValueError: the vertices near a line do not lie on uniformly spaced layers with the
        lumped layer masses of a consistent rule (t_0 + t_1 = 1.5 t_2, t_2 = t_3).
    A face fewer than four layer spacings across keeps its lumped masses at that edge (the
    strips of opposite edges would overlap).
    """
    m = np.asarray(m, float)
    nk = len(END_WEIGHTS)
    plans = []
    for axis, value in lines:
        d = np.abs(V[:, axis] - value)
        span = float(np.max(d))
        positive = d[d > _GEOM_EPS * span]
        s = float(np.min(positive)) if len(positive) else 0.0
        if s == 0.0 or span < 2 * nk * s:
            continue  # the strips of opposite edges would overlap: masses stay lumped
        k = np.rint(d / s)
        near = k <= nk + 1
        layer = [near & (k == j) for j in range(nk + 2)]
        t = np.array([m[sel].sum() for sel in layer])
        interior_ok = span < (2 * nk + 1) * s or abs(t[nk + 1] - t[nk]) <= 1e-6 * t[nk]
        if (np.any(near & (np.abs(d / s - k) > 1e-6)) or not interior_ok
                or abs(t[:nk].sum() - (nk - 0.5) * t[nk]) > 1e-6 * t[nk]):
            raise ValueError(f"vertices near the free edge (coordinate {axis}) = {value:g} "
                             "are not on uniform layers of a consistent lumped rule")
        plans.append(layer[:nk])
    out = m.copy()
    for layer in plans:
        totals = np.array([out[sel].sum() for sel in layer])
        target = END_WEIGHTS * totals.sum() / END_WEIGHTS.sum()
        for sel, t, new in zip(layer, totals, target):
            out[sel] *= new / t
    return out


def _perimeter(V: np.ndarray, a: float, b: float, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices on the lines x = 0, a, z = 0, b (within the plate), ordered counter-clockwise
    in (x, z) from (0, 0), with their arc length."""
    x, z = V[:, 0], V[:, 1]
    inside = (x > -tol) & (x < a + tol) & (z > -tol) & (z < b + tol)
    on = inside & ((np.abs(x) < tol) | (np.abs(x - a) < tol) | (np.abs(z) < tol)
                   | (np.abs(z - b) < tol))
    idx = np.flatnonzero(on)
    s = np.empty(idx.size)
    for k, i in enumerate(idx):
        xi, zi = x[i], z[i]
        if abs(zi) < tol:
            s[k] = xi
        elif abs(xi - a) < tol:
            s[k] = a + zi
        elif abs(zi - b) < tol:
            s[k] = a + b + (a - xi)
        else:
            s[k] = 2 * a + b + (b - zi)
    s = np.where(s >= 2 * (a + b) - tol, 0.0, s)
    order = np.argsort(s, kind="stable")
    return idx[order], s[order]


def plate_mesh(a: float, b: float, nx: int, ny: int, boundary: Boundary, rho_h: float
               ) -> PlateMesh:
    """Mesh, supports and lumped masses of an a x b plate with [nx, ny] cells.

    Args:
      a, b: sides along x and z (m).
      nx: triangle bases across a; ny: row spacings across b.
      boundary: the edge condition (a Boundary or its value).
      rho_h: mass per area including non-structural mass (kg/m^2).

    Raises:
      ValueError: the mesh cannot put a vertex at the centre, or is too far from equilateral
        (messages from :func:`mesh_problems`).
    """
    if boundary not in tuple(Boundary):
        raise ValueError(f"boundary {boundary!r}: allowed are free, simply_supported, clamped, "
                         "elastic")
    boundary = Boundary(boundary)
    problems = mesh_problems(a, b, nx, ny, boundary)
    if problems:
        raise ValueError("; ".join(problems))
    h, dz = a / nx, b / ny
    tol = _GEOM_EPS * min(h, dz)
    # Row j is shifted iff (j odd) != first_shifted, chosen so the centre row holds x = a/2
    # (unshifted rows hold i h: a/2 needs nx even).
    first_shifted = _first_row_shifted(nx, ny, boundary)
    V, T, _ = staggered_rows(0.0, a, nx, dz * np.arange(ny + 1), first_shifted=first_shifted,
                             ends="half")
    x, z = V[:, 0], V[:, 1]
    on_edge = (np.abs(x) < tol) | (np.abs(x - a) < tol) | (np.abs(z) < tol) | (np.abs(z - b) < tol)
    pinned = (on_edge if boundary in (Boundary.SIMPLY_SUPPORTED, Boundary.CLAMPED)
              else np.zeros(len(V), bool))
    clamped = frozenset()
    if boundary == Boundary.CLAMPED:
        clamped = frozenset(e for e, count in _edge_counts(T).items() if count == 1)
    center = int(np.argmin(np.linalg.norm(V - [a / 2, b / 2], axis=1)))
    if np.linalg.norm(V[center] - [a / 2, b / 2]) > tol:
        raise AssertionError("mesh has no vertex at the plate centre")  # parity rules prevent it
    perim, s = _perimeter(V, a, b, tol)
    light = light_corners(nx, ny, boundary)
    mass = lumped_masses(V, T, rho_h)
    if boundary in (Boundary.FREE, Boundary.ELASTIC):  # edges that move: see end_corrected_masses
        mass = end_corrected_masses(V, mass, [(0, 0.0), (0, a), (1, 0.0), (1, b)])
    return PlateMesh(vertices=V, triangles=T, pinned=pinned, mass=mass,
                     perimeter=perim, perimeter_s=s, center=center, size=(a, b), cell=(h, dz),
                     ends="half", light_corners=light, clamped_edges=clamped)


def _edge_counts(T: np.ndarray) -> dict[tuple[int, int], int]:
    """{(i, j), i < j: number of triangles on that edge} (1 on the boundary)."""
    counts: dict[tuple[int, int], int] = {}
    for tri in T:
        for a in range(3):
            i, j = int(tri[a]), int(tri[(a + 1) % 3])
            key = (min(i, j), max(i, j))
            counts[key] = counts.get(key, 0) + 1
    return counts


def perimeter_points(mesh: PlateMesh, count: int) -> np.ndarray:
    """(count,) perimeter vertex indices for ``count`` points evenly spaced along the perimeter.

    Point k sits at arc length (k + 1/2) P / count from (0, 0) (so none falls on a corner and a
    square plate gets count / 4 per edge) and is snapped to the nearest perimeter vertex.
    Indices repeat when the mesh has fewer edge vertices than points; the caller sums the
    repeated elements onto one vertex, which keeps every total exact.
    """
    a, b = mesh.size
    P = 2 * (a + b)
    targets = (np.arange(count) + 0.5) * P / count
    s = mesh.perimeter_s
    # circular distance along the perimeter
    d = np.abs(targets[:, None] - s[None, :])
    d = np.minimum(d, P - d)
    return mesh.perimeter[np.argmin(d, axis=1)]
