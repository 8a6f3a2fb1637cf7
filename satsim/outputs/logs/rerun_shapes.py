"""How the model is drawn in Rerun: geoms as archetypes, flex cells, mesh normals and
displacement colours."""

from __future__ import annotations

import mujoco
import numpy as np

from satsim.outputs.logs.common import entity_path
from satsim.outputs.logs.model import ModelInfo, object_name


def rgba8(rgba) -> np.ndarray:
    """MuJoCo rgba (0..1) -> uint8 (0..255)."""
    return np.clip(np.round(np.asarray(rgba, dtype=float) * 255), 0, 255).astype(np.uint8)


def _xyzw(wxyz) -> list[float]:
    w, x, y, z = (float(v) for v in wxyz)
    return [x, y, z, w]


def _geom_archetype(rr, m: mujoco.MjModel, g: int):
    """A Rerun archetype drawing geom g in its body's frame, or None (planes, meshes, ...)."""
    kind = m.geom_type[g]
    size = np.asarray(m.geom_size[g], dtype=float)
    pose = {"centers": [m.geom_pos[g].tolist()],
            "quaternions": [rr.Quaternion(xyzw=_xyzw(m.geom_quat[g]))],
            "colors": [rgba8(m.geom_rgba[g])], "fill_mode": "solid"}
    T = mujoco.mjtGeom
    if kind == T.mjGEOM_BOX:
        return rr.Boxes3D(half_sizes=[size.tolist()], **pose)
    if kind == T.mjGEOM_CYLINDER:
        return rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], **pose)
    if kind == T.mjGEOM_SPHERE:
        return rr.Ellipsoids3D(half_sizes=[[size[0]] * 3], **pose)
    if kind == T.mjGEOM_ELLIPSOID:
        return rr.Ellipsoids3D(half_sizes=[size.tolist()], **pose)
    if kind == T.mjGEOM_CAPSULE:
        q = np.asarray(m.geom_quat[g], dtype=float)
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, q)
        start = m.geom_pos[g] - mat.reshape(3, 3)[:, 2] * size[1]
        return rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]],
                             translations=[start.tolist()],
                             quaternions=pose["quaternions"], colors=pose["colors"])
    return None


def log_geometry(rr, rec, info: ModelInfo, start_s: float) -> None:
    """Shapes of the world's geoms and of each body in its frame, flex cells (at start_s)."""
    m = info.model
    rec.set_time("time", duration=start_s)
    for g in np.flatnonzero(m.geom_bodyid == 0):
        arch = _geom_archetype(rr, m, int(g))
        if arch is not None:
            rec.log(entity_path("world/ground",
                                object_name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g), "geom")), arch)
    for b, bname in zip(info.bodies, info.body_names):
        geoms = np.flatnonzero(m.geom_bodyid == b)
        for g in geoms:
            arch = _geom_archetype(rr, m, int(g))
            if arch is not None:
                rec.log(entity_path("world/bodies", bname,
                                    object_name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g), "geom")), arch)
        if not len(geoms):
            rec.log(entity_path("world/bodies", bname, "origin"),
                    rr.Points3D([[0.0, 0.0, 0.0]], radii=[0.01 * info.extent]))
    for f in info.flexes:
        color = rgba8(f.rgba)
        p = entity_path("world/flex", f.name)
        if f.dim == 1:
            rec.log(p, rr.LineStrips3D.from_fields(colors=[color]))
        else:
            rec.log(p, rr.Mesh3D.from_fields(triangle_indices=f.cells,
                                             face_rendering="DoubleSided"))
    rec.reset_time()


def displacement_colors(disp: np.ndarray, base: np.ndarray) -> np.ndarray:
    """(n x nv) displacement magnitudes -> (n x nv x 4) colours from ``base`` (still) to red
    (the largest displacement of these frames)."""
    top = float(np.max(disp, initial=0.0))
    s = (disp / top if top > 0 else np.zeros_like(disp)).astype(np.float32)[..., None]
    base = np.asarray(base, dtype=np.float32)
    hot = np.array([230.0, 40.0, 30.0, 255.0], dtype=np.float32)
    return (base + s * (hot - base) + 0.5).astype(np.uint8)


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted unit vertex normals (n x nv x 3, float32) of a triangle mesh per frame.

    Args:
      positions: (n x nv x 3) vertex positions; triangles: (k x 3) vertex ids.
    """
    import scipy.sparse

    n, nv, _ = positions.shape
    tri = np.asarray(triangles, dtype=np.int64)
    k = len(tri)
    by_vertex = np.ascontiguousarray(positions.transpose(1, 0, 2), dtype=np.float32)
    a, b, c = (by_vertex[tri[:, i]] for i in range(3))  # (k x n x 3) each
    u, v = b - a, c - a
    face = np.empty_like(u)  # u x v: length = twice the triangle's area
    face[..., 0] = u[..., 1] * v[..., 2] - u[..., 2] * v[..., 1]
    face[..., 1] = u[..., 2] * v[..., 0] - u[..., 0] * v[..., 2]
    face[..., 2] = u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]
    incidence = scipy.sparse.csr_matrix(
        (np.ones(3 * k, dtype=np.float32), (tri.ravel(), np.repeat(np.arange(k), 3))),
        shape=(nv, k))
    out = np.asarray(incidence @ face.reshape(k, 3 * n)).reshape(nv, n, 3).transpose(1, 0, 2)
    norm = np.sqrt(np.einsum("ijk,ijk->ij", out, out))[..., None]
    return np.divide(out, norm, out=np.zeros_like(out), where=norm > 0)
