"""Flat-shell finite element (DKQ bending, QM6 membrane, drilling penalty) and its sparse assembly.

Independent of MuJoCo and of satsim.modelgen: the reference the MuJoCo plates and cube are
judged against. Element: 4-node flat quadrilateral, 6 DOF per node in the element's local frame
(e1, e2, n): (u, v, w, theta_x, theta_y, theta_z), rotations right-handed about e1, e2, n.

- Bending: DKQ (Batoz & Tahar 1982), Kirchhoff (no transverse shear); or, with
  ``Shell.shear``, first-order shear (Mindlin) by MITC4 (satsim.theory.mindlin_plate) on
  rectangular elements, S along the element's e1 and e2. The normal's rotations
  beta_x = theta_y, beta_y = -theta_x are serendipity-quadratic; the midside values follow from
  the discrete Kirchhoff constraints (w cubic and beta_n linear along each edge), so
  theta_x = dw/dy and theta_y = -dw/dx at the corners. 2 x 2 Gauss.
- Membrane: Q4 with Wilson's incompatible modes in Taylor's QM6 form (passes the patch test;
  exact in-plane pure bending of rectangles), modes condensed out.
- Drilling: Hughes-Brezzi penalty  1/2 gamma (theta_z - omega)^2  per area, omega the in-plane
  rotation 1/2 (dv/dx - du/dy) of the bilinear field, gamma = drill_factor * G t with
  G t = A (1 - nu) / 2: zero on rigid motions, no zero-energy drill modes on a folded box.
- Mass: lumped, rho_h * area / 4 translational per node and element; no rotary inertia.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.spatial import cKDTree

from satsim.theory.mindlin_plate import MindlinPlate, isotropic_d
from satsim.theory.mindlin_plate import element_matrices as mindlin_element

#: Natural coordinates of the four corners, counter-clockwise.
CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
#: Midside nodes 5..8 of the serendipity element (edges 1-2, 2-3, 3-4, 4-1).
MIDSIDES = np.array([[0.0, -1.0], [1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
EDGES = ((0, 1), (1, 2), (2, 3), (3, 0))
_G = 1.0 / np.sqrt(3.0)
#: 2 x 2 Gauss points (xi, eta), weights 1.
GAUSS_2X2 = np.array([[-_G, -_G], [_G, -_G], [_G, _G], [-_G, _G]])
DOF_PER_NODE = 6


@dataclass(frozen=True)
class Shell:
    """Isotropic equivalent shell, given as numbers (SI).

    Attributes:
      bending: D (N m).
      poisson: nu (used for bending and membrane).
      membrane: A = E t / (1 - nu^2) (N/m).
      mass_per_area: rho_h (kg/m^2), all of the plate's mass.
      drill_factor: drilling penalty gamma / (G t); small (1e-3): it only removes zero-energy
        drill rotations, it should not stiffen anything physical.
      shear: (S_1, S_2) transverse shear stiffness (N/m) along each element's e1 and e2, or
        None for a Kirchhoff shell (DKQ).
    """

    bending: float
    poisson: float
    membrane: float
    mass_per_area: float
    drill_factor: float = 1e-3
    shear: tuple[float, float] | None = None

    def scaled(self, stiffness_factor: float) -> Shell:
        """The same shell with D, A (and S) multiplied by ``stiffness_factor`` (mass unchanged)."""
        shear = None if self.shear is None else tuple(stiffness_factor * s for s in self.shear)
        return Shell(self.bending * stiffness_factor, self.poisson,
                     self.membrane * stiffness_factor, self.mass_per_area, self.drill_factor,
                     shear)


# --------------------------------------------------------------------------- shape functions


def q4_shape(xi: float, eta: float) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear shape functions: N (4,) and dN/d(xi, eta) (2, 4)."""
    cx, cy = CORNERS[:, 0], CORNERS[:, 1]
    n = 0.25 * (1 + xi * cx) * (1 + eta * cy)
    dn = np.array([0.25 * cx * (1 + eta * cy), 0.25 * cy * (1 + xi * cx)])
    return n, dn


def q8_derivatives(xi: float, eta: float) -> np.ndarray:
    """Serendipity 8-node shape-function derivatives d/d(xi, eta), (2, 8): corners then 5..8."""
    d = np.zeros((2, 8))
    for i, (a, b) in enumerate(CORNERS):
        p, q = xi * a, eta * b
        d[0, i] = 0.25 * a * (1 + q) * (2 * p + q)
        d[1, i] = 0.25 * b * (1 + p) * (p + 2 * q)
    for k, (a, b) in enumerate(MIDSIDES):
        if a == 0.0:  # N = 1/2 (1 - xi^2)(1 + eta b)
            d[0, 4 + k] = -xi * (1 + eta * b)
            d[1, 4 + k] = 0.5 * (1 - xi**2) * b
        else:  # N = 1/2 (1 + xi a)(1 - eta^2)
            d[0, 4 + k] = 0.5 * a * (1 - eta**2)
            d[1, 4 + k] = -eta * (1 + xi * a)
    return d


def jacobian(xy: np.ndarray, xi: float, eta: float) -> tuple[np.ndarray, float]:
    """Jacobian J = d(x, y)/d(xi, eta) (2, 2; rows xi, eta) of the bilinear map, and det J."""
    _, dn = q4_shape(xi, eta)
    jac = dn @ xy
    return jac, float(np.linalg.det(jac))


def plane_elasticity(modulus: float, nu: float) -> np.ndarray:
    """(3, 3) isotropic plane-stress matrix modulus * [[1, nu, 0], [nu, 1, 0], [0, 0, (1-nu)/2]]."""
    return modulus * np.array([[1.0, nu, 0.0], [nu, 1.0, 0.0], [0.0, 0.0, 0.5 * (1 - nu)]])


# ------------------------------------------------------------------------------------ bending


def dkq_beta_matrix(xy: np.ndarray) -> np.ndarray:
    """(16, 12) map from bending DOFs to the 8 nodal values of beta_x (rows 0-7), beta_y (8-15).

    Bending DOFs per corner: (w, theta_x, theta_y). Corners: beta_x = theta_y, beta_y = -theta_x.
    Midside k of edge i-j (length l, tangent s, normal n):
    beta_s,k = -3/(2 l) (w_j - w_i) - 1/4 (beta_s,i + beta_s,j),  beta_n,k = (beta_n,i + beta_n,j)/2.

    Args:
      xy: (4, 2) corner coordinates (m) in the element plane, counter-clockwise.
    """
    g = np.zeros((16, 12))
    for i in range(4):
        g[i, 3 * i + 2] = 1.0
        g[8 + i, 3 * i + 1] = -1.0
    for k, (i, j) in enumerate(EDGES):
        d = xy[j] - xy[i]
        length = float(np.hypot(*d))
        s = d / length
        n = np.array([s[1], -s[0]])
        bi, bj = g[[i, 8 + i]], g[[j, 8 + j]]
        dw = np.zeros(12)
        dw[3 * j], dw[3 * i] = 1.0, -1.0
        beta_s = -1.5 / length * dw - 0.25 * (s @ bi + s @ bj)
        beta_n = 0.5 * (n @ bi + n @ bj)
        row = np.outer(s, beta_s) + np.outer(n, beta_n)
        g[4 + k], g[12 + k] = row[0], row[1]
    return g


def dkq_curvature_matrix(xy: np.ndarray, xi: float, eta: float) -> tuple[np.ndarray, float]:
    """(3, 12) curvature [d beta_x/dx, d beta_y/dy, d beta_x/dy + d beta_y/dx] per bending DOF
    (1/m per m or per rad) at (xi, eta), and det J."""
    jac, det = jacobian(xy, xi, eta)
    dxy = np.linalg.solve(jac, q8_derivatives(xi, eta))
    g = dkq_beta_matrix(xy)
    gx, gy = g[:8], g[8:]
    b = np.vstack([dxy[0] @ gx, dxy[1] @ gy, dxy[1] @ gx + dxy[0] @ gy])
    return b, det


def dkq_stiffness(xy: np.ndarray, bending: float, nu: float) -> np.ndarray:
    """(12, 12) DKQ bending stiffness on (w, theta_x, theta_y) per corner (N m units).

    Args:
      xy: (4, 2) corners (m). bending: D (N m). nu: Poisson ratio.
    """
    db = plane_elasticity(bending, nu)
    k = np.zeros((12, 12))
    for xi, eta in GAUSS_2X2:
        b, det = dkq_curvature_matrix(xy, xi, eta)
        k += b.T @ db @ b * det
    return k


# ----------------------------------------------------------------------------------- membrane


def qm6_stiffness(xy: np.ndarray, membrane: float, nu: float) -> np.ndarray:
    """(8, 8) QM6 membrane stiffness on (u, v) per corner (N/m).

    Incompatible modes 1 - xi^2, 1 - eta^2 in u and v, their derivatives mapped with the centre
    Jacobian J0 and scaled by det J0 / det J (Taylor, Beresford & Wilson 1976), then condensed.
    """
    dm = plane_elasticity(membrane, nu)
    jac0, det0 = jacobian(xy, 0.0, 0.0)
    k = np.zeros((12, 12))
    for xi, eta in GAUSS_2X2:
        _, dn = q4_shape(xi, eta)
        jac, det = jacobian(xy, xi, eta)
        dxy = np.linalg.solve(jac, dn)
        dinc = np.linalg.solve(jac0, np.array([[-2 * xi, 0.0], [0.0, -2 * eta]])) * det0 / det
        b = np.zeros((3, 12))
        b[0, 0:8:2], b[1, 1:8:2] = dxy[0], dxy[1]
        b[2, 0:8:2], b[2, 1:8:2] = dxy[1], dxy[0]
        b[0, 8:10], b[1, 10:12] = dinc[0], dinc[1]
        b[2, 8:10], b[2, 10:12] = dinc[1], dinc[0]
        k += b.T @ dm @ b * det
    kcc, kci, kii = k[:8, :8], k[:8, 8:], k[8:, 8:]
    return kcc - kci @ np.linalg.solve(kii, kci.T)


def drill_stiffness(xy: np.ndarray, gamma: float) -> np.ndarray:
    """(12, 12) drilling penalty on (u, v, theta_z) per corner: integral of
    gamma (theta_z - (dv/dx - du/dy) / 2)^2 over the element, 2 x 2 Gauss (gamma in N/m)."""
    k = np.zeros((12, 12))
    for xi, eta in GAUSS_2X2:
        n, dn = q4_shape(xi, eta)
        jac, det = jacobian(xy, xi, eta)
        dxy = np.linalg.solve(jac, dn)
        g = np.zeros(12)
        g[0::3], g[1::3], g[2::3] = 0.5 * dxy[1], -0.5 * dxy[0], n
        k += gamma * np.outer(g, g) * det
    return k


# ---------------------------------------------------------------------------- shell element

_MEMBRANE = np.array([[6 * i, 6 * i + 1] for i in range(4)]).ravel()
_BENDING = np.array([[6 * i + 2, 6 * i + 3, 6 * i + 4] for i in range(4)]).ravel()
_DRILL = np.array([[6 * i, 6 * i + 1, 6 * i + 5] for i in range(4)]).ravel()


def element_stiffness(xy: np.ndarray, shell: Shell) -> tuple[np.ndarray, np.ndarray]:
    """Local (24, 24) stiffness of one flat element, split as (membrane + drilling, bending).

    Args:
      xy: (4, 2) corners in the element plane (m), counter-clockwise about n.
      shell: the material numbers.

    Returns:
      (k_membrane_drill, k_bending), DOFs (u, v, w, theta_x, theta_y, theta_z) per corner.
    """
    nu = shell.poisson
    km = np.zeros((24, 24))
    km[np.ix_(_MEMBRANE, _MEMBRANE)] += qm6_stiffness(xy, shell.membrane, nu)
    gamma = shell.drill_factor * 0.5 * (1 - nu) * shell.membrane
    km[np.ix_(_DRILL, _DRILL)] += drill_stiffness(xy, gamma)
    kb = np.zeros((24, 24))
    kb[np.ix_(_BENDING, _BENDING)] = (dkq_stiffness(xy, shell.bending, nu) if shell.shear is None
                                      else mitc4_stiffness(xy, shell))
    return km, kb


#: (w, phi_1, phi_2) of satsim.theory.mindlin_plate from (w, theta_x, theta_y): the normal's
#: slopes are phi = -beta, beta_x = theta_y, beta_y = -theta_x (the DKQ convention above).
_TO_MINDLIN = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def mitc4_stiffness(xy: np.ndarray, shell: Shell) -> np.ndarray:
    """(12, 12) Mindlin bending + transverse shear stiffness on (w, theta_x, theta_y) per
    corner of a rectangular element (corners (0, 0), (a, 0), (a, b), (0, b) in its plane)."""
    a, b = xy[1, 0], xy[3, 1]
    rect = np.array([[0.0, 0.0], [a, 0.0], [a, b], [0.0, b]])
    if not np.allclose(xy, rect, atol=1e-9 * max(a, b)):
        raise ValueError("Mindlin shell elements must be rectangles")
    plate = MindlinPlate(a, b, isotropic_d(shell.bending, shell.poisson), shell.shear[0],
                         shell.shear[1], rho_h=0.0)
    k, _ = mindlin_element(plate, a, b)
    t = np.kron(np.eye(4), _TO_MINDLIN)
    return t.T @ k @ t


def quad_area(xy: np.ndarray) -> float:
    """Area (m^2) of a planar quadrilateral, corners (4, 2) counter-clockwise."""
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


# ------------------------------------------------------------------------------------ meshes


@dataclass(frozen=True)
class ShellMesh:
    """Flat quadrilaterals in 3-D.

    Attributes:
      nodes: (N, 3) coordinates (m).
      quads: (E, 4) node indices, counter-clockwise about each element's normal.
      part: (E,) part index of each element.
      part_names: name of each part.
    """

    nodes: np.ndarray
    quads: np.ndarray
    part: np.ndarray
    part_names: tuple[str, ...]

    @property
    def dof_count(self) -> int:
        return DOF_PER_NODE * len(self.nodes)


def element_frames(mesh: ShellMesh) -> np.ndarray:
    """(E, 3, 3) rotation rows (e1, e2, n): e1 along corner 1 -> 2, n = normal (right-handed)."""
    p = mesh.nodes[mesh.quads]
    e1 = p[:, 1] - p[:, 0]
    e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
    n = np.cross(p[:, 1] - p[:, 0], p[:, 3] - p[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    e2 = np.cross(n, e1)
    return np.stack([e1, e2, n], axis=1)


def local_coordinates(mesh: ShellMesh, frames: np.ndarray) -> np.ndarray:
    """(E, 4, 2) corner coordinates in each element's plane, corner 1 at the origin (m)."""
    p = mesh.nodes[mesh.quads]
    rel = p - p[:, :1]
    xy = np.einsum("eij,ekj->eki", frames[:, :2], rel)
    off_plane = np.abs(np.einsum("ej,ekj->ek", frames[:, 2], rel)).max()
    scale = np.abs(rel).max()
    if off_plane > 1e-9 * scale:
        raise ValueError(f"warped element: corner {off_plane:.3g} m off its plane")
    return xy


def element_dofs(mesh: ShellMesh) -> np.ndarray:
    """(E, 24) global DOF indices of each element (node-major, 6 per node)."""
    return (DOF_PER_NODE * mesh.quads[:, :, None] + np.arange(DOF_PER_NODE)).reshape(-1, 24)


def _block_rotation(frames: np.ndarray) -> np.ndarray:
    """(E, 24, 24) local <- global DOF rotation (the frame on each node's translations and
    rotations)."""
    t = np.zeros((len(frames), 24, 24))
    for b in range(8):
        t[:, 3 * b:3 * b + 3, 3 * b:3 * b + 3] = frames
    return t


@dataclass(frozen=True)
class ShellMatrices:
    """Assembled matrices of a shell mesh (global DOFs, SI).

    Attributes:
      membrane: membrane + drilling stiffness (ndof, ndof), N/m.
      bending: bending stiffness (ndof, ndof); the stiffness is membrane + bending.
      mass: (ndof,) lumped diagonal mass (kg on translations, 0 on rotations).
      part_mass: (n_parts, ndof) the diagonal mass each part contributes.
    """

    membrane: sp.csr_matrix
    bending: sp.csr_matrix
    mass: np.ndarray
    part_mass: np.ndarray

    @property
    def stiffness(self) -> sp.csr_matrix:
        return (self.membrane + self.bending).tocsr()


def _local_matrices(xy: np.ndarray, shell: Shell) -> tuple[np.ndarray, np.ndarray]:
    """Element matrices for every element, computed once per distinct element shape."""
    key = np.round(xy / max(np.abs(xy).max(), 1e-300), 9)
    uniq, inverse = np.unique(key.reshape(len(xy), -1), axis=0, return_inverse=True)
    first = np.array([np.flatnonzero(inverse.ravel() == u)[0] for u in range(len(uniq))])
    km_u, kb_u = zip(*(element_stiffness(xy[e], shell) for e in first))
    inv = inverse.ravel()
    return np.asarray(km_u)[inv], np.asarray(kb_u)[inv]


def _sparse(values: np.ndarray, dofs: np.ndarray, ndof: int) -> sp.csr_matrix:
    rows = np.repeat(dofs, 24, axis=1).ravel()
    cols = np.tile(dofs, (1, 24)).ravel()
    return sp.coo_matrix((values.ravel(), (rows, cols)), shape=(ndof, ndof)).tocsr()


def assemble(mesh: ShellMesh, shell: Shell,
             part_shells: dict[str, Shell] | None = None) -> ShellMatrices:
    """Global sparse stiffness (membrane + drilling, bending) and lumped mass of a mesh.

    ``part_shells``: {part name: shell} for parts whose stiffness differs from ``shell`` (e.g.
    their shear axes turned); the mass is ``shell``'s everywhere."""
    frames = element_frames(mesh)
    xy = local_coordinates(mesh, frames)
    km, kb = _local_matrices(xy, shell)
    for name, other in (part_shells or {}).items():
        sel = mesh.part == mesh.part_names.index(name)
        if other != shell and sel.any():
            km[sel], kb[sel] = _local_matrices(xy[sel], other)
    t = _block_rotation(frames)
    tt = t.transpose(0, 2, 1)
    km_g, kb_g = tt @ km @ t, tt @ kb @ t
    dofs = element_dofs(mesh)
    ndof = mesh.dof_count
    area = np.array([quad_area(c) for c in xy])
    node_mass = np.repeat((shell.mass_per_area * area / 4.0)[:, None], 4, axis=1)
    part_mass = np.zeros((len(mesh.part_names), ndof))
    for axis in range(3):
        np.add.at(part_mass, (np.repeat(mesh.part[:, None], 4, axis=1),
                              DOF_PER_NODE * mesh.quads + axis), node_mass)
    return ShellMatrices(membrane=_sparse(km_g, dofs, ndof), bending=_sparse(kb_g, dofs, ndof),
                         mass=part_mass.sum(axis=0), part_mass=part_mass)


# ---------------------------------------------------------------------- point interpolation

#: Monomials of the 12-term ACM (Adini-Clough-Melosh) rectangle: 1, x, y, x^2, xy, y^2, x^3,
#: x^2 y, x y^2, y^3, x^3 y, x y^3 (exponent pairs).
_ACM = ((0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2), (3, 0), (2, 1), (1, 2), (0, 3),
        (3, 1), (1, 3))


def _monomials(x: float, y: float, dx: int = 0, dy: int = 0) -> np.ndarray:
    out = np.zeros(len(_ACM))
    for m, (px, py) in enumerate(_ACM):
        if px >= dx and py >= dy:
            cx = np.prod(np.arange(px, px - dx, -1)) if dx else 1.0
            cy = np.prod(np.arange(py, py - dy, -1)) if dy else 1.0
            out[m] = cx * cy * x ** (px - dx) * y ** (py - dy)
    return out


def acm_deflection_row(a: float, b: float, x: float, y: float) -> np.ndarray:
    """(12,) w at (x, y) of an a x b rectangle [0, a] x [0, b] per bending DOF (w, theta_x,
    theta_y) of corners (0,0), (a,0), (a,b), (0,b); theta_x = dw/dy, theta_y = -dw/dx.

    On each edge this is the cubic Hermite of w and its tangential slope (the DKQ edge
    assumption); inside, the ACM plate polynomial.
    """
    corners = ((0.0, 0.0), (a, 0.0), (a, b), (0.0, b))
    p = np.vstack([row for cx, cy in corners for row in
                   (_monomials(cx, cy), _monomials(cx, cy, dy=1), -_monomials(cx, cy, dx=1))])
    return np.linalg.solve(p.T, _monomials(x, y))


def point_translation(mesh: ShellMesh, element: int, point: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Global translation (3,) at a point of a rectangular element as N @ q[dofs].

    In-plane components bilinear, normal deflection by the ACM polynomial (cubic Hermite on the
    edges), from the element's 24 DOFs.

    Args:
      mesh: the mesh. element: element index. point: (3,) world point on the element (m).

    Returns:
      (dofs (24,), N (3, 24)).
    """
    frames = element_frames(mesh)[element:element + 1]
    xy = local_coordinates(ShellMesh(mesh.nodes, mesh.quads[element:element + 1],
                                     mesh.part[element:element + 1], mesh.part_names), frames)[0]
    frame = frames[0]
    a, b = xy[1, 0], xy[3, 1]
    expected = np.array([[0.0, 0.0], [a, 0.0], [a, b], [0.0, b]])
    if not np.allclose(xy, expected, atol=1e-9 * max(a, b)):
        raise ValueError("point_translation needs a rectangular element")
    local = frame @ (np.asarray(point, float) - mesh.nodes[mesh.quads[element, 0]])
    x, y = local[0], local[1]
    s, t = x / a, y / b
    bilinear = np.array([(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t])
    n_local = np.zeros((3, 24))
    n_local[0, 0::6] = bilinear
    n_local[1, 1::6] = bilinear
    n_local[2, _BENDING] = acm_deflection_row(a, b, x, y)
    rot = _block_rotation(frames)[0]
    return element_dofs(mesh)[element], frame.T @ n_local @ rot


def locate(mesh: ShellMesh, part: int, point: np.ndarray, tol: float = 1e-9) -> int:
    """Index of an element of ``part`` whose rectangle contains ``point`` (within tol * size)."""
    elems = np.flatnonzero(mesh.part == part)
    p = mesh.nodes[mesh.quads[elems]]
    lo, hi = p.min(axis=1), p.max(axis=1)
    size = float((hi - lo).max())
    inside = np.all((point >= lo - tol * size) & (point <= hi + tol * size), axis=1)
    if not inside.any():
        raise ValueError(f"point {point} is on no element of part {mesh.part_names[part]}")
    return int(elems[np.flatnonzero(inside)[0]])


def grid_mesh(origin, edge1, edge2, n1: int, n2: int, name: str) -> ShellMesh:
    """A flat parallelogram origin + s edge1 + t edge2 (s, t in [0, 1]) as n1 x n2 quads.

    Args:
      origin, edge1, edge2: (3,) m. n1, n2: elements along edge1, edge2. name: the part name.

    Returns:
      One-part mesh; element normals along edge1 x edge2.
    """
    o, e1, e2 = (np.asarray(v, float) for v in (origin, edge1, edge2))
    s, t = np.meshgrid(np.arange(n1 + 1) / n1, np.arange(n2 + 1) / n2, indexing="ij")
    nodes = o + s.reshape(-1, 1) * e1 + t.reshape(-1, 1) * e2
    idx = np.arange((n1 + 1) * (n2 + 1)).reshape(n1 + 1, n2 + 1)
    quads = np.stack([idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]], axis=-1)
    quads = quads.reshape(-1, 4)
    return ShellMesh(nodes, quads, np.zeros(len(quads), int), (name,))


def merge(meshes: list[ShellMesh], groups: list[int] | None = None, tol: float = 1e-9
          ) -> ShellMesh:
    """Join meshes into one, sharing nodes that coincide (within tol * size) and belong to
    meshes of the same merge group (default: all in one group); one part per input part."""
    groups = [0] * len(meshes) if groups is None else list(groups)
    allnodes = np.vstack([m.nodes for m in meshes])
    owner = np.concatenate([[g] * len(m.nodes) for m, g in zip(meshes, groups)])
    size = float(np.ptp(allnodes, axis=0).max())
    label = np.arange(len(allnodes))
    for i, j in sorted(cKDTree(allnodes).query_pairs(tol * size)):
        if owner[i] == owner[j]:
            label[label == label[j]] = label[i]
    uniq, new = np.unique(label, return_inverse=True)
    nodes = allnodes[uniq]
    offsets = np.cumsum([0] + [len(m.nodes) for m in meshes])
    quads = np.vstack([new[o + m.quads] for o, m in zip(offsets, meshes)])
    counts = np.cumsum([0] + [len(m.part_names) for m in meshes])
    part = np.concatenate([m.part + c for m, c in zip(meshes, counts)])
    names = tuple(n for m in meshes for n in m.part_names)
    return ShellMesh(nodes, quads, part, names)


def node_dofs(nodes: np.ndarray, components=range(DOF_PER_NODE)) -> np.ndarray:
    """Global DOF indices of ``components`` (0-5: u, v, w, rx, ry, rz in world axes) of nodes."""
    return (DOF_PER_NODE * np.asarray(nodes)[:, None] + np.asarray(list(components))).ravel()
