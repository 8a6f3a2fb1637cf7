"""MuJoCo's linearisation about wheels spinning steadily: the gyroscopic model a run-up's
predictions, Campbell diagram and speed-dependent FRFs use."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import mujoco
import numpy as np

from satsim import numerical
from satsim.modelgen import rotor
from satsim.simulation import linear
from satsim.simulation.plant import Plant


def wheel_names(model: mujoco.MjModel) -> tuple[rotor.WheelNames, ...]:
    """The wheels of a compiled run-up model (hinges ``<prefix>wheel_spin``), in model order."""
    joints = (model.joint(i).name for i in range(model.njnt))
    return tuple(rotor.WheelNames(p) for p in rotor.wheel_prefixes(joints))


def hinge_dof(model: mujoco.MjModel, prefix: str = "") -> int:
    return int(model.jnt_dofadr[model.joint(prefix + rotor.HINGE).id])


def hinge_dofs(model: mujoco.MjModel) -> np.ndarray:
    """DOF index of every wheel's hinge, wheels in model order."""
    return np.array([hinge_dof(model, n.prefix) for n in wheel_names(model)], dtype=int)


def linearize_spinning(plant: Plant, speed, *, coloured: bool = True) -> linear.LinearModel:
    """MuJoCo's linearisation about every wheel spinning steadily at ``speed`` (rad/s; a
    number for every wheel, or one per wheel in model order) relative to its platform,
    everything else at rest at qpos0 (an equilibrium for balanced rotors).

    C contains the gyroscopic coupling (d Coriolis / d qvel at the spinning state), K and C the
    spin servos (actuator forces are part of the dynamics: flg_actuation), B the generalised
    force per unit of each plant input (the load actuators). Same conventions as
    ``linear.linearize`` (``coloured`` as there); use balanced rotors (with imbalance the
    motion is periodic).
    """
    m = plant.model
    d = mujoco.MjData(m)
    mujoco.mj_resetData(m, d)
    qvel = np.zeros(m.nv)
    base_ctrl = np.zeros(m.nu)
    names = {m.actuator(i).name: i for i in range(m.nu)}
    wheels = wheel_names(m)
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (len(wheels),))
    for w, speed_w in zip(wheels, speeds):
        qvel[hinge_dof(m, w.prefix)] = speed_w
        if w.servo_speed in names:
            base_ctrl[names[w.servo_speed]] = speed_w
            base_ctrl[names[w.servo_angle]] = d.qpos[m.jnt_qposadr[m.joint(w.hinge).id]]
    return linear.linearize(plant, qvel=qvel, ctrl=base_ctrl, coloured=coloured)


@dataclass(frozen=True)
class SpinningLinearization:
    """MuJoCo's linearisation as a function of wheel speed, from two linearisations.

    The spin enters the equations of motion through Coriolis terms, quadratic in qvel: their
    velocity Jacobian (gyroscopic matrix) is linear in the spin speed, and for an axisymmetric
    rotor the position Jacobian does not depend on it. So every matrix is interpolated
    linearly between speeds 0 and ``speed_ref``; ``interpolation_error`` is the largest
    relative difference, at speed_ref / 2, between that and a direct linearisation.
    """

    rest: linear.LinearModel
    spinning: linear.LinearModel
    speed_ref: float
    interpolation_error: float

    def at(self, speed: float) -> linear.LinearModel:
        return _blend(self.rest, self.spinning, speed / self.speed_ref)


def _blend(a: linear.LinearModel, b: linear.LinearModel, x: float) -> linear.LinearModel:
    fields = ("M", "K", "C", "B", "Sq", "Sv", "Sa")
    return dataclasses.replace(a, **{f: getattr(a, f) + x * (getattr(b, f) - getattr(a, f))
                                     for f in fields})


@numerical.stage("linearisation about the spinning wheels")
def spinning_linearization(plant: Plant, speed_ref: float) -> SpinningLinearization:
    """Linearise at rest and at ``speed_ref`` (rad/s, > 0); check the blend at speed_ref / 2."""
    if speed_ref <= 0:
        raise ValueError(f"speed_ref must be > 0, got {speed_ref:g}")
    rest = linearize_spinning(plant, 0.0)
    spin = linearize_spinning(plant, speed_ref)
    mid = linearize_spinning(plant, 0.5 * speed_ref)
    blend = _blend(rest, spin, 0.5)
    err = 0.0
    for f in ("M", "K", "C", "B"):
        A, Bm = getattr(mid, f), getattr(blend, f)
        scale = max(np.max(np.abs(A)), 1e-300)
        err = max(err, float(np.max(np.abs(A - Bm)) / scale))
    return SpinningLinearization(rest, spin, float(speed_ref), err)


@numerical.stage("run-up linear prediction")
def output_response(lin: linear.LinearModel, freq_hz: float, force: np.ndarray) -> np.ndarray:
    """(n_outputs,) complex output amplitudes for inputs u(t) = Im(force e^{i w t}), force
    (n_inputs,) complex; like ``linear.frf`` for a combination of inputs. A force
    (n_inputs x k) gives (n_outputs x k), one column per load case (one factorisation)."""
    w = 2 * np.pi * freq_hz
    X = linear.steady_state(lin, freq_hz, force)
    s = (lin.Sq + 1j * w * lin.Sv - w**2 * lin.Sa) @ X
    return (lin.W0 + 1j * w * lin.W1) @ s + lin.Wu @ np.asarray(force, dtype=complex)
