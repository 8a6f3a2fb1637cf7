"""MJCF for a flywheel on a 6-leg spring-dashpot isolator (legs are spatial tendons).

Frame: the plate normal (the paper's Y) is world +y; the isolator's base plane is y = 0 at
its mounting point. Everything is built into ElementTree parts so a plate can host it.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.modelgen.mjcf import fmt, new_mujoco, option, to_text
from satsim.modelgen.types import GeneratedModel, OutputSpec, Report, SensorTerm, SpringForceTerm
from satsim.scenario.schema import Analysis, Flywheel, Hexapod, IsolatorModel

AXES = ("x", "y", "z")


@dataclass(frozen=True)
class IsolatorGeometry:
    """Points in the isolator frame (base centre at the origin, normal +y), metres.

    Attributes:
      base, platform: (6 x 3) leg attachment points; leg i joins base[i] to platform[i].
      platform_com: (3,) platform centre of mass (a disk above the platform attachment plane).
      wheel_center: (3,) flywheel centre of mass.
      spin_axis: (3,) unit vector of the wheel's spin axis.
    """

    base: np.ndarray
    platform: np.ndarray
    platform_com: np.ndarray
    wheel_center: np.ndarray
    spin_axis: np.ndarray


def cylinder_inertia(mass: float, radius: float, length: float) -> tuple[float, float]:
    """Solid cylinder: (polar about its axis, transverse about a diameter through its centre)."""
    return 0.5 * mass * radius**2, mass * (3 * radius**2 + length**2) / 12.0


def _ring(radius: float, angles_deg: np.ndarray, y: float) -> np.ndarray:
    a = np.radians(angles_deg)
    return np.column_stack([radius * np.cos(a), np.full_like(a, y), radius * np.sin(a)])


def isolator_geometry(iso: Hexapod, wheel: Flywheel) -> IsolatorGeometry:
    """Leg attachment points and mass centres of the hexapod and its wheel."""
    half_b, half_p = iso.base_pair_angle_deg / 2, iso.platform_pair_angle_deg / 2
    k = np.repeat(np.arange(3), 2)
    sign = np.tile([-1.0, 1.0], 3)
    base_angles = 120.0 * k + sign * half_b
    # Leg 2k joins base point (120k - half_b) to platform point (120k - 60 + half_p); leg 2k+1
    # joins (120k + half_b) to (120k + 60 - half_p): a zig-zag between neighbouring pairs.
    plat_angles = 120.0 * k + sign * (60.0 - half_p)
    base = _ring(iso.base_radius, base_angles, 0.0)
    platform = _ring(iso.platform_radius, plat_angles, iso.height)
    top = iso.height + iso.platform_thickness
    a = wheel.spin_axis()
    # Lowest point of a tilted cylinder below its centre, along y.
    sin_t = np.sqrt(max(0.0, 1.0 - a[1] ** 2))
    drop = wheel.radius * sin_t + 0.5 * wheel.thickness * abs(a[1])
    center = np.array([0.0, top + wheel.clearance + drop, 0.0])
    return IsolatorGeometry(base=base, platform=platform,
                            platform_com=np.array([0.0, iso.height + iso.platform_thickness / 2, 0.0]),
                            wheel_center=center, spin_axis=a)


@dataclass
class Parts:
    """The MJCF sections a generator fills."""

    root: ET.Element
    worldbody: ET.Element
    tendon: ET.Element
    actuator: ET.Element
    sensor: ET.Element


def new_parts(name: str, analysis: Analysis) -> Parts:
    root = new_mujoco(name)
    option(root, analysis)
    ET.SubElement(root, "visual").append(ET.Element("scale", forcewidth="0.01"))
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos="0 2 2", dir="0 -1 -1", directional="true")
    return Parts(root, world, ET.SubElement(root, "tendon"), ET.SubElement(root, "actuator"),
                 ET.SubElement(root, "sensor"))


def add_isolator(parts: Parts, iso: Hexapod, wheel: Flywheel, *, origin: np.ndarray,
                 base_site: callable, prefix: str = "") -> tuple[IsolatorGeometry, list[str]]:
    """Add platform, wheel, legs, drives (drive_x/y/z) and sensors; every name gets ``prefix``.

    Args:
      parts: MJCF sections to fill.
      iso, wheel: scenario records.
      origin: (3,) world position of the isolator frame's origin (base plane centre).
      base_site: called with (leg index, world point) -> name of a site created there, on the
        ground or on whatever body carries the leg's base.
      prefix: prepended to every element name (several units in one model).
    Returns:
      the geometry (isolator frame) and the leg tendon names.
    """
    geo = isolator_geometry(iso, wheel)
    origin = np.asarray(origin, float)
    plat = ET.SubElement(parts.worldbody, "body", name=f"{prefix}platform", pos=fmt(origin + geo.platform_com))
    ET.SubElement(plat, "freejoint", name=f"{prefix}platform_free")
    ip, it = cylinder_inertia(iso.platform_mass, iso.platform_radius, iso.platform_thickness)
    ET.SubElement(plat, "inertial", pos="0 0 0", mass=fmt(iso.platform_mass),
                  diaginertia=fmt([it, ip, it]))
    ET.SubElement(plat, "geom", type="cylinder", size=fmt([iso.platform_radius,
                  iso.platform_thickness / 2]), zaxis="0 1 0", mass="0", contype="0",
                  conaffinity="0", rgba="0.6 0.6 0.65 1")
    # Drive and sensor site at the wheel's mass centre, on the (non-spinning) platform with
    # world-aligned axes: a force through the spin axis loads the same DOFs on either body.
    rel_wheel = geo.wheel_center - geo.platform_com
    ET.SubElement(plat, "site", name=f"{prefix}wheel_com", pos=fmt(rel_wheel), size="0.01")
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, geo.spin_axis)
    mount = ET.SubElement(plat, "body", name=f"{prefix}wheel", pos=fmt(rel_wheel), quat=fmt(quat))
    ET.SubElement(mount, "joint", name=f"{prefix}wheel_spin", type="hinge", axis="0 0 1")
    polar, trans = cylinder_inertia(wheel.mass, wheel.radius, wheel.thickness)
    ET.SubElement(mount, "inertial", pos="0 0 0", mass=fmt(wheel.mass),
                  diaginertia=fmt([trans, trans, polar]))
    ET.SubElement(mount, "geom", type="cylinder", size=fmt([wheel.radius, wheel.thickness / 2]),
                  mass="0", contype="0", conaffinity="0", rgba="0.8 0.5 0.2 1")
    ET.SubElement(mount, "geom", type="box", size=fmt([wheel.radius * 0.9, 0.01,
                  wheel.thickness / 2 + 0.002]), mass="0", contype="0", conaffinity="0",
                  rgba="0.2 0.2 0.2 1")  # a stripe that shows the wheel turning
    legs = []
    for i in range(6):
        top = f"{prefix}leg{i}_top"
        ET.SubElement(plat, "site", name=top, pos=fmt(geo.platform[i] - geo.platform_com),
                      size="0.006")
        bottom = base_site(i, origin + geo.base[i])
        name = f"{prefix}leg{i}"
        tendon = ET.SubElement(parts.tendon, "spatial", name=name, stiffness=fmt(iso.leg_stiffness),
                               damping=fmt(iso.leg_damping), width="0.004", rgba="0.1 0.6 0.1 1")
        ET.SubElement(tendon, "site", site=bottom)
        ET.SubElement(tendon, "site", site=top)
        ET.SubElement(parts.sensor, "tendonpos", name=f"{name}_pos", tendon=name)
        ET.SubElement(parts.sensor, "tendonvel", name=f"{name}_vel", tendon=name)
        legs.append(name)
    for c, axis in enumerate(AXES):
        gear = np.zeros(6)
        gear[c] = 1.0
        ET.SubElement(parts.actuator, "general", name=f"{prefix}drive_{axis}", site=f"{prefix}wheel_com",
                      gear=fmt(gear), gainprm="1", biasprm="0 0 0")
    ET.SubElement(parts.sensor, "accelerometer", name=f"{prefix}wheel_acc", site=f"{prefix}wheel_com")
    if parts.sensor.find("subtreelinvel[@name='world_com_vel']") is None:
        ET.SubElement(parts.sensor, "subtreelinvel", name="world_com_vel", body="world")
    return geo, legs


def leg_reaction_outputs(geo: IsolatorGeometry, legs: list[str]) -> list[OutputSpec]:
    """Force into whatever carries the legs' bases, per world axis: sum (k d + c d') n_i."""
    n = geo.platform - geo.base
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return [OutputSpec(f"leg_force_{axis}", "N/N",
                       tuple(SpringForceTerm("tendon", leg, float(n[i, c]))
                             for i, leg in enumerate(legs)),
                       f"sum of leg forces on their base points, {axis}")
            for c, axis in enumerate(AXES)]


def isolator_mjcf(model: IsolatorModel, analysis: Analysis, *, name: str) -> GeneratedModel:
    """Flywheel on the hexapod on rigid ground; transmissibility = total leg force into it."""
    parts = new_parts(name, analysis)
    ET.SubElement(parts.worldbody, "geom", name="ground", type="box", size="0.25 0.005 0.25",
                  pos="0 -0.005 0", rgba="0.5 0.5 0.5 1", contype="0", conaffinity="0")

    def ground_site(i: int, point: np.ndarray) -> str:
        ET.SubElement(parts.worldbody, "site", name=f"leg{i}_base", pos=fmt(point), size="0.006")
        return f"leg{i}_base"

    geo, legs = add_isolator(parts, model.isolator, model.flywheel, origin=np.zeros(3),
                             base_site=ground_site)
    outputs = leg_reaction_outputs(geo, legs)
    outputs += [OutputSpec(f"accel_wheel_{a}", "m/s^2/N", (SensorTerm("wheel_acc", c),),
                           f"acceleration at the wheel's mass centre, {a}")
                for c, a in enumerate(AXES)]
    reports = [Report(f"transmissibility_{a}", f"drive_{a}",
                      tuple(f"leg_force_{b}" for b in _drive_first(a)), "N/N",
                      f"|total force into the ground| per N of drive along {a}")
               for a in AXES]
    return GeneratedModel(name=name, xml=to_text(parts.root), inputs=("drive_x", "drive_y",
                          "drive_z"), outputs=tuple(outputs), reports=tuple(reports))


def _drive_first(axis: str) -> list[str]:
    """Axes with the drive axis first (the resultant's phase is that component's)."""
    return [axis] + [a for a in AXES if a != axis]
