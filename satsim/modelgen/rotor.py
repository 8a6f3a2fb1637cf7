"""MJCF edits that turn a model's flywheels into driven, imbalanced rotors.

Applied to the ElementTree of a generated model with one or more wheel units (names from
``isolator.add_isolator``: body ``<prefix>platform`` with site ``<prefix>wheel_com``, child
body ``<prefix>wheel`` on hinge ``<prefix>wheel_spin``; prefix "" for the isolator, ``w0_``
... ``w5_`` for the cube), so the generators stay as they are. Every edit below acts on one
wheel, named by its prefix; ``runup_mjcf`` applies them to every wheel it finds:

- ``set_rotor_imbalance``: the physical rotor: centre of mass offset e (m e = U_s) along the
  rotor's local x and products of inertia J_xz = -U_d cos delta, J_yz = -U_d sin delta
  (the dynamic imbalance turned by delta about the spin axis), so MuJoCo itself produces
  the imbalance loads and the gyroscopic coupling.
- ``add_spin_drive``: a motor on the hinge (feedforward torque) and, for a prescribed speed,
  a PD servo on the hinge angle and speed.
- ``add_load_actuators``: six unit-gain force/torque actuators at ``wheel_com`` along the
  wheel's mount frame (e1, e2, a), for loads applied as controls.
- ``fix_platform``: a rigid mount (single wheel): the platform loses its free joint, and a
  force/torque sensor at ``wheel_com`` reads the load transmitted into the mount.
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.excitation.imbalance import CHANNELS, principal_axes
from satsim.modelgen.mjcf import fmt, to_text
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, wheel_quantities
from satsim.scenario.schema import MotorReaction

PLATFORM, WHEEL, HINGE, SITE = "platform", "wheel", "wheel_spin", "wheel_com"
#: Load actuators at wheel_com, one per mount-frame channel (excitation.imbalance.CHANNELS).
LOAD_ACTUATORS = tuple(f"load_{c}" for c in CHANNELS)
MOTOR, SERVO_ANGLE, SERVO_SPEED = "wheel_motor", "wheel_servo_angle", "wheel_servo_speed"
ANGLE_SENSOR, SPEED_SENSOR = "wheel_angle", "wheel_speed"
MOUNT_FORCE, MOUNT_TORQUE = "mount_force", "mount_torque"
#: Site at the rotor's frame origin (z = spin axis) for a motor that reacts on inertial space.
ROTOR_SITE = "wheel_axis"


class _Prefixed:
    """Class attribute that reads as ``prefix + name`` on a WheelNames instance."""

    def __init__(self, name: str):
        self.name = name

    def __get__(self, obj, owner=None) -> str:
        return self.name if obj is None else obj.prefix + self.name


@dataclass(frozen=True)
class WheelNames:
    """Names of one wheel's elements: ``prefix`` + the single-wheel names above."""

    prefix: str = ""
    platform = _Prefixed(PLATFORM)
    wheel = _Prefixed(WHEEL)
    hinge = _Prefixed(HINGE)
    site = _Prefixed(SITE)
    rotor_site = _Prefixed(ROTOR_SITE)
    motor = _Prefixed(MOTOR)
    servo_angle = _Prefixed(SERVO_ANGLE)
    servo_speed = _Prefixed(SERVO_SPEED)
    angle_sensor = _Prefixed(ANGLE_SENSOR)
    speed_sensor = _Prefixed(SPEED_SENSOR)

    @property
    def loads(self) -> tuple[str, ...]:
        """The six load actuators, in CHANNELS order."""
        return tuple(self.prefix + name for name in LOAD_ACTUATORS)


def wheel_prefixes(joint_names: Iterable[str]) -> tuple[str, ...]:
    """Prefixes of the wheels among ``joint_names`` (hinges named ``<prefix>wheel_spin``),
    in the order given."""
    return tuple(n[: len(n) - len(HINGE)] for n in joint_names if n and n.endswith(HINGE))


def _find(root: ET.Element, tag: str, name: str) -> ET.Element:
    el = root.find(f".//{tag}[@name='{name}']")
    if el is None:
        raise ValueError(f"model has no <{tag} name='{name}'>: not a satsim flywheel model")
    return el


def _section(root: ET.Element, tag: str) -> ET.Element:
    el = root.find(tag)
    return el if el is not None else ET.SubElement(root, tag)


def _floats(text: str | None, default: list[float]) -> np.ndarray:
    return np.array([float(x) for x in text.split()]) if text else np.array(default, float)


def _quat_mat(quat: np.ndarray) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(quat, float) / np.linalg.norm(quat))
    return R.reshape(3, 3)


def mount_frame(root: ET.Element, prefix: str = "") -> np.ndarray:
    """(3 x 3) columns e1, e2, a: the wheel's local x, y, z (spin axis) in the platform frame
    (world-aligned at qpos0)."""
    wheel = _find(root, "body", prefix + WHEEL)
    return _quat_mat(_floats(wheel.get("quat"), [1, 0, 0, 0]))


@dataclass(frozen=True)
class RotorInertia:
    """The rotor's mass properties in its own frame (z = spin axis).

    Attributes:
      mass: kg; com: (3,) centre of mass (m); inertia: (3 x 3) tensor about the com (kg m^2).
    """

    mass: float
    com: np.ndarray
    inertia: np.ndarray

    @property
    def spin_inertia(self) -> float:
        """Moment of inertia about the hinge axis (the rotor's z through its frame origin)."""
        c = self.com
        return float(self.inertia[2, 2] + self.mass * (c[0] ** 2 + c[1] ** 2))


def rotor_inertia(root: ET.Element, prefix: str = "") -> RotorInertia:
    """Read the wheel body's <inertial> (pos, quat, diaginertia or fullinertia)."""
    inertial = _find(root, "body", prefix + WHEEL).find("inertial")
    if inertial is None:
        raise ValueError("wheel body has no <inertial>")
    mass = float(inertial.get("mass"))
    com = _floats(inertial.get("pos"), [0, 0, 0])
    if inertial.get("fullinertia"):
        xx, yy, zz, xy, xz, yz = _floats(inertial.get("fullinertia"), [])
        J = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
    else:
        R = _quat_mat(_floats(inertial.get("quat"), [1, 0, 0, 0]))
        J = R @ np.diag(_floats(inertial.get("diaginertia"), [])) @ R.T
    return RotorInertia(mass, com, J)


def set_rotor_imbalance(root: ET.Element, static: float, dynamic: float,
                        prefix: str = "", *, dynamic_phase: float = 0.0) -> RotorInertia:
    """Give the rotor a static imbalance U_s (kg m) and a dynamic imbalance U_d (kg m^2)
    turned by ``dynamic_phase`` delta (rad) about the spin axis.

    The centre of mass moves to (U_s / m, 0, 0) in the rotor frame, in its mid-plane (so the
    static force acts at the wheel's mass centre), and the tensor about it gains
    J_xz = -U_d cos delta, J_yz = -U_d sin delta (int x z dm = U_d cos delta,
    int y z dm = U_d sin delta: the loads of excitation.imbalance.wheel_loads at that delta).
    Written as principal moments and axes (computed here in double precision), so MuJoCo's
    compiler does not re-diagonalise it.
    """
    old = rotor_inertia(root, prefix)
    if not np.allclose(old.com, 0.0) or not np.allclose(old.inertia, np.diag(np.diag(old.inertia))):
        raise ValueError("set_rotor_imbalance expects a balanced rotor (com on the axis, "
                         "principal axes along the rotor frame)")
    J = old.inertia.copy()
    J[0, 2] = J[2, 0] = -float(dynamic) * np.cos(dynamic_phase)
    J[1, 2] = J[2, 1] = -float(dynamic) * np.sin(dynamic_phase)
    lam, V = principal_axes(J)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, V.flatten())
    inertial = _find(root, "body", prefix + WHEEL).find("inertial")
    com = np.array([float(static) / old.mass, 0.0, 0.0])
    for key in ("fullinertia", "diaginertia", "quat", "pos"):
        inertial.attrib.pop(key, None)
    inertial.set("pos", fmt(com))
    inertial.set("quat", fmt(quat))
    inertial.set("diaginertia", fmt(lam))
    return RotorInertia(old.mass, com, V @ np.diag(lam) @ V.T)


@dataclass(frozen=True)
class ServoGains:
    """PD servo on the hinge: torque = kp (phi_ref - phi) + kv (Omega_ref - Omega) (+ motor)."""

    kp: float  # N m / rad
    kv: float  # N m s / rad

    @staticmethod
    def for_bandwidth(spin_inertia: float, hz: float, damping_ratio: float = 1.0) -> ServoGains:
        """Gains that make the wheel's angle error a 2nd-order loop of ``hz`` natural frequency."""
        w = 2 * np.pi * hz
        return ServoGains(kp=spin_inertia * w**2, kv=2 * damping_ratio * spin_inertia * w)


def add_spin_drive(root: ET.Element, servo: ServoGains | None, prefix: str = "", *,
                   reaction: MotorReaction = MotorReaction.STRUCTURE) -> None:
    """Motor on the wheel (ctrl = torque about the spin axis, N m); with ``servo``, PD
    actuators on the hinge whose controls are the reference angle (rad) and speed (rad/s).

    reaction: "structure": the motor acts on the hinge (its reaction on the platform);
    "inertial": a torque on the rotor alone (site ROTOR_SITE, gear along its z), whose
    reaction goes to the world (an ideal attitude control of a free-floating satellite).
    """
    if reaction not in tuple(MotorReaction):
        raise ValueError(f"reaction must be 'structure' or 'inertial', got {reaction!r}")
    n = WheelNames(prefix)
    act = _section(root, "actuator")
    if reaction == MotorReaction.STRUCTURE:
        ET.SubElement(act, "motor", name=n.motor, joint=n.hinge, gear="1")
    else:
        ET.SubElement(_find(root, "body", n.wheel), "site", name=n.rotor_site, size="0.005")
        ET.SubElement(act, "general", name=n.motor, site=n.rotor_site, gear="0 0 0 0 0 1",
                      gainprm="1", biasprm="0 0 0")
    if servo is not None:
        ET.SubElement(act, "general", name=n.servo_angle, joint=n.hinge, gainprm=fmt(servo.kp),
                      biasprm=fmt([0.0, -servo.kp, 0.0]), biastype="affine")
        ET.SubElement(act, "general", name=n.servo_speed, joint=n.hinge, gainprm=fmt(servo.kv),
                      biasprm=fmt([0.0, 0.0, -servo.kv]), biastype="affine")


def add_load_actuators(root: ET.Element, prefix: str = "") -> None:
    """Unit force (N) and torque (N m) actuators at wheel_com along e1, e2, a (LOAD_ACTUATORS)."""
    n = WheelNames(prefix)
    _find(root, "site", n.site)
    frame = mount_frame(root, prefix)
    act = _section(root, "actuator")
    for k, name in enumerate(n.loads):
        gear = np.zeros(6)
        part = slice(0, 3) if k < 3 else slice(3, 6)
        gear[part] = frame[:, k % 3]
        ET.SubElement(act, "general", name=name, site=n.site, gear=fmt(gear), gainprm="1",
                      biasprm="0 0 0")


def add_wheel_sensors(root: ET.Element, prefix: str = "") -> None:
    """Hinge angle (rad, unwrapped) and speed (rad/s) relative to the platform."""
    n = WheelNames(prefix)
    sensor = _section(root, "sensor")
    ET.SubElement(sensor, "jointpos", name=n.angle_sensor, joint=n.hinge)
    ET.SubElement(sensor, "jointvel", name=n.speed_sensor, joint=n.hinge)


def fix_platform(root: ET.Element) -> list[OutputSpec]:
    """Make the platform part of the ground (a rigid mount) and measure the mount load.

    MuJoCo's force/torque sensors report the interaction of the platform (with the wheel
    below it) with the world, from the child towards the parent: the load transmitted into
    the mount is minus the sensor reading. Actuator forces on a body without DOFs have no
    effect, so loads applied to a rigid mount go in as ``xfrc_applied`` on the platform.

    Returns:
      the outputs mount_force_{x,y,z} (N) and mount_torque_{x,y,z} (N m, about wheel_com),
      in the platform (= world) axes.
    """
    plat = _find(root, "body", PLATFORM)
    for joint in plat.findall("freejoint") + plat.findall("joint"):
        plat.remove(joint)
    sensor = _section(root, "sensor")
    ET.SubElement(sensor, "force", name=MOUNT_FORCE, site=SITE)
    ET.SubElement(sensor, "torque", name=MOUNT_TORQUE, site=SITE)
    outs = [OutputSpec(f"{MOUNT_FORCE}_{a}", "N", (SensorTerm(MOUNT_FORCE, c, -1.0),),
                       f"force transmitted into the rigid mount, {a}")
            for c, a in enumerate("xyz")]
    outs += [OutputSpec(f"{MOUNT_TORQUE}_{a}", "N m", (SensorTerm(MOUNT_TORQUE, c, -1.0),),
                        f"torque transmitted into the rigid mount about the wheel centre, {a}")
             for c, a in enumerate("xyz")]
    return outs


def site_offset(root: ET.Element, prefix: str = "") -> np.ndarray:
    """(3,) wheel_com relative to the platform body frame origin (= its centre of mass)."""
    return _floats(_find(root, "site", prefix + SITE).get("pos"), [0, 0, 0])


#: Natural frequency of the prescribed-speed servo loop (Hz), critically damped. The servo
#: only removes drift: the motor's feedforward torque I dOmega/dt makes the wheel follow the
#: schedule by itself (no friction). A reaction wheel's speed loop is slow (~0.1-1 Hz); a
#: soft loop leaves the structure's modes as with a free wheel (it acts on the hinge only).
SERVO_BANDWIDTH_HZ = 1.0


@dataclass(frozen=True)
class Wheel:
    """One driven wheel of a run-up model.

    Attributes:
      names: its element names (prefix).
      rotor: the rotor's mass properties as written (imbalanced for method physical).
      servo: hinge PD gains (prescribed speed) or None (torque control).
      frame: (3 x 3) mount frame e1, e2, a (columns) in platform axes (world at qpos0).
      site_offset: (3,) wheel_com in the platform frame.
    """

    names: WheelNames
    rotor: RotorInertia
    servo: ServoGains | None
    frame: np.ndarray
    site_offset: np.ndarray


@dataclass(frozen=True)
class RotorModel:
    """A generated run-up model and what driving it needs.

    Attributes:
      generated: MJCF and outputs; ``inputs`` are every wheel's load actuators (mount-frame
        load channels, LOAD_ACTUATORS per wheel, wheels in model order).
      wheels: the driven wheels, in model order.
      rigid: the platform is fixed (rigid mount, one wheel); loads go in as xfrc_applied.
      physical: the rotors carry U_s, U_d in their mass properties.
    ``rotor``, ``servo``, ``frame``, ``site_offset``: those of the first wheel (the only one of
    an isolator model).
    """

    generated: GeneratedModel
    wheels: tuple[Wheel, ...]
    rigid: bool
    physical: bool

    @property
    def rotor(self) -> RotorInertia:
        return self.wheels[0].rotor

    @property
    def servo(self) -> ServoGains | None:
        return self.wheels[0].servo

    @property
    def frame(self) -> np.ndarray:
        return self.wheels[0].frame

    @property
    def site_offset(self) -> np.ndarray:
        return self.wheels[0].site_offset


def _edit_wheel(root: ET.Element, prefix: str, *, static: float, dynamic: float,
                dynamic_phase: float, physical: bool, prescribed: bool, servo_hz: float,
                reaction: MotorReaction) -> Wheel:
    """Imbalance (if ``physical``), spin drive, load actuators and sensors of one wheel."""
    balanced = rotor_inertia(root, prefix)
    inertia = (set_rotor_imbalance(root, static, dynamic, prefix, dynamic_phase=dynamic_phase)
               if physical else balanced)
    servo = ServoGains.for_bandwidth(inertia.spin_inertia, servo_hz) if prescribed else None
    add_spin_drive(root, servo, prefix, reaction=reaction)
    add_load_actuators(root, prefix)
    add_wheel_sensors(root, prefix)
    return Wheel(WheelNames(prefix), inertia, servo, mount_frame(root, prefix),
                 site_offset(root, prefix))


def runup_mjcf(base: GeneratedModel, *, static: float, dynamic: float, physical: bool,
               prescribed: bool, rigid: bool, servo_hz: float = SERVO_BANDWIDTH_HZ,
               motor_reaction: MotorReaction = MotorReaction.STRUCTURE,
               dynamic_phases: Sequence[float] | float = 0.0) -> RotorModel:
    """Edit a generated model with one or more wheel units for a run-up (every wheel alike
    but for its dynamic imbalance's phase).

    Args:
      base: a model with wheel units (``isolator_mjcf``, ``cube_mjcf``, ...).
      static, dynamic: U_s (kg m), U_d (kg m^2) written into each rotor when ``physical``.
      dynamic_phases: each rotor's delta (rad; one per wheel in model order, or one for
        every wheel): its dynamic imbalance turned by delta (see set_rotor_imbalance).
      physical: imbalance in the rotors' mass properties (else the rotors stay balanced).
      prescribed: add the hinge PD servos (else the motors alone: torque control).
      rigid: fix the platform to the ground and measure the mount load (outputs
        mount_force_*, mount_torque_*) instead of the model's outputs; one wheel only.
      servo_hz: servo loop natural frequency.
      motor_reaction: "structure" or "inertial" (see add_spin_drive).
    """
    root = ET.fromstring(base.xml)
    prefixes = wheel_prefixes(j.get("name") for j in root.iter("joint"))
    if not prefixes:
        raise ValueError(f"model has no hinge named '*{HINGE}': not a satsim flywheel model")
    if rigid and len(prefixes) != 1:
        raise ValueError(f"a rigid mount holds one wheel; the model has {len(prefixes)}")
    deltas = np.broadcast_to(np.asarray(dynamic_phases, dtype=float), (len(prefixes),))
    wheels = tuple(_edit_wheel(root, p, static=static, dynamic=dynamic, dynamic_phase=float(d),
                               physical=physical, prescribed=prescribed, servo_hz=servo_hz,
                               reaction=motor_reaction) for p, d in zip(prefixes, deltas))
    if rigid:
        outputs = tuple(fix_platform(root))
    else:
        # Run-up outputs are absolute (N, m/s^2), not per newton of drive.
        outputs = tuple(OutputSpec(o.name, o.unit.removesuffix("/N") or "1", o.terms,
                                   o.description) for o in base.outputs)
    # The quantities of the wheels' loads (resultants such as accel_top, a payload's line of
    # sight) in the run-up's absolute units (types.wheel_quantities); a rigid mount has its
    # own outputs only.
    absolute = () if rigid else tuple(
        dataclasses.replace(r, unit=r.unit.removesuffix("/N") or "1") for r in base.report_list())
    reports = wheel_quantities(outputs, absolute)
    generated = GeneratedModel(name=base.name, xml=to_text(root),
                               inputs=tuple(n for w in wheels for n in w.names.loads),
                               outputs=outputs, groups=base.groups, reports=reports,
                               notes={**base.notes, "run_up": "rotor.runup_mjcf"})
    return RotorModel(generated=generated, wheels=wheels, rigid=rigid, physical=physical)
