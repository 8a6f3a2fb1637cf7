"""Linearisation of a compiled MuJoCo model: M, K, C from MuJoCo, modes and frequency-domain FRFs.

M comes from ``mj_fullM``; K, C and the sensor maps are the finite-difference Jacobians of
MuJoCo's own inverse dynamics (``mjd_inverseFD``), so they are what MuJoCo integrates, not
numbers copied from the scenario.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import mujoco
import numpy as np
import scipy.linalg

from satsim.simulation.plant import Plant

#: Finite-difference step for mjd_inverseFD (m or rad). The passive forces of springs are
#: linear, so the step only trades truncation of geometric nonlinearity (O(eps)) against
#: round-off (O(1e-16/eps)); 1e-6 keeps both below 1e-8 relative.
FD_EPS = 1e-6


@dataclass(frozen=True)
class LinearModel:
    """M qdd + C qd + K q = B u;  y = W (Sq q + Sv qd + Sa qdd).

    Shapes: M, K, C (nv x nv); B (nv x nu); Sq, Sv, Sa (nsensordata x nv);
    W (n_outputs x nsensordata).
    """

    M: np.ndarray
    K: np.ndarray
    C: np.ndarray
    B: np.ndarray
    Sq: np.ndarray
    Sv: np.ndarray
    Sa: np.ndarray
    W: np.ndarray

    @property
    def nv(self) -> int:
        return self.M.shape[0]


def linearize(plant: Plant) -> LinearModel:
    """Linearise about the model's reference configuration (qpos0, zero velocity)."""
    m = copy.copy(plant.model)
    # Inverse dynamics is integrator-independent except for RK4, which mjd_inverseFD rejects.
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
    d = mujoco.MjData(m)
    mujoco.mj_resetData(m, d)
    mujoco.mj_forward(m, d)
    nv, ns = m.nv, m.nsensordata
    M = np.zeros((nv, nv))
    mujoco.mj_fullM(m, d, M)
    DfDq, DfDv, DfDa = (np.zeros((nv, nv)) for _ in range(3))
    DsDq, DsDv, DsDa = (np.zeros((nv, ns)) for _ in range(3))
    d.qacc[:] = 0
    mujoco.mjd_inverseFD(m, d, FD_EPS, True, DfDq, DfDv, DfDa, DsDq, DsDv, DsDa, None)
    # Generalised force per unit control of each drive input (unit-gain force actuators).
    B = np.zeros((nv, len(plant.actuator_ids)))
    for j, act in enumerate(plant.actuator_ids):
        d.ctrl[:] = 0
        d.ctrl[act] = 1.0
        mujoco.mj_forward(m, d)
        B[:, j] = d.qfrc_actuator
    return LinearModel(M=M, K=DfDq.T.copy(), C=DfDv.T.copy(), B=B,
                       Sq=DsDq.T.copy(), Sv=DsDv.T.copy(), Sa=DsDa.T.copy(), W=plant.weights)


def steady_state(lin: LinearModel, freq_hz: float, force: np.ndarray) -> np.ndarray:
    """Complex displacement amplitudes X (nv,) for drive u(t) = Im(force e^{iwt})."""
    w = 2 * np.pi * freq_hz
    Z = lin.K - w**2 * lin.M + 1j * w * lin.C
    return np.linalg.solve(Z, lin.B @ np.asarray(force, dtype=complex))


def frf(lin: LinearModel, freqs_hz: np.ndarray, input_index: int = 0) -> np.ndarray:
    """Output per unit input, complex, (n_freqs x n_outputs)."""
    out = np.empty((len(freqs_hz), lin.W.shape[0]), dtype=complex)
    u = np.zeros(lin.B.shape[1])
    u[input_index] = 1.0
    for i, f in enumerate(freqs_hz):
        w = 2 * np.pi * f
        X = steady_state(lin, f, u)
        out[i] = lin.W @ ((lin.Sq + 1j * w * lin.Sv - w**2 * lin.Sa) @ X)
    return out


@dataclass(frozen=True)
class Modes:
    """Modal data, sorted by frequency.

    Attributes:
      frequencies_hz: (n,) undamped natural frequencies from K phi = w^2 M phi.
      shapes: (nv x n) mass-normalised undamped mode shapes.
      damping_ratios: (n,) from the complex eigenvalues of the damped system (-Re s / |s|),
        paired with the undamped modes in order of |s|.
      damped_frequencies_hz: (n,) |Im s| / 2 pi of the same poles.
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    damping_ratios: np.ndarray
    damped_frequencies_hz: np.ndarray


def _symmetric(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + A.T)


def modes(lin: LinearModel, count: int | None = None) -> Modes:
    """Undamped modes and damping ratios of the linearised model (dense; small models)."""
    n = lin.nv if count is None else min(count, lin.nv)
    lam, phi = scipy.linalg.eigh(_symmetric(lin.K), _symmetric(lin.M), subset_by_index=[0, n - 1])
    freqs = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    zeta, fd = _damping(lin, n)
    return Modes(frequencies_hz=freqs, shapes=phi, damping_ratios=zeta, damped_frequencies_hz=fd)


def _damping(lin: LinearModel, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Damping ratios from the state-space poles, lowest |s| first."""
    nv = lin.nv
    Minv = np.linalg.inv(lin.M)
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)], [-Minv @ lin.K, -Minv @ lin.C]])
    poles = np.linalg.eigvals(A)
    oscill = poles[poles.imag > 1e-9 * np.max(np.abs(poles) + 1.0)]
    real = np.sort(poles[np.abs(poles.imag) <= 1e-9 * np.max(np.abs(poles) + 1.0)].real)
    pairs = [(abs(s), -s.real / abs(s), abs(s.imag)) for s in oscill]
    # Overdamped modes show as two real poles: pair neighbours, w = sqrt(s1 s2).
    for a, b in zip(real[::2], real[1::2]):
        wn = np.sqrt(a * b) if a * b > 0 else 0.0
        pairs.append((wn, -(a + b) / (2 * wn) if wn > 0 else np.inf, 0.0))
    pairs.sort()
    pairs = pairs[:n] + [(np.nan, np.nan, np.nan)] * max(0, n - len(pairs))
    zeta = np.array([p[1] for p in pairs])
    fd = np.array([p[2] for p in pairs]) / (2 * np.pi)
    return zeta, fd


def max_angular_frequency(lin: LinearModel) -> float:
    """Largest undamped natural angular frequency (rad/s): sets the explicit step limit 2/w."""
    lam = scipy.linalg.eigh(_symmetric(lin.K), _symmetric(lin.M), eigvals_only=True,
                            subset_by_index=[lin.nv - 1, lin.nv - 1])
    return float(np.sqrt(max(lam[0], 0.0)))
