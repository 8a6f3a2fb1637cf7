"""Campbell diagram of a run-up model and its order-line crossings: the damped modes of the
model linearised about the spinning wheels (``simulation.spinning``) against wheel speed,
each with its whirl sense, and where an order line h Omega / 2 pi crosses them within the
run, with how quasi-steady the crossing is."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.analysis.whirl import mode_whirl
from satsim.excitation.schedule import RAD_S_PER_RPM, SpeedSchedule
from satsim.scenario.schema import ProfileKind
from satsim.simulation import linear, spinning

#: Wheel speeds of the Campbell diagram (from rest to the top speed), and most DOFs for it
#: (dense eigenvalues of the state-space matrix at every speed). Larger models, and models
#: with several wheels (no single spin axis for the whirl sense), get the modes at rest
#: (``linear.modes``, sparse for big models) as horizontal lines, up to CAMPBELL_FMAX_FACTOR
#: times the highest order frequency, above CAMPBELL_MIN_HZ (rigid-body modes, free spins).
CAMPBELL_SPEEDS = 41
CAMPBELL_MAX_NV = 400
CAMPBELL_FMAX_FACTOR = 1.25
CAMPBELL_MIN_HZ = 0.1
CAMPBELL_FIRST_COUNT = 40
#: A resonance crossing counts as quasi-steady when the time the order spends inside the
#: mode's half-power band, 2 zeta f / r (r = sweep rate of the order's frequency, Hz/s), is
#: at least this many decay time constants 1 / (zeta omega): r <= 4 pi zeta^2 f^2 / 10.
QUASI_STEADY_MIN_RATIO = 10.0


@dataclass(frozen=True)
class Campbell:
    """Damped natural frequencies of the spinning model against wheel speed.

    Attributes:
      rpm: (n_speeds,); freqs_hz, damping_ratios: (n_speeds x n_modes) sorted by frequency
      at each speed; whirl: (n_speeds x n_modes) +1 forward, -1 backward, 0 neither.
      spinning: the modes come from the model linearised while spinning at every speed;
      False: the modes at rest, repeated (horizontal lines; no gyroscopic shift, no whirl).
    """

    rpm: np.ndarray
    freqs_hz: np.ndarray
    damping_ratios: np.ndarray
    whirl: np.ndarray
    spinning: bool = True


@dataclass(frozen=True)
class Crossing:
    """An order line crossing a mode during the run: where and how fast.

    ratio = (2 zeta f / r) / (1 / (zeta omega)) = 4 pi zeta^2 f^2 / r: time in the half-power
    band over the decay time; cycles = f * 2 zeta f / r: cycles spent in the band.
    """

    order: float
    mode: int
    rpm: float
    freq_hz: float
    damping_ratio: float
    whirl: int
    sweep_rate_hz_s: float
    ratio: float
    cycles_in_band: float

    @property
    def quasi_steady(self) -> bool:
        return self.ratio >= QUASI_STEADY_MIN_RATIO


def _spinning_campbell(slin: spinning.SpinningLinearization, top_speed: float,
                       rot_dofs: np.ndarray, axis: np.ndarray) -> Campbell | None:
    """Modes of the spinning model at CAMPBELL_SPEEDS speeds from rest to ``top_speed``.

    rot_dofs: (3,) DOFs of the platform's rotation (free joint, world-aligned at qpos0);
    axis: (3,) the spin axis in world axes (whirl sense).
    """
    speeds = np.linspace(0.0, top_speed, CAMPBELL_SPEEDS)
    lins = [slin.at(w) for w in speeds]
    rows = [_modes(lin) for lin in lins]
    n = min(len(r[0]) for r in rows)
    if n == 0:
        return None
    f = np.array([r[0][:n].imag / (2 * np.pi) for r in rows])
    z = np.array([-r[0][:n].real / np.abs(r[0][:n]) for r in rows])
    wh = np.array([mode_whirl(r[1][:, :n], lin.M, rot_dofs, axis)
                   for r, lin in zip(rows, lins)])
    return Campbell(rpm=speeds / RAD_S_PER_RPM, freqs_hz=f, damping_ratios=z, whirl=wh)


def _resting_campbell(lin: linear.LinearModel, top_speed: float,
                      fmax_hz: float) -> Campbell | None:
    """The modes at rest (``linear.modes``: sparse shift-invert for big models) between
    CAMPBELL_MIN_HZ and ``fmax_hz``, as constant lines from rest to ``top_speed``."""
    if lin.nv <= linear.DENSE_MODES_MAX_NV:
        md = linear.modes(lin)  # all of them: one dense solve
    else:
        count = CAMPBELL_FIRST_COUNT
        while True:  # sparse: more modes until they pass fmax_hz
            md = linear.modes(lin, min(count, lin.nv - 2))
            if md.frequencies_hz[-1] > fmax_hz or len(md.frequencies_hz) >= lin.nv - 2:
                break
            count *= 2
    f, z = md.frequencies_hz, md.damping_ratios
    keep = (f > CAMPBELL_MIN_HZ) & (f <= fmax_hz) & np.isfinite(z)
    if not keep.any():
        return None
    rows = np.array([f[keep], f[keep]])
    damp = np.array([z[keep], z[keep]])
    return Campbell(rpm=np.array([0.0, top_speed / RAD_S_PER_RPM]), freqs_hz=rows,
                    damping_ratios=damp, whirl=np.zeros(rows.shape, dtype=int), spinning=False)


def campbell(plant, slin: spinning.SpinningLinearization, top_speed: float,
             fmax_hz: float) -> Campbell | None:
    """Modes against speed: the spinning model's at every speed for one wheel on a free
    platform and nv <= CAMPBELL_MAX_NV, else the modes at rest (see CAMPBELL_MAX_NV)."""
    rot_dofs, axis = _platform_rotation(plant)
    if len(spinning.wheel_names(plant.model)) == 1 and slin.rest.nv <= CAMPBELL_MAX_NV \
            and len(rot_dofs) == 3:
        return _spinning_campbell(slin, top_speed, rot_dofs, axis)
    return _resting_campbell(slin.rest, top_speed, fmax_hz)


def _platform_rotation(plant) -> tuple[np.ndarray, np.ndarray]:
    """Rotation DOFs of the first wheel's platform free joint (empty if fixed) and its world
    spin axis."""
    m = plant.model
    names = spinning.wheel_names(m)[0]
    body = m.body(names.platform).id
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    wheel = m.body(names.wheel).id
    axis = d.xmat[wheel].reshape(3, 3)[:, 2].copy()
    j = m.body_jntadr[body]
    if m.body_jntnum[body] != 1 or m.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE:
        return np.zeros(0, dtype=int), axis
    return m.jnt_dofadr[j] + np.arange(3, 6), axis


def _modes(lin: linear.LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """Oscillating poles (Im s > 0) by frequency, and their qvel-space eigenvectors."""
    nv = lin.nv
    s, V = np.linalg.eig(linear.state_matrix(lin))
    keep = s.imag > 1e-6 * (1.0 + np.abs(s))
    s, V = s[keep], V[:nv, keep]
    order = np.argsort(s.imag)
    return s[order], V[:, order]


def crossings(camp: Campbell | None, schedule: SpeedSchedule, orders,
              profile_kind: ProfileKind) -> tuple[Crossing, ...]:
    """Order lines crossing the Campbell curves inside the run's speed range."""
    if camp is None:
        return ()
    t = np.linspace(0.0, schedule.duration, 4001)
    _, omega, alpha = schedule(t)
    lo, hi = float(omega.min()), float(omega.max())
    speeds = camp.rpm * RAD_S_PER_RPM
    out = []
    for h in orders:
        for j in range(camp.freqs_hz.shape[1]):
            g = h * speeds / (2 * np.pi) - camp.freqs_hz[:, j]
            for k in np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0):
                x = g[k] / (g[k] - g[k + 1])
                w = speeds[k] + x * (speeds[k + 1] - speeds[k])
                if not lo <= w <= hi:
                    continue
                f = h * w / (2 * np.pi)
                zeta = float(camp.damping_ratios[k, j] + x * (camp.damping_ratios[k + 1, j]
                                                             - camp.damping_ratios[k, j]))
                # Rate at which the order's frequency sweeps past the mode: its own slope
                # against speed counts (d/dt (h Omega / 2 pi - f_mode(Omega))).
                dfdw = (camp.freqs_hz[k + 1, j] - camp.freqs_hz[k, j]) / (speeds[k + 1] - speeds[k])
                i = int(np.argmin(np.abs(omega - w)))
                ramp = profile_kind == ProfileKind.LINEAR
                rate = abs((h / (2 * np.pi) - dfdw) * alpha[i]) if ramp else 0.0
                ratio = np.inf if rate == 0 else 4 * np.pi * zeta**2 * f**2 / rate
                cycles = np.inf if rate == 0 else f * 2 * zeta * f / rate
                out.append(Crossing(float(h), j, w / RAD_S_PER_RPM, f, zeta, int(camp.whirl[k, j]),
                                    rate, float(ratio), float(cycles)))
    return tuple(sorted(out, key=lambda c: (c.order, c.rpm)))


def at_rest(camp: Campbell) -> Campbell:
    """The Campbell data of a wheel that does not spin: the at-rest modes at every speed."""
    n = len(camp.rpm)
    return Campbell(rpm=camp.rpm, freqs_hz=np.repeat(camp.freqs_hz[:1], n, axis=0),
                    damping_ratios=np.repeat(camp.damping_ratios[:1], n, axis=0),
                    whirl=np.zeros_like(camp.whirl), spinning=False)


def campbell_note(camp: Campbell | None, nv: int, wheels: int) -> str:
    if camp is None:
        return "none (rigid mount: no structural modes)"
    if camp.spinning:
        return (f"spinning: damped modes of the model linearised at {CAMPBELL_SPEEDS} speeds "
                "(dense state-space eigenvalues)")
    why = (f"{wheels} wheels (no single spin axis for a whirl sense)" if wheels > 1
           else f"nv = {nv} > {CAMPBELL_MAX_NV}")
    return (f"at rest: {camp.freqs_hz.shape[1]} modes of the model linearised at rest "
            f"(linear.modes; modal damping phi^T C phi / 2 omega where sparse) drawn as "
            f"horizontal lines, because of {why}; the gyroscopic shift of the wheel-unit modes "
            f"with speed is not shown, crossings and near_resonance use the at-rest modes")
