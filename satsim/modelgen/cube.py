"""MJCF for the cube satellite: six flat shells joined at their edges, flywheel units inside.

Frame: y up (the bottom plate's normal, the paper's Y); the box spans [0, L]^3. Each plate's
membrane is its own flat flex (a folded flex is at rest only from MuJoCo 4.2 on); the bending
energy of the whole box is satsim's rotation-free Kirchhoff triangle (satsim.modelgen.bending)
as fixed tendons on the vertex slide joints. A rigid edge shares its vertices between the two
plates (translations shared), and the bending model carries the edge rotation across the fold
(the slope of the triangle beyond the fold, mapped through the common rotation about the
edge): the joint carries moment. An elastic bottom keeps its own edge vertices (free edges on
both sides); only the paper's spring-dashpots (fixed tendons along world axes between the
bottom plate's and the side plate's displacement at evenly spaced perimeter points,
interpolated between the edge vertices around each) connect it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from satsim.errors import ScenarioError
from satsim.modelgen import laminate as lam
from satsim.modelgen import mindlin
from satsim.modelgen.bending import BendingTerm, bending_terms, plate_d_matrix
from satsim.modelgen.box_mesh import FACES, BoxMesh, box_mesh, face_point, point_weights
from satsim.modelgen.isolator import AXES, Parts, add_isolator, isolator_geometry, new_parts
from satsim.modelgen.mjcf import fmt, to_text
from satsim.modelgen.payload import BODY as PAYLOAD_BODY
from satsim.modelgen.payload import (
    Carrier,
    PayloadGeometry,
    add_mount_springs,
    add_payload_body,
    payload_outputs,
)
from satsim.modelgen.plate import damping_coefficient
from satsim.modelgen.shell import add_bending_tendons, add_membrane_flex
from satsim.modelgen.types import GeneratedModel, OutputSpec, Report, SensorTerm
from satsim.scenario.schema import Analysis, BottomJoint, Cube, CubeModel, Payload

SENSOR_FACES = {"top": "top", "side": "side_x1"}
_AXIS_VEC = {"x": "1 0 0", "y": "0 1 0", "z": "0 0 1"}


def vertex_body(i: int) -> str:
    return f"v{i}"


def perimeter_vertices(mesh: BoxMesh, face: str, L: float) -> tuple[np.ndarray, np.ndarray]:
    """Edge vertices of a face in order around its perimeter, and their arc length (m)."""
    _, _, ua, va = FACES[face]
    ids = mesh.face_edge[face]
    p = mesh.points[ids][:, [ua, va]]
    # Arc length counter-clockwise from (0, 0): bottom, right, top, left sides.
    s = np.where(p[:, 1] <= 1e-9 * L, p[:, 0],
        np.where(p[:, 0] >= L * (1 - 1e-9), L + p[:, 1],
        np.where(p[:, 1] >= L * (1 - 1e-9), 3 * L - p[:, 0], 4 * L - p[:, 1])))
    order = np.argsort(s)
    return ids[order], s[order]


def spread(ids: np.ndarray, s: np.ndarray, count: int, perimeter: float
           ) -> list[tuple[tuple[int, float], ...]]:
    """``count`` points evenly by arc length around the perimeter (point k at (k + 1/2) P /
    count), each as the perimeter vertices bracketing it with linear interpolation weights,
    ((vertex, weight), ...): the point itself, not the nearest vertex (snapping moves a
    point by up to half a cell and doubles some vertices' springs: the elastic cube's
    spring-led modes 1-9 were up to 1.3 % off at 12 cells with snapped points, 0.4 % with
    interpolated ones, docs/cube.md).

    Args:
      ids: (n,) perimeter vertices in order of ``s``; s: (n,) their arc length from 0 (m);
      count: points; perimeter: P (m).
    """
    targets = (np.arange(count) + 0.5) * perimeter / count
    s_ext = np.append(s, perimeter)  # close the loop: after the last vertex comes the first
    ids_ext = np.append(ids, ids[0])
    out = []
    for t in targets:
        j = int(np.clip(np.searchsorted(s_ext, t, side="right") - 1, 0, len(s) - 1))
        w = (t - s_ext[j]) / (s_ext[j + 1] - s_ext[j])
        pair = ((int(ids_ext[j]), 1.0 - w), (int(ids_ext[j + 1]), w))
        out.append(tuple((v, c) for v, c in pair if c > 1e-9))
    return out


def face_normal(face: str) -> np.ndarray:
    """(3,) outward unit normal of a box face."""
    fixed, value, _, _ = FACES[face]
    n = np.zeros(3)
    n[fixed] = 1.0 if value > 0.5 else -1.0
    return n


def box_bending(mesh: BoxMesh, shell: lam.EquivalentShell, *,
                pinned: frozenset[int] = frozenset()):
    """Rank-one bending terms of all faces of the box (folds included)."""
    faces = list(mesh.faces)
    triangles = np.vstack([mesh.faces[f] for f in faces])
    normals = np.vstack([np.tile(face_normal(f), (len(mesh.faces[f]), 1)) for f in faces])
    pin = np.zeros(len(mesh.points), bool)
    pin[list(pinned)] = True
    return bending_terms(mesh.points, triangles, bending=shell.bending, poisson=shell.poisson,
                         normals=normals, pinned=pin)


#: Term axes of a box vertex's hinge joints about world x, y, z (shell._AXES).
HINGE_AXES = (5, 6, 7)


def box_hinges(mesh: BoxMesh) -> dict[int, tuple[int, ...]]:
    """{vertex: world axes of its rotation joints}: a vertex on one face turns about that
    face's two in-plane axes (no drilling joint); a fold vertex about all three (its rotation
    is shared by the faces that meet there)."""
    faces_of: dict[int, list[str]] = {}
    for face, ids in mesh.face_vertices.items():
        for i in ids:
            faces_of.setdefault(int(i), []).append(face)
    out = {}
    for i, faces in faces_of.items():
        _, _, ra, ca = FACES[faces[0]]
        out[i] = tuple(sorted((ra, ca))) if len(faces) == 1 else (0, 1, 2)
    return out


def face_shear(ribbon: dict[str, str], s_ribbon: float, s_across: float
               ) -> dict[str, tuple[float, float]]:
    """{face: (S_u, S_v)}: transverse shear stiffness (N/m) along each face's row axis u and
    column axis v (box_mesh.FACES), given the world axis ('x', 'y' or 'z') of each face's
    ribbon and the laminate's stiffness along (``s_ribbon``) and across (``s_across``) it.

    Raises:
      ValueError: a ribbon axis that is not in its face's plane.
    """
    out = {}
    for face, (_, _, ra, ca) in FACES.items():
        axis = "xyz".index(ribbon[face])
        if axis not in (ra, ca):
            raise ValueError(f"ribbon.{face}: {ribbon[face]!r} is not in the face's plane")
        out[face] = (s_ribbon, s_across) if axis == ra else (s_across, s_ribbon)
    return out


def box_mindlin(mesh: BoxMesh, shell: lam.EquivalentShell,
                shear: dict[str, tuple[float, float]]) -> list[BendingTerm]:
    """Rank-one terms of the box's bending and core shear (Mindlin triangles per face,
    satsim.modelgen.mindlin), on the vertices' slides and hinges: the face's deflection is the
    slide along its normal, its slopes phi_u = -theta . (n x e_u) of the vertex rotation theta
    (the normal tilts by theta x n). ``shear``: {face: (S_u, S_v)} (:func:`face_shear`)."""
    D = plate_d_matrix(shell.bending, shell.poisson)
    out = []
    for face, tri in mesh.faces.items():
        fixed, _, ra, ca = FACES[face]
        n = face_normal(face)
        # element DOF (w, phi_u, phi_v) of a vertex -> (term axis, sign)
        maps = [(fixed, float(n[fixed]))]
        for e_axis in (ra, ca):
            e = np.zeros(3)
            e[e_axis] = 1.0
            c = -np.cross(n, e)  # phi = theta . c
            axis = int(np.argmax(np.abs(c)))
            maps.append((HINGE_AXES[axis], float(c[axis])))
        uv = mesh.points[:, [ra, ca]]
        axes = np.tile([a for a, _ in maps], 3)
        signs = np.tile([s for _, s in maps], 3)
        for t in tri:
            out += mindlin.triangle_terms(uv[t], D, *shear[face], np.repeat(t, 3), axes, signs)
    return out


def add_box_faces(parts, mesh: BoxMesh, L: float, *, shell: lam.EquivalentShell, beta: float,
                  radius: float, pinned: frozenset[int] = frozenset(),
                  carrier: Carrier | None = None,
                  native_bending: bool = False,
                  shear: dict[str, tuple[float, float]] | None = None,
                  rotary: float = 0.0) -> dict[int, ET.Element]:
    """Vertex bodies (point masses on x/y/z slides), one membrane flex per face, the box's
    bending tendons. Vertices in ``pinned`` are held by the world; those of ``carrier``
    are child bodies of its rigid body, without joints of their own (a rigid payload's
    mounts). Returns {vertex: body}.

    ``native_bending`` (comparisons only: bench/native_bending.py, docs/flex_bending.md):
    MuJoCo's own 2D flex bending (4.2's CR1) instead of the tendons, one folded flex per set
    of faces that share vertices (the whole box, or the bottom and the other five), at rest
    folded (4.2 stores a rest dihedral angle per edge), flex damping beta on all of it.

    ``shear``: {face: (S_u, S_v)} N/m for Mindlin faces (:func:`box_mindlin`) instead of the
    Kirchhoff tendons; each vertex gets hinge joints (:func:`box_hinges`) with ``rotary`` (kg, per area)
    times its area as their inertia."""
    if shear is not None and (pinned or carrier is not None):
        raise ValueError("shear: no pinned or carried vertices (a rigid payload's mounts)")
    hinges = box_hinges(mesh) if shear is not None else {}
    rho_h = mesh.mass.sum() / (len(mesh.faces) * L * L)
    bodies: dict[int, ET.Element] = {}
    carried = carrier.vertices if carrier is not None else frozenset()
    h = mesh.cell
    for i, p in enumerate(mesh.points):
        if i in pinned:
            continue
        if i in carried:
            body = ET.SubElement(carrier.body, "body", name=vertex_body(i),
                                 pos=fmt(p - carrier.origin))
        else:
            body = ET.SubElement(parts.worldbody, "body", name=vertex_body(i), pos=fmt(p))
        m = float(mesh.mass[i])
        # point masses: the rotational inertia enters only with the hinges (then the section's)
        inertia = 0.4 * m * (0.25 * h) ** 2 if not hinges else rotary * m / rho_h
        ET.SubElement(body, "inertial", pos="0 0 0", mass=fmt(m), diaginertia=fmt([inertia] * 3))
        for axis, vec in _AXIS_VEC.items() if i not in carried else ():
            ET.SubElement(body, "joint", name=f"v{i}_{axis}", type="slide", axis=vec)
        for a in hinges.get(i, ()):
            ET.SubElement(body, "joint", name=f"v{i}_r{'xyz'[a]}", type="hinge",
                          axis=_AXIS_VEC["xyz"[a]])
        bodies[i] = body
    deformable = ET.SubElement(parts.root, "deformable")
    if native_bending:
        if pinned or carried:
            raise ValueError("native_bending: no pinned or carried vertices")
        for group, faces in enumerate(_connected_faces(mesh)):
            tri = np.vstack([mesh.faces[f] for f in faces])
            ids = np.unique(tri)
            local = {int(g): k for k, g in enumerate(ids)}
            add_membrane_flex(deformable, f"shell{group}",
                              bodies=[vertex_body(int(i)) for i in ids],
                              vertex=["0 0 0"] * len(ids),
                              triangles=np.vectorize(local.get)(tri), shell=shell,
                              radius=radius, rgba="0.75 0.72 0.6 1", flex_bending_beta=beta)
        return bodies
    for face, tri in mesh.faces.items():
        ids = mesh.face_vertices[face]
        local = {int(g): k for k, g in enumerate(ids)}
        names = ["world" if int(i) in pinned else vertex_body(int(i)) for i in ids]
        coords = [fmt(mesh.points[int(i)]) if int(i) in pinned else "0 0 0" for i in ids]
        add_membrane_flex(deformable, face, bodies=names, vertex=coords,
                          triangles=np.vectorize(local.get)(tri), shell=shell, radius=radius,
                          rgba="0.75 0.72 0.6 1" if face != "bottom" else "0.6 0.7 0.8 1")

    def joint(v: int, axis: str) -> str | list[tuple[str, float]]:
        if v in carried:
            return carrier.joints(mesh.points[v], axis)
        return f"v{v}_{axis}"

    terms = (box_mindlin(mesh, shell, shear) if shear is not None
             else box_bending(mesh, shell, pinned=pinned))
    add_bending_tendons(parts.tendon, terms, joint=joint, beta=beta)
    return bodies


def _connected_faces(mesh: BoxMesh) -> list[list[str]]:
    """The faces in groups that share vertices (a rigid edge shares its vertices)."""
    groups: list[tuple[list[str], set[int]]] = []
    for face, ids in mesh.face_vertices.items():
        verts = {int(i) for i in ids}
        touching = [g for g in groups if g[1] & verts]
        merged = ([face] + [f for g in touching for f in g[0]],
                  verts.union(*(g[1] for g in touching)))
        groups = [g for g in groups if g not in touching] + [merged]
    return [g[0] for g in groups]


def vertex_picker(mesh: BoxMesh, candidates: np.ndarray):
    """A function ``point (3,) -> vertex``: the ``candidates`` vertex nearest ``point`` not
    yet taken by an earlier call (within one cell; on a coarse mesh the nearest, shared)."""
    used: set[int] = set()

    def pick(point: np.ndarray) -> int:
        dist = np.linalg.norm(mesh.points[candidates] - point, axis=1)
        order = np.argsort(dist)
        v = next((int(candidates[k]) for k in order
                  if int(candidates[k]) not in used and dist[k] <= mesh.cell),
                 int(candidates[order[0]]))
        used.add(v)
        return v

    return pick


def vertex_anchor(mesh: BoxMesh, bodies: dict[int, ET.Element], candidates: np.ndarray):
    """A function ``(point (3,), sites {name: world point (3,)}) -> vertex`` that puts the
    sites on the body of the vertex ``vertex_picker`` picks for ``point``. The sites move
    rigidly with that vertex, so what attaches there loads the shell at that one vertex."""
    pick = vertex_picker(mesh, candidates)

    def anchor(point: np.ndarray, sites: dict[str, np.ndarray]) -> int:
        v = pick(point)
        for name, p in sites.items():
            ET.SubElement(bodies[v], "site", name=name, pos=fmt(p - mesh.points[v]), size="0.006")
        return v

    return anchor


def _cube_shell(cube: Cube) -> lam.EquivalentShell:
    """The cube laminate's equivalent shell, its plate mass checked against the laminate's."""
    L = cube.size
    try:
        shell = lam.equivalent_shell(cube.laminate)
        lam.nonstructural_mass_per_area(cube.laminate, cube.plate_mass, L * L)
    except ValueError as err:
        raise ScenarioError(f"model.cube: {err}") from None
    return shell


def _add_payload(parts: Parts, payload: Payload | None, mesh: BoxMesh, L: float
                 ) -> tuple[Carrier | None, PayloadGeometry | None]:
    """The payload body, if any; (its carrier if its mounts are rigid, its geometry)."""
    if payload is None:
        return None, None
    top_free = np.setdiff1d(mesh.face_vertices["top"], mesh.face_edge["top"])
    body, payload_geo = add_payload_body(parts, payload, L)
    carrier = None
    if payload.mounts.rigid:
        pick = vertex_picker(mesh, top_free)
        carrier = Carrier(body, payload_geo.com, frozenset(pick(p) for p in payload_geo.mounts))
    return carrier, payload_geo


def _cube_shear(cube: Cube, carrier: Carrier | None
                ) -> tuple[dict[str, tuple[float, float]] | None, tuple[float, float] | None]:
    """({face: (S_u, S_v)}, (S along, S across the ribbon)) for ``first_order``, else Nones."""
    if cube.shear != "first_order":
        return None, None
    if carrier is not None:
        raise ScenarioError("model.cube.shear: first_order is not offered with a rigid "
                            "payload (payload.mounts.rigid); use spring mounts")
    s_r, s_a = lam.transverse_shear_stiffness(cube.laminate)  # along, across the ribbon
    return face_shear(cube.ribbon.model_dump(), s_r, s_a), (s_r, s_a)


def _check_wheel_position(model: CubeModel, u: int, reach: float) -> None:
    """Raise ScenarioError where wheel unit ``u``'s isolator base leaves the bottom plate or
    overlaps an earlier unit's."""
    L = model.cube.size
    unit = model.wheels[u]
    x, z = unit.position[0] * L, unit.position[1] * L
    if not (reach < x < L - reach and reach < z < L - reach):
        raise ScenarioError(
            f"model.wheels[{u}].position: {unit.position} puts the isolator base (radius "
            f"{reach:g} m) off the {L:g} m bottom plate")
    for w in range(u):
        other = model.wheels[w].position
        gap = np.hypot((other[0] - unit.position[0]) * L, (other[1] - unit.position[1]) * L)
        if gap < 2 * reach:
            raise ScenarioError(
                f"model.wheels[{u}].position: overlaps wheels[{w}] ({gap:.3g} m apart, "
                f"need >= {2 * reach:.3g} m)")


def _add_wheel_units(parts: Parts, model: CubeModel, mesh: BoxMesh,
                     bodies: dict[int, ET.Element], elastic: bool) -> dict[str, float]:
    """Wheel units on the bottom plate, their bases on its vertices; returns the input pattern."""
    L = model.cube.size
    bottom = mesh.face_vertices["bottom"]
    bottom_free = np.setdiff1d(bottom, mesh.face_edge["bottom"]) if not elastic else bottom
    on_bottom = vertex_anchor(mesh, bodies, bottom_free)
    inputs: dict[str, float] = {}
    for u, unit in enumerate(model.wheels):
        x, z = unit.position[0] * L, unit.position[1] * L
        geo = isolator_geometry(model.isolator, unit.flywheel)
        reach = float(np.max(np.linalg.norm(geo.base[:, [0, 2]], axis=1)))
        _check_wheel_position(model, u, reach)

        def base_site(i: int, point: np.ndarray, _u=u) -> str:
            sname = f"w{_u}_leg{i}_base"
            on_bottom(point, {sname: point})
            return sname

        add_isolator(parts, model.isolator, unit.flywheel, origin=np.array([x, 0.0, z]),
                     base_site=base_site, prefix=f"w{u}_")
        for axis in AXES:
            inputs[f"w{u}_drive_{axis}"] = 1.0
    return inputs


def _add_centre_sensors(parts: Parts, mesh: BoxMesh, bodies: dict[int, ET.Element], L: float
                        ) -> tuple[list[OutputSpec], list[Report]]:
    """Accelerometers at the top and side plate centres; their outputs and reports."""
    outputs, reports = [], []
    for sensor, face in SENSOR_FACES.items():
        # The plate centre: its vertex, or the vertices of the triangle holding it with their
        # barycentric weights (the plates are linear between vertices).
        weights = point_weights(mesh, face, face_point(face, np.array([L / 2]),
                                                       np.array([L / 2]), L)[0])
        accels = []
        for k, (v, w) in enumerate(sorted(weights.items())):
            sname = f"{sensor}_center" if k == 0 else f"{sensor}_center{k}"
            ET.SubElement(bodies[v], "site", name=sname, size=fmt(0.01))
            ET.SubElement(parts.sensor, "accelerometer", name=f"{sname}_acc", site=sname)
            accels.append((f"{sname}_acc", w))
        comps = []
        for c, axis in enumerate(AXES):
            outputs.append(OutputSpec(f"accel_{sensor}_{axis}", "m/s^2/N",
                                      tuple(SensorTerm(acc, c, w) for acc, w in accels),
                                      f"acceleration at the {face} plate centre, {axis}"))
            comps.append(f"accel_{sensor}_{axis}")
        reports.append(Report(f"accel_{sensor}", "all_wheels", tuple(comps), "m/s^2/N",
                              f"resultant acceleration at the {face} plate centre per N"))
        reports += [Report(f"accel_{sensor}_{axis}", "all_wheels", (f"accel_{sensor}_{axis}",),
                           "m/s^2/N", f"{axis} acceleration at the {face} plate centre per N")
                    for axis in AXES]
    return outputs, reports


def _cube_groups(mesh: BoxMesh, model: CubeModel) -> dict[str, tuple[str, ...]]:
    """Body groups: each face's vertices, the wheel units' platforms and wheels."""
    groups = {face: tuple(vertex_body(int(i)) for i in ids)
              for face, ids in mesh.face_vertices.items()}
    groups["wheel units"] = tuple(f"w{u}_{b}" for u in range(len(model.wheels))
                                  for b in ("platform", "wheel"))
    return groups


def _cube_notes(cube: Cube, mesh: BoxMesh, stiffness: tuple[float, float] | None,
                payload: Payload | None, carrier: Carrier | None,
                payload_geo: PayloadGeometry | None) -> dict[str, str]:
    """The generated model's notes: mesh, joints, shear and payload."""
    notes = {"mesh": f"{len(mesh.points)} vertices, nv = {3 * len(mesh.points)} + wheel units, "
                     f"segments (x, y, z) {mesh.counts}, mean cell {mesh.cell:.4g} m",
             "joints": f"bottom edges {cube.bottom_joint}; folds carry moment through the "
                       f"bending model"}
    if stiffness is not None:
        s_r, s_a = stiffness
        axes = ", ".join(f"{f} {a}" for f, a in cube.ribbon.model_dump().items())
        notes["shear"] = (f"first order (Mindlin faces, rotations shared at folds): S = "
                          f"{s_r:.6g} N/m along the ribbon, {s_a:.6g} N/m across; ribbon along "
                          f"{axes}; rotary inertia {cube.rotary_inertia_scale:g} x the laminate's "
                          f"(docs/cube.md)")
    if payload is not None:
        kind = ("rigid: its mount vertices are child bodies of the payload" if carrier else
                f"{payload.mounts.stiffness:g} N/m, {payload.mounts.damping or 0.0:g} N s/m per "
                f"mount and axis")
        notes["payload"] = (f"{payload.mass:g} kg, mass centre {fmt(payload_geo.com)} m, "
                            f"{payload.mounts.count} mounts at {payload.mounts.radius:g} m, {kind}")
    return notes


def cube_mjcf(model: CubeModel, analysis: Analysis, *, name: str,
              native_bending: bool = False) -> GeneratedModel:
    """The cube with its wheel units (and a payload on the top plate, if any); input
    ``all_wheels`` (1 N in x, y and z at every wheel's mass centre at once); outputs
    accelerations at the top and side plate centres (and the payload's motion, payload.py).
    ``native_bending``: MuJoCo's flex bending instead of satsim's (comparisons only,
    :func:`add_box_faces`)."""
    cube = model.cube
    L, n = cube.size, cube.cells
    shell = _cube_shell(cube)
    elastic = cube.bottom_joint == BottomJoint.ELASTIC
    rho_h = cube.plate_mass / L**2
    mesh = box_mesh(L, n, rho_h, separate=("bottom",) if elastic else ())
    parts = new_parts(name, analysis)
    beta = damping_coefficient(cube.damping.ratio, cube.damping.reference_hz)
    payload = model.payload
    carrier, payload_geo = _add_payload(parts, payload, mesh, L)
    shear, stiffness = _cube_shear(cube, carrier)
    bodies = add_box_faces(parts, mesh, L, shell=shell, beta=beta,
                           radius=0.5 * lam.thickness(cube.laminate), carrier=carrier,
                           native_bending=native_bending, shear=shear,
                           rotary=cube.rotary_inertia_scale * lam.rotary_inertia(cube.laminate))
    if elastic:
        _elastic_bottom(parts, model, mesh, L)
    inputs = _add_wheel_units(parts, model, mesh, bodies, elastic)
    if payload is not None and not payload.mounts.rigid:
        add_mount_springs(parts, payload_geo, payload.mounts,
                          plate_point=lambda p, axis: [
                              (f"v{v}_{axis}", w)
                              for v, w in sorted(point_weights(mesh, "top", p).items())])
    outputs, reports = _add_centre_sensors(parts, mesh, bodies, L)
    groups = _cube_groups(mesh, model)
    if payload is not None:
        more_outputs, more_reports = payload_outputs("all_wheels")
        outputs += more_outputs
        reports += more_reports
        groups["payload"] = (PAYLOAD_BODY,)
    notes = _cube_notes(cube, mesh, stiffness, payload, carrier, payload_geo)
    return GeneratedModel(name=name, xml=to_text(parts.root), inputs=("all_wheels",),
                          outputs=tuple(outputs), reports=tuple(reports),
                          input_patterns={"all_wheels": inputs}, groups=groups, notes=notes)


def _elastic_bottom(parts, model: CubeModel, mesh: BoxMesh, L: float) -> None:
    """The paper's 60 vertical + 64 transverse spring-dashpots between the bottom plate's
    edge and the side plates (fixed tendons: the bottom's slide joints minus the side's, at
    each point interpolated between the two edge vertices around it: :func:`spread`)."""
    e = model.cube.elastic
    ids, s = perimeter_vertices(mesh, "bottom", L)
    sides = np.concatenate([mesh.face_edge[f] for f in FACES if f.startswith("side")])
    side_of = {}
    for b in ids:
        d = np.linalg.norm(mesh.points[sides] - mesh.points[b], axis=1)
        k = int(np.argmin(d))
        if d[k] > 1e-9 * L:
            raise AssertionError("bottom edge vertex without a side vertex")  # mesh invariant
        side_of[int(b)] = int(sides[k])
    plan = [(point, "y", e.normal_stiffness / e.normal_points,
             e.normal_damping / e.normal_points)
            for point in spread(ids, s, e.normal_points, 4 * L)]
    half = e.inplane_points / 2
    plan += [(point, "x" if j % 2 == 0 else "z", e.inplane_stiffness / half,
              e.inplane_damping / half)
             for j, point in enumerate(spread(ids, s, e.inplane_points, 4 * L))]
    for n, (point, axis, k, c) in enumerate(plan):
        # length: the bottom plate's displacement at the point minus the side plate's there
        t = ET.SubElement(parts.tendon, "fixed", name=f"edge_{n}_{axis}", stiffness=fmt(k),
                          damping=fmt(c), springlength="0")
        for b, w in point:
            ET.SubElement(t, "joint", joint=f"v{b}_{axis}", coef=fmt(w))
        for b, w in point:
            ET.SubElement(t, "joint", joint=f"v{side_of[b]}_{axis}", coef=fmt(-w))
