"""MJCF for a rigid payload on the cube's top plate: its body, its mounts and its sensors.

Frame: the cube's (y up, the top plate at y = L). The payload is one body with slides along
and hinges about x, y and z at its mass centre; mount point k lies on a circle of
``mounts.radius`` around the footprint centre in the plate's mid-surface, at the angle
360 k / count deg from +x towards +z. Spring mounts: per mount point and axis, one fixed tendon
of the mount's stiffness and damping whose length is the payload's displacement at the mount
point (t + theta x r over its joints, exact to first order) minus the top plate's there (the
vertex slides of the plate triangle holding the point, at their barycentric weights: the plates
are linear between vertices), so the spring acts at the mount point itself whatever the mesh.

A rigid payload (``mounts.rigid``) carries the nearest top-plate vertex of each mount point
instead: those vertices become child bodies of the payload without joints of their own, so
they move with it exactly (no constraint, no stiff spring: the explicit step and the
linearisation are those of an ordinary tree). The box's bending tendons over such a vertex
run over the payload's slide and hinge joints in the same way.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from satsim.modelgen.isolator import AXES
from satsim.modelgen.mjcf import fmt
from satsim.modelgen.types import OutputSpec, Report, SensorTerm
from satsim.scenario.schema import Payload, PayloadMounts

BODY, SITE = "payload", "payload_com"
ACC, GYRO, QUAT = "payload_acc", "payload_gyro", "payload_quat"
_UNIT = np.eye(3)


@dataclass(frozen=True)
class PayloadGeometry:
    """World points of a payload on an L-cube's top plate (m).

    Attributes:
      com: (3,) mass centre.
      mounts: (count x 3) mount points, in the top plate's mid-surface.
      inertia: (3,) principal moments about the mass centre along x, y, z (kg m^2).
      box: (3,) edges of the uniform box with that mass and inertia (what is drawn).
    """

    com: np.ndarray
    mounts: np.ndarray
    inertia: np.ndarray
    box: np.ndarray


def payload_geometry(payload: Payload, L: float) -> PayloadGeometry:
    """Mass centre, mount points and inertia of ``payload`` on the top plate of an L-cube."""
    x, z = np.array(payload.position) * L
    n, r = payload.mounts.count, payload.mounts.radius
    a = 2 * np.pi * np.arange(n) / n
    mounts = np.column_stack([x + r * np.cos(a), np.full(n, L), z + r * np.sin(a)])
    inertia = payload.principal_inertia()
    # A uniform box a x b x c has I_x = m (b^2 + c^2) / 12 etc.: a^2 = 6 (I_y + I_z - I_x) / m.
    box = np.sqrt(np.maximum(6.0 * (inertia.sum() - 2 * inertia) / payload.mass, 0.0))
    return PayloadGeometry(com=np.array([x, L + payload.height, z]), mounts=mounts,
                           inertia=inertia, box=box)


@dataclass(frozen=True)
class Carrier:
    """A rigid payload that carries its mount vertices (``mounts.rigid``): each becomes a
    child body of ``body`` without joints of their own (cube.add_box_faces).

    Attributes:
      body: the payload body (slides x, y, z and hinges about x, y, z at its mass centre).
      origin: (3,) its frame's world position (the mass centre).
      vertices: the top-plate vertices it carries.
    """

    body: ET.Element
    origin: np.ndarray
    vertices: frozenset[int]

    def joints(self, point: np.ndarray, axis: str) -> list[tuple[str, float]]:
        """Displacement along ``axis`` of the carried ``point`` (3,): :func:`point_joints`."""
        return point_joints(self.origin, point, axis)


def point_joints(origin: np.ndarray, point: np.ndarray, axis: str) -> list[tuple[str, float]]:
    """Displacement along ``axis`` of the payload's ``point`` (3,), u = t + theta x r with r
    = point - origin (the mass centre), as [(joint, weight)] over the payload's slides and
    hinges (exact to first order in theta)."""
    c = AXES.index(axis)
    r = np.asarray(point, float) - np.asarray(origin, float)
    rot = [(f"{BODY}_r{b}", float(np.cross(_UNIT[k], r)[c])) for k, b in enumerate(AXES)]
    return [(f"{BODY}_{axis}", 1.0)] + [(j, w) for j, w in rot if w != 0.0]


def add_payload_body(parts, payload: Payload, L: float) -> tuple[ET.Element, PayloadGeometry]:
    """The payload body with its sensors: slides along and hinges about x, y, z at its mass
    centre (scalar joints: the mounts' fixed tendons, or a rigid payload's carried vertices'
    bending tendons, are linear combinations of them). Returns the body and its geometry."""
    geo = payload_geometry(payload, L)
    body = ET.SubElement(parts.worldbody, "body", name=BODY, pos=fmt(geo.com))
    for c, axis in enumerate(AXES):
        ET.SubElement(body, "joint", name=f"{BODY}_{axis}", type="slide", axis=fmt(_UNIT[c]))
    for c, axis in enumerate(AXES):
        ET.SubElement(body, "joint", name=f"{BODY}_r{axis}", type="hinge", axis=fmt(_UNIT[c]))
    ET.SubElement(body, "inertial", pos="0 0 0", mass=fmt(payload.mass),
                  diaginertia=fmt(geo.inertia))
    ET.SubElement(body, "geom", type="box", size=fmt(0.5 * geo.box), mass="0", contype="0",
                  conaffinity="0", rgba="0.3 0.35 0.5 1")
    ET.SubElement(body, "site", name=SITE, size="0.01")
    ET.SubElement(parts.sensor, "accelerometer", name=ACC, site=SITE)
    ET.SubElement(parts.sensor, "gyro", name=GYRO, site=SITE)
    ET.SubElement(parts.sensor, "framequat", name=QUAT, objtype="site", objname=SITE)
    return body, geo


def add_mount_springs(parts, geo: PayloadGeometry, mounts: PayloadMounts, *,
                      plate_point: Callable[[np.ndarray, str], list[tuple[str, float]]]
                      ) -> None:
    """Three spring-dashpots per mount point (x, y, z): fixed tendons of length payload
    displacement minus plate displacement at the mount point, rest length 0.

    Args:
      parts: MJCF sections to fill (isolator.Parts); the payload body must be in them.
      geo: the payload's geometry; mounts: the scenario record (not rigid).
      plate_point: called with (mount point (3,), axis) gives the top plate's displacement
        there along the axis as [(joint, weight)] (cube.py: the holding triangle's vertex
        slides at their barycentric weights).
    """
    body = parts.worldbody.find(f"body[@name='{BODY}']")
    for k, point in enumerate(geo.mounts):
        top = f"{BODY}_m{k}"
        ET.SubElement(body, "site", name=top, pos=fmt(point - geo.com), size="0.006",
                      rgba="0.6 0.3 0.1 1")
        for axis in AXES:
            tendon = ET.SubElement(parts.tendon, "fixed", name=f"{top}_{axis}",
                                   stiffness=fmt(mounts.stiffness),
                                   damping=fmt(mounts.damping or 0.0), springlength="0")
            terms = point_joints(geo.com, point, axis) + [
                (j, -w) for j, w in plate_point(point, axis)]
            for joint, w in terms:
                ET.SubElement(tendon, "joint", joint=joint, coef=fmt(w))


def payload_outputs(drive: str) -> tuple[list[OutputSpec], list[Report]]:
    """Outputs at the payload's mass centre under input ``drive``: acceleration (m/s^2/N),
    angular velocity (rad/s/N) and small rotation (rad/N: twice the vector part of the
    orientation quaternion), per axis of the payload (the cube's axes at rest); reports:
    resultant acceleration, resultant rotation, line of sight (the rotations about x and z
    that turn a +y boresight) and every axis."""
    outputs, reports = [], []
    quantities = (("accel", ACC, 0, 1.0, "m/s^2/N", "acceleration", "along"),
                  ("rate", GYRO, 0, 1.0, "rad/s/N", "angular velocity", "about"),
                  ("rot", QUAT, 1, 2.0, "rad/N", "rotation", "about"))
    for kind, sensor, first, weight, unit, what, prep in quantities:
        names = tuple(f"{kind}_payload_{axis}" for axis in AXES)
        for c, axis in enumerate(AXES):
            outputs.append(OutputSpec(names[c], unit, (SensorTerm(sensor, first + c, weight),),
                                      f"payload {what} {prep} {axis}, at its mass centre"))
        if kind != "rate":
            reports.append(Report(f"{kind}_payload", drive, names, unit,
                                  f"resultant payload {what} per N"))
        reports += [Report(n, drive, (n,), unit, f"payload {what}, {axis}, per N")
                    for n, axis in zip(names, AXES)]
    reports.append(Report("los_payload", drive, ("rot_payload_x", "rot_payload_z"), "rad/N",
                          "payload line-of-sight rotation (boresight +y: rotations about x "
                          "and z) per N"))
    return outputs, reports
