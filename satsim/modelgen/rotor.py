"""MJCF edits that turn the isolator's flywheel into a driven, imbalanced rotor.

Applied to the ElementTree of a generated isolator model (names from ``isolator.py``: body
``platform`` with site ``wheel_com``, child body ``wheel`` on hinge ``wheel_spin``), so the
isolator generator stays as it is:

- ``set_rotor_imbalance``: the physical rotor: centre of mass offset e (m e = U_s) along the
  rotor's local x and a product of inertia J_xz = -U_d, so MuJoCo itself produces the
  imbalance loads and the gyroscopic coupling.
- ``add_spin_drive``: a motor on the hinge (feedforward torque) and, for a prescribed speed,
  a PD servo on the hinge angle and speed.
- ``add_load_actuators``: six unit-gain force/torque actuators at ``wheel_com`` along the
  wheel's mount frame (e1, e2, a), for loads applied as controls.
- ``fix_platform``: a rigid mount: the platform loses its free joint, and a force/torque
  sensor at ``wheel_com`` reads the load transmitted into the mount.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.modelgen.mjcf import fmt, to_text
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm
from satsim.theory.imbalance import CHANNELS, principal_axes

PLATFORM, WHEEL, HINGE, SITE = "platform", "wheel", "wheel_spin", "wheel_com"
#: Load actuators at wheel_com, one per mount-frame channel (theory.imbalance.CHANNELS).
LOAD_ACTUATORS = tuple(f"load_{c}" for c in CHANNELS)
MOTOR, SERVO_ANGLE, SERVO_SPEED = "wheel_motor", "wheel_servo_angle", "wheel_servo_speed"
ANGLE_SENSOR, SPEED_SENSOR = "wheel_angle", "wheel_speed"
MOUNT_FORCE, MOUNT_TORQUE = "mount_force", "mount_torque"


def _find(root: ET.Element, tag: str, name: str) -> ET.Element:
    el = root.find(f".//{tag}[@name='{name}']")
    if el is None:
        raise ValueError(f"model has no <{tag} name='{name}'>: not a satsim isolator model")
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


def mount_frame(root: ET.Element) -> np.ndarray:
    """(3 x 3) columns e1, e2, a: the wheel's local x, y, z (spin axis) in the platform frame."""
    wheel = _find(root, "body", WHEEL)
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


def rotor_inertia(root: ET.Element) -> RotorInertia:
    """Read the wheel body's <inertial> (pos, quat, diaginertia or fullinertia)."""
    inertial = _find(root, "body", WHEEL).find("inertial")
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


def set_rotor_imbalance(root: ET.Element, static: float, dynamic: float) -> RotorInertia:
    """Give the rotor a static imbalance U_s (kg m) and a dynamic imbalance U_d (kg m^2).

    The centre of mass moves to (U_s / m, 0, 0) in the rotor frame, in its mid-plane (so the
    static force acts at the wheel's mass centre), and the tensor about it gains J_xz = -U_d
    (int x z dm = U_d). Written as principal moments and axes (computed here in double
    precision), so MuJoCo's compiler does not re-diagonalise it.
    """
    old = rotor_inertia(root)
    if not np.allclose(old.com, 0.0) or not np.allclose(old.inertia, np.diag(np.diag(old.inertia))):
        raise ValueError("set_rotor_imbalance expects a balanced rotor (com on the axis, "
                         "principal axes along the rotor frame)")
    J = old.inertia.copy()
    J[0, 2] = J[2, 0] = -float(dynamic)
    lam, V = principal_axes(J)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, V.flatten())
    inertial = _find(root, "body", WHEEL).find("inertial")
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


def add_spin_drive(root: ET.Element, servo: ServoGains | None) -> None:
    """Motor on the hinge (ctrl = torque, N m); with ``servo``, PD actuators whose controls are
    the reference angle (rad) and speed (rad/s)."""
    act = _section(root, "actuator")
    ET.SubElement(act, "motor", name=MOTOR, joint=HINGE, gear="1")
    if servo is not None:
        ET.SubElement(act, "general", name=SERVO_ANGLE, joint=HINGE, gainprm=fmt(servo.kp),
                      biasprm=fmt([0.0, -servo.kp, 0.0]), biastype="affine")
        ET.SubElement(act, "general", name=SERVO_SPEED, joint=HINGE, gainprm=fmt(servo.kv),
                      biasprm=fmt([0.0, 0.0, -servo.kv]), biastype="affine")


def add_load_actuators(root: ET.Element) -> None:
    """Unit force (N) and torque (N m) actuators at wheel_com along e1, e2, a (LOAD_ACTUATORS)."""
    _find(root, "site", SITE)
    frame = mount_frame(root)
    act = _section(root, "actuator")
    for k, name in enumerate(LOAD_ACTUATORS):
        gear = np.zeros(6)
        part = slice(0, 3) if k < 3 else slice(3, 6)
        gear[part] = frame[:, k % 3]
        ET.SubElement(act, "general", name=name, site=SITE, gear=fmt(gear), gainprm="1",
                      biasprm="0 0 0")


def add_wheel_sensors(root: ET.Element) -> None:
    """Hinge angle (rad, unwrapped) and speed (rad/s) relative to the platform."""
    sensor = _section(root, "sensor")
    ET.SubElement(sensor, "jointpos", name=ANGLE_SENSOR, joint=HINGE)
    ET.SubElement(sensor, "jointvel", name=SPEED_SENSOR, joint=HINGE)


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


def site_offset(root: ET.Element) -> np.ndarray:
    """(3,) wheel_com relative to the platform body frame origin (= its centre of mass)."""
    return _floats(_find(root, "site", SITE).get("pos"), [0, 0, 0])


#: Natural frequency of the prescribed-speed servo loop (Hz), critically damped. The servo
#: only removes drift: the motor's feedforward torque I dOmega/dt makes the wheel follow the
#: schedule by itself (no friction). A reaction wheel's speed loop is slow (~0.1-1 Hz); a
#: soft loop leaves the structure's modes as with a free wheel (it acts on the hinge only).
SERVO_BANDWIDTH_HZ = 1.0


@dataclass(frozen=True)
class RotorModel:
    """A generated run-up model and what driving it needs.

    Attributes:
      generated: MJCF and outputs; ``inputs`` are LOAD_ACTUATORS (mount-frame load channels).
      rotor: the rotor's mass properties as written (imbalanced for method physical).
      servo: hinge PD gains (prescribed speed) or None (torque control).
      frame: (3 x 3) mount frame e1, e2, a (columns) in platform axes.
      site_offset: (3,) wheel_com in the platform frame.
      rigid: the platform is fixed (rigid mount); loads must go in as xfrc_applied.
      physical: the rotor carries U_s, U_d in its mass properties.
    """

    generated: GeneratedModel
    rotor: RotorInertia
    servo: ServoGains | None
    frame: np.ndarray
    site_offset: np.ndarray
    rigid: bool
    physical: bool


def runup_mjcf(base: GeneratedModel, *, static: float, dynamic: float, physical: bool,
               prescribed: bool, rigid: bool, servo_hz: float = SERVO_BANDWIDTH_HZ) -> RotorModel:
    """Edit a generated isolator model for a run-up.

    Args:
      base: the isolator model (``isolator_mjcf``).
      static, dynamic: U_s (kg m), U_d (kg m^2) written into the rotor when ``physical``.
      physical: imbalance in the rotor's mass properties (else the rotor stays balanced).
      prescribed: add the hinge PD servo (else the motor alone: torque control).
      rigid: fix the platform to the ground and measure the mount load (outputs
        mount_force_*, mount_torque_*) instead of the isolator's outputs.
      servo_hz: servo loop natural frequency.
    """
    root = ET.fromstring(base.xml)
    balanced = rotor_inertia(root)
    inertia = set_rotor_imbalance(root, static, dynamic) if physical else balanced
    servo = ServoGains.for_bandwidth(inertia.spin_inertia, servo_hz) if prescribed else None
    add_spin_drive(root, servo)
    add_load_actuators(root)
    add_wheel_sensors(root)
    if rigid:
        outputs = tuple(fix_platform(root))
    else:
        # Run-up outputs are absolute (N, m/s^2), not per newton of drive.
        outputs = tuple(OutputSpec(o.name, o.unit.removesuffix("/N") or "1", o.terms,
                                   o.description) for o in base.outputs)
    generated = GeneratedModel(name=base.name, xml=to_text(root), inputs=LOAD_ACTUATORS,
                               outputs=outputs,
                               notes={**base.notes, "run_up": "rotor.runup_mjcf"})
    return RotorModel(generated=generated, rotor=inertia, servo=servo,
                      frame=mount_frame(root), site_offset=site_offset(root), rigid=rigid,
                      physical=physical)
