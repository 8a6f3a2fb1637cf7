"""Run-up pipeline: scenario -> imbalanced, driven wheel model(s) -> rollout -> order tracks.

``run_runup`` runs ``analysis.method: run_up`` scenarios on a flywheel model (``isolator``:
one wheel; ``cube``: one per wheel unit): every wheel follows ``analysis.run_up.profile``
(one speed schedule), each from its own starting angle (``wheel_phases``), with
``excitation.imbalance`` loads (applied as controls, or carried by the rotors' mass
properties). The responses are order-tracked against wheel speed, and each tracked point
sits beside the steady-state prediction of MuJoCo's model linearised about the spinning
wheels (``linear``: the FRF of every wheel's load channels times that wheel's load phasors,
summed) and, for an isolator on rigid ground, the analytic platform on legs with the
gyroscopic matrix (``exact``). No files are written here (``satsim.outputs.runup_files``
writes them).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from satsim.analysis import order_tracking as ot
from satsim.errors import ScenarioError
from satsim.modelgen import GeneratedModel, generate, rotor
from satsim.modelgen.isolator import isolator_geometry, spin_axis
from satsim.progress import SILENT, Progress
from satsim.scenario.schema import (
    CubeModel,
    ImbalanceMethod,
    InitialState,
    IsolatorModel,
    Method,
    Scenario,
    wheel_count,
)
from satsim.simulation import linear
from satsim.simulation import runup as sim
from satsim.simulation.dwell import divergence_message
from satsim.simulation.plant import compile_plant
from satsim.simulation.stepping import state_at
from satsim.simulation.threads import one_thread
from satsim.theory import hexapod as hx
from satsim.theory import spinning_hexapod as sh
from satsim.theory.imbalance import WheelDisturbance, disturbance_model, order_phasors

#: Order-tracking window on a sweep (revolutions of the wheel) and its hop. Four turns
#: separate integer orders under a Hann weighting while the speed changes little within a
#: window (<= 1.4 % at 1000 rpm on the shipped 1000 -> 8000 rpm, 20 s sweep).
WINDOW_REVOLUTIONS = 4.0
WINDOW_HOP = 2.0
#: Fewest samples kept per period of the highest tracked or applied frequency.
SAMPLES_PER_PERIOD = 16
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
#: Seed-sequence key of the default wheel phases (kept apart from the harmonic phases, which
#: use the bare seed): wheel 0 at 0, the others uniform in [0, 2 pi).
WHEEL_PHASE_STREAM = 1
#: Waterfall: slices over the run; each slice lasts this many revolutions at the lowest
#: speed (at least WATERFALL_MIN_WINDOW_S, at most a quarter of the run).
WATERFALL_SLICES = 60
WATERFALL_REVOLUTIONS = 8.0
WATERFALL_MIN_WINDOW_S = 0.1
#: A resonance crossing counts as quasi-steady when the time the order spends inside the
#: mode's half-power band, 2 zeta f / r (r = sweep rate of the order's frequency, Hz/s), is
#: at least this many decay time constants 1 / (zeta omega): r <= 4 pi zeta^2 f^2 / 10.
QUASI_STEADY_MIN_RATIO = 10.0
#: Modes count as resonances (for near_resonance) up to this damping ratio: above it the
#: response has no marked peak (none at all for zeta > 1/sqrt(2)). "Near" = the order's
#: frequency within f_n (1 +- 2 zeta): twice the half-power half-width.
RESONANCE_MAX_DAMPING = 0.3
RESONANCE_HALF_WIDTHS = 2.0
#: Where an order line crosses a mode faster than quasi-steady, the response does not follow
#: the steady state: near the mode and after the crossing, while the mode rings freely (decay
#: time 1 / (zeta omega)) and the order moves on. "Near" is the wider of the band
#: f_n +- RESONANCE_HALF_WIDTHS zeta f_n and f_n +- sqrt(r): a fast sweep (rate r, Hz/s)
#: spreads the resonance over about sqrt(r) Hz, the frequency it sweeps in the time 1/sqrt(r)
#: an undamped mode needs to build up (measured on the rigid cube: errors up to 2.8 dB at
#: 2 Hz below an 80 Hz plate mode with zeta 0.008, r = 19.4 Hz/s). Windows there, or up to
#: this many decay times after the crossing, are flagged ``sweep_transient`` (e^-5 < 1 %).
RINGING_DECAY_TIMES = 5.0
#: Outputs whose predicted order amplitude is below this fraction of the largest output of
#: the same unit are left out of dB error measures (e.g. the axial force of a radial load).
NEGLIGIBLE_FRACTION = 1e-3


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


@dataclass(frozen=True)
class RunUpResult:
    """Everything a run-up produced.

    Attributes:
      scenario, generated: the scenario and the simulated model.
      record: decimated time series (sim.RunUpRecord); with outputs.log.mcap or .rerun on,
        its ``trace`` holds the frames for the logs (sim.log_steps).
      track: order tracks (analysis.order_tracking.OrderTrack), n_win windows x n_ord orders.
      output_names, output_units: (n_out,) as in the model (units N, m/s^2, N m).
      linear: (n_win x n_ord x n_out) complex steady-state prediction of the linearised
        spinning MuJoCo model under the disturbance model (every wheel's loads with its
        phase), at each window's speed.
      at_rest: same from the model linearised with the wheel at rest (no gyroscopic coupling):
        the paper's unit-force FRF times the imbalance loads; None on a rigid mount.
      exact: same from the analytic platform on legs (rigid ground; NaN where an output has no
        analytic counterpart), or None.
      near_resonance: (n_win x n_ord) bool: the order's frequency is inside the half-power band
        of a mode of the spinning model there.
      sweep_transient: (n_win x n_ord) bool: near a mode that the order crosses faster than
        quasi-steady, or within RINGING_DECAY_TIMES decay times after it (see
        RINGING_DECAY_TIMES): where a sweep cannot follow the steady state.
      campbell: modal frequencies against speed (None where the model has no modes or is too
        big); crossings: order-line crossings within the run.
      waterfalls: output name -> short-time spectra against speed.
      disturbance: the disturbance model used (the same for every wheel); phases_rad:
        (n_wheels,) each wheel's angle at t = 0 (the track's phase reference is the
        schedule's angle phi, phi(0) = 0; wheel w turns at phases_rad[w] + phi).
      steps: time steps; wall_time_s; stage_times_s: wall time of each stage (s).
    """

    scenario: Scenario
    generated: GeneratedModel
    record: sim.RunUpRecord
    track: ot.OrderTrack
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    linear: np.ndarray
    at_rest: np.ndarray | None
    exact: np.ndarray | None
    near_resonance: np.ndarray
    sweep_transient: np.ndarray
    campbell: Campbell | None
    crossings: tuple[Crossing, ...]
    waterfalls: dict[str, ot.Waterfall]
    disturbance: WheelDisturbance
    phases_rad: np.ndarray
    steps: int
    wall_time_s: float
    notes: dict[str, str] = field(default_factory=dict)
    stage_times_s: dict[str, float] = field(default_factory=dict)


def mount_of(scenario: Scenario) -> str:
    """'rigid' or 'isolator': ``model.mount`` where the schema has it (default isolator)."""
    return str(getattr(scenario.model, "mount", "isolator"))


#: Where a run-up's wheels may be mounted (``model.mount``, or run_runup's ``mount``).
MOUNTS = ("isolator", "rigid")


def check_runup(scenario: Scenario, *, mount: str | None = None) -> None:
    """Refuse a run-up that cannot run, before any stepping: what needs the model or the
    speed schedule (the schema has checked the rest: excitation, model kind, time step).

    Raises:
      ScenarioError: one line per problem, each naming its key path (``mount``: run_runup's
        argument of that name), the bad value and what is allowed.
    """
    mount = mount_of(scenario) if mount is None else mount
    a, model = scenario.analysis, scenario.model
    problems = []
    if a.method is not Method.RUN_UP:
        problems.append(f"analysis.method: {a.method.value!r} is not a run-up; allowed: "
                        f"'run_up'")
    if mount not in MOUNTS:
        problems.append(f"model.mount: {mount!r} is not allowed; allowed: 'isolator', 'rigid'")
    elif mount == "rigid" and not isinstance(model, IsolatorModel):
        problems.append("model.mount: 'rigid' mounts a single wheel on the ground; allowed "
                        "with model.kind: 'isolator' only")
    elif mount == "rigid" and model.plate is not None:
        problems.append("model.mount: 'rigid' mounts the wheel on the ground; remove model.plate")
    rpm = a.run_up.top_speed_rpm()
    if isinstance(model, CubeModel) and a.run_up.motor_reaction == "structure":
        h = wheel_momentum(model, rpm * sim.RPM)
        problems.append(
            f"analysis.run_up.motor_reaction: 'structure' lets the wheels' spin-up torque turn "
            f"the free-floating cube (net wheel momentum {np.linalg.norm(h):.3g} N m s at "
            f"{rpm:g} rpm), and the order tracks and linear "
            f"predictions assume it at rest; allowed for model.kind 'cube': 'inertial' (an "
            f"ideal attitude control absorbs the spin-up momentum)")
    problems += window_problems(scenario)
    if problems:
        raise ScenarioError(problems)


def settling_time(scenario: Scenario) -> float:
    """Time (s) before order tracking starts: the larger of ``analysis.settle.min_time_s``
    and ``analysis.settle.cycles`` revolutions at the start speed."""
    a = scenario.analysis
    w0 = a.run_up.profile.start_rpm * sim.RPM
    return max(a.settle.min_time_s, a.settle.cycles * 2 * np.pi / w0)


def window_problems(scenario: Scenario) -> list[str]:
    """Why the sweep leaves no order-tracking window after settling (the windows ``_windows``
    takes from the record, predicted from the speed schedule); [] when it leaves some."""
    prof = scenario.analysis.run_up.profile
    schedule = sim.speed_schedule(prof)
    settle_t = settling_time(scenario)
    if prof.kind == "linear":
        hop, span = 2 * np.pi * WINDOW_HOP, 2 * np.pi * WINDOW_REVOLUTIONS
        phi_settle = float(schedule(min(settle_t, prof.duration_s))[0])
        phi_end = float(schedule(prof.duration_s)[0])
        first = np.ceil(phi_settle / hop - 1e-9) * hop
        if settle_t < prof.duration_s and first + span <= phi_end:
            return []
        revs = max(phi_end - phi_settle, 0.0) / (2 * np.pi)
        return [f"analysis.run_up.profile.duration_s: {prof.duration_s:g} s leaves no "
                f"{WINDOW_REVOLUTIONS:g}-revolution order-tracking window after settling "
                f"({settle_t:g} s, analysis.settle): the wheel turns {revs:.3g} revolutions "
                f"after it; allowed: at least {WINDOW_REVOLUTIONS + WINDOW_HOP:g} (windows "
                f"start every {WINDOW_HOP:g}); lengthen duration_s or shorten analysis.settle"]
    for t0, t1, level in schedule.plateaus:
        steady = t1 - (t0 + settle_t)
        if steady <= 0:
            return [f"analysis.settle: settling time {settle_t:g} s is longer than a plateau's "
                    f"steady part ({t1 - t0:.4g} s); lengthen "
                    f"analysis.run_up.profile.duration_s, lower analysis.run_up.profile.steps "
                    f"or shorten analysis.settle.min_time_s"]
        if level * steady < 2 * np.pi:
            return [f"analysis.run_up.profile.duration_s: the plateau at {level / sim.RPM:g} rpm "
                    f"turns the wheel {level * steady / (2 * np.pi):.3g} revolutions after "
                    f"settling; allowed: at least 1; lengthen duration_s, lower "
                    f"analysis.run_up.profile.steps or shorten analysis.settle"]
    return []


def wheel_momentum(model: CubeModel, speed: float) -> np.ndarray:
    """(3,) total angular momentum (N m s) of the cube's wheels all spinning at ``speed``
    (rad/s) about their axes: sum I_p a_w Omega."""
    total = np.zeros(3)
    for unit in model.wheels:
        polar, _ = hx.cylinder_inertia(unit.flywheel.mass, unit.flywheel.radius,
                                       unit.flywheel.thickness)
        total += polar * speed * spin_axis(unit.flywheel)
    return total


def wheel_phases(scenario: Scenario) -> np.ndarray:
    """(n_wheels,) each wheel's angle at t = 0 (rad): ``excitation.imbalance.phases_deg``, or
    by default wheel 0 at 0 and the others uniform in [0, 2 pi) from
    ``numpy.random.default_rng([seed, WHEEL_PHASE_STREAM])`` (a single wheel: 0)."""
    imb = scenario.excitation.imbalance
    n = wheel_count(scenario.model)
    if imb.phases_deg is not None:
        return np.radians(np.asarray(imb.phases_deg, dtype=float))
    rng = np.random.default_rng([imb.seed, WHEEL_PHASE_STREAM])
    return np.concatenate([[0.0], rng.uniform(0.0, 2 * np.pi, size=max(n - 1, 0))])


def load_phasors(dist: WheelDisturbance, order: float, speed: float,
                 phases: np.ndarray) -> np.ndarray:
    """(6 n_wheels,) complex load amplitudes of every wheel (CHANNELS order, wheels in order)
    at constant ``speed``: wheel w's loads are Im(L_w e^{i h phi}) with phi the schedule's
    angle, L_w = order_phasors(...) e^{i h phase_w}."""
    L = order_phasors(dist, order, speed)
    return np.concatenate([L * np.exp(1j * order * p) for p in np.atleast_1d(phases)])


def _oracle(scenario: Scenario, model: rotor.RotorModel) -> sh.SpinningPlatform | None:
    """The analytic spinning platform on legs for an isolator on rigid ground."""
    m = scenario.model
    if not isinstance(m, IsolatorModel) or model.rigid or m.plate is not None:
        return None
    iso, w = m.isolator, m.flywheel
    geo = isolator_geometry(iso, w)
    ip, it = hx.cylinder_inertia(iso.platform_mass, iso.platform_radius, iso.platform_thickness)
    wp, wt = hx.cylinder_inertia(w.mass, w.radius, w.thickness)
    servo = model.servo
    return sh.SpinningPlatform(
        base=geo.base, platform=geo.platform, leg_stiffness=iso.leg_stiffness,
        leg_damping=iso.leg_damping, platform_mass=iso.platform_mass,
        platform_com=geo.platform_com, platform_inertia=np.diag([it, ip, it]),
        rotor_mass=w.mass, rotor_center=geo.wheel_center, spin_axis=geo.spin_axis,
        rotor_polar=wp, rotor_transverse=wt,
        servo_stiffness=servo.kp if servo else 0.0, servo_damping=servo.kv if servo else 0.0)


def _rigid_prediction(model: rotor.RotorModel, L: np.ndarray) -> np.ndarray:
    """Mount force and torque (world axes) of mount-frame load phasors L (6,)."""
    return np.concatenate([model.frame @ L[:3], model.frame @ L[3:]])


def _initial_state(plant, lin: linear.LinearModel | None, dist: WheelDisturbance,
                   speed: float, orders, phases: np.ndarray, *, spin: bool = True) -> np.ndarray:
    """Wheels at ``speed``, each at its starting angle (at rest at angle 0 if not ``spin``);
    the structure in the linearised model's steady state under the loads at ``speed`` (if
    lin)."""
    m = plant.model
    dq = np.zeros(m.nv)
    qvel = np.zeros(m.nv)
    if lin is not None:
        for h in orders:
            L = load_phasors(dist, h, speed, phases)
            if not np.any(L):
                continue
            X = linear.steady_state(lin, h * speed / (2 * np.pi), L)
            dq += X.imag
            qvel += (1j * h * speed * X).imag
    if spin:
        hinges = sim.hinge_dofs(m)
        qvel[hinges] += speed
        dq[hinges] += phases
    return state_at(m, dq, qvel)


def _spinning_campbell(slin: sim.SpinningLinearization, top_speed: float,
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
    wh = np.array([sh.mode_whirl(r[1][:, :n], lin.M, rot_dofs, axis)
                   for r, lin in zip(rows, lins)])
    return Campbell(rpm=speeds / sim.RPM, freqs_hz=f, damping_ratios=z, whirl=wh)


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
    return Campbell(rpm=np.array([0.0, top_speed / sim.RPM]), freqs_hz=rows,
                    damping_ratios=damp, whirl=np.zeros(rows.shape, dtype=int), spinning=False)


def _campbell(plant, slin: sim.SpinningLinearization, top_speed: float,
              fmax_hz: float) -> Campbell | None:
    """Modes against speed: the spinning model's at every speed for one wheel on a free
    platform and nv <= CAMPBELL_MAX_NV, else the modes at rest (see CAMPBELL_MAX_NV)."""
    rot_dofs, axis = _platform_rotation(plant)
    if len(sim.wheel_names(plant.model)) == 1 and slin.rest.nv <= CAMPBELL_MAX_NV \
            and len(rot_dofs) == 3:
        return _spinning_campbell(slin, top_speed, rot_dofs, axis)
    return _resting_campbell(slin.rest, top_speed, fmax_hz)


def _platform_rotation(plant) -> tuple[np.ndarray, np.ndarray]:
    """Rotation DOFs of the first wheel's platform free joint (empty if fixed) and its world
    spin axis."""
    m = plant.model
    names = sim.wheel_names(m)[0]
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
    A = np.block([[np.zeros((nv, nv)), np.eye(nv)],
                  [-np.linalg.solve(lin.M, lin.K), -np.linalg.solve(lin.M, lin.C)]])
    s, V = np.linalg.eig(A)
    keep = s.imag > 1e-6 * (1.0 + np.abs(s))
    s, V = s[keep], V[:nv, keep]
    order = np.argsort(s.imag)
    return s[order], V[:, order]


def _crossings(camp: Campbell | None, schedule: sim.SpeedSchedule, orders,
               profile_kind: str) -> tuple[Crossing, ...]:
    """Order lines crossing the Campbell curves inside the run's speed range."""
    if camp is None:
        return ()
    t = np.linspace(0.0, schedule.duration, 4001)
    _, omega, alpha = schedule(t)
    lo, hi = float(omega.min()), float(omega.max())
    speeds = camp.rpm * sim.RPM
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
                rate = abs((h / (2 * np.pi) - dfdw) * alpha[i]) if profile_kind == "linear" else 0.0
                ratio = np.inf if rate == 0 else 4 * np.pi * zeta**2 * f**2 / rate
                cycles = np.inf if rate == 0 else f * 2 * zeta * f / rate
                out.append(Crossing(float(h), j, w / sim.RPM, f, zeta, int(camp.whirl[k, j]),
                                    rate, float(ratio), float(cycles)))
    return tuple(sorted(out, key=lambda c: (c.order, c.rpm)))


def _at_rest(camp: Campbell) -> Campbell:
    """The Campbell data of a wheel that does not spin: the at-rest modes at every speed."""
    n = len(camp.rpm)
    return Campbell(rpm=camp.rpm, freqs_hz=np.repeat(camp.freqs_hz[:1], n, axis=0),
                    damping_ratios=np.repeat(camp.damping_ratios[:1], n, axis=0),
                    whirl=np.zeros_like(camp.whirl), spinning=False)


def _near_resonance(track: ot.OrderTrack, camp: Campbell | None) -> np.ndarray:
    """(n_win x n_ord): the order frequency lies within f_n (1 +- 2 zeta) of a mode with
    zeta <= RESONANCE_MAX_DAMPING (Campbell curves interpolated to each window's speed)."""
    out = np.zeros((len(track.time_s), len(track.orders)), dtype=bool)
    if camp is None:
        return out
    for j in range(camp.freqs_hz.shape[1]):
        fn = np.interp(track.rpm, camp.rpm, camp.freqs_hz[:, j])[:, None]
        z = np.interp(track.rpm, camp.rpm, camp.damping_ratios[:, j])[:, None]
        hit = np.abs(track.frequency_hz - fn) <= RESONANCE_HALF_WIDTHS * z * fn
        out |= hit & (z <= RESONANCE_MAX_DAMPING)
    return out


def _sweep_transients(track: ot.OrderTrack, crossings: tuple[Crossing, ...]) -> np.ndarray:
    """(n_win x n_ord): windows near a mode crossed faster than quasi-steady or up to
    RINGING_DECAY_TIMES decay times 1 / (zeta omega) after the crossing (its time from the
    tracked speeds); see RINGING_DECAY_TIMES."""
    out = np.zeros((len(track.time_s), len(track.orders)), dtype=bool)
    order = np.argsort(track.rpm)
    for c in crossings:
        if c.quasi_steady or not c.damping_ratio > 0:
            continue
        j = int(np.argmin(np.abs(track.orders - c.order)))
        half = max(RESONANCE_HALF_WIDTHS * c.damping_ratio * c.freq_hz,
                   np.sqrt(c.sweep_rate_hz_s))
        band = np.abs(track.frequency_hz[:, j] - c.freq_hz) <= half
        t_c = np.interp(c.rpm, track.rpm[order], track.time_s[order])
        tau = 1.0 / (c.damping_ratio * 2 * np.pi * c.freq_hz)
        out[:, j] |= band | ((track.time_s >= t_c)
                             & (track.time_s <= t_c + RINGING_DECAY_TIMES * tau))
    return out


def runup_model(scenario: Scenario, *, mount: str | None = None,
                balanced: bool = False) -> rotor.RotorModel:
    """The MJCF a run-up simulates (``balanced``: the same without the rotor's imbalance, the
    model that is linearised); for ``satsim generate`` and model checks."""
    mount = mount_of(scenario) if mount is None else mount
    if mount not in MOUNTS:
        raise ScenarioError(f"model.mount: {mount!r} is not allowed; allowed: 'isolator', 'rigid'")
    imb = scenario.excitation.imbalance
    physical = imb.method is ImbalanceMethod.PHYSICAL and not balanced
    run_up = scenario.analysis.run_up
    return rotor.runup_mjcf(generate(scenario), static=imb.static, dynamic=imb.dynamic,
                            physical=physical, prescribed=run_up.profile.control == "prescribed",
                            rigid=mount == "rigid", motor_reaction=run_up.motor_reaction)


def _top_frequency(scenario: Scenario, dist: WheelDisturbance) -> float:
    """Highest tracked or applied order frequency of the run (Hz)."""
    a = scenario.analysis
    p = a.run_up.profile
    top = max(p.start_rpm, p.stop_rpm) * sim.RPM
    return max([*a.run_up.orders, *dist.orders(), 1.0]) * top / (2 * np.pi)


def sweep_crossings(scenario: Scenario, *, mount: str | None = None) -> tuple[Crossing, ...]:
    """The order-line crossings of a run-up scenario and their quasi-steady measure, from the
    linearised model alone (no time stepping): a check to run before a long sweep."""
    mount = mount_of(scenario) if mount is None else mount
    check_runup(scenario, mount=mount)
    prof = scenario.analysis.run_up.profile
    bplant = compile_plant(runup_model(scenario, mount=mount, balanced=True).generated)
    if bplant.model.nv < 2:
        return ()
    top = max(prof.start_rpm, prof.stop_rpm) * sim.RPM
    fmax = CAMPBELL_FMAX_FACTOR * _top_frequency(scenario,
                                                 disturbance_model(scenario.excitation.imbalance))
    camp = _campbell(bplant, sim.spinning_linearization(bplant, top), top, fmax)
    orders = tuple(float(h) for h in scenario.analysis.run_up.orders)
    return _crossings(camp, sim.speed_schedule(prof), orders, prof.kind)


def _drive(model: rotor.RotorModel, applied: WheelDisturbance | None, phases: np.ndarray, *,
           rigid: bool, spin: bool) -> sim.WheelDrive:
    wheels = tuple(sim.DrivenWheel.of(w, p) for w, p in zip(model.wheels, phases))
    return sim.WheelDrive(wheels=wheels, applied=applied, load_via_xfrc=rigid, spinning=spin)


def _windows(scenario: Scenario, record: sim.RunUpRecord, schedule: sim.SpeedSchedule,
             settle_t: float) -> tuple[list[tuple[int, int]], str]:
    """Order-tracking windows after the settling time, and their taper."""
    prof = scenario.analysis.run_up.profile
    if prof.kind == "linear":
        windows = ot.sliding_windows(record.angle, revolutions=WINDOW_REVOLUTIONS,
                                     hop=WINDOW_HOP)
        windows = [(i0, i1) for i0, i1 in windows if record.time_s[i0] >= settle_t]
        taper = "hann"
    else:
        spans = schedule.plateaus[:, :2].copy()
        spans[:, 0] += settle_t
        if np.any(spans[:, 0] >= spans[:, 1]):
            raise ScenarioError(
                f"analysis.settle: settling time {settle_t:g} s is longer than a plateau's "
                f"steady part; lengthen analysis.run_up.profile.duration_s or shorten "
                f"analysis.settle.min_time_s")
        windows = ot.plateau_windows(record.time_s, record.angle, spans)
        taper = "none"
    if not windows:
        raise ScenarioError(
            f"analysis.run_up.profile.duration_s: {prof.duration_s:g} s leaves no "
            f"{WINDOW_REVOLUTIONS:g}-revolution window after settling ({settle_t:g} s)")
    return windows, taper


@dataclass(frozen=True)
class _Predictions:
    linear: np.ndarray
    at_rest: np.ndarray | None
    exact: np.ndarray | None


def _predict(track: ot.OrderTrack, dist: WheelDisturbance, phases: np.ndarray,
             slin: sim.SpinningLinearization | None, model: rotor.RotorModel, plant, *,
             spin: bool, oracle: sh.SpinningPlatform | None,
             progress: Callable[[int], None] | None = None) -> _Predictions:
    """Steady-state predictions at every tracked speed and order (the loads' dOmega/dt terms,
    <= 0.3 % of the U Omega^2 terms on the shipped sweeps, are left out): the model
    linearised while spinning (at rest when not ``spin``), at rest, and the analytic oracle."""
    rigid = model.rigid
    lin_pred = np.zeros(track.amplitude.shape, dtype=complex)
    rest_pred = None if rigid or slin is None else np.zeros_like(lin_pred)
    exact = np.full(track.amplitude.shape, np.nan, dtype=complex) if oracle is not None else None
    leg_cols = ([plant.output_index(f"leg_force_{c}") for c in "xyz"]
                if oracle is not None else [])
    for k, w in enumerate(track.speed):
        spin_w = w if spin else 0.0
        lin_k = slin.at(spin_w) if rest_pred is not None and spin else None
        for j, h in enumerate(track.orders):
            L = load_phasors(dist, h, w, phases)
            f = h * w / (2 * np.pi)
            if rigid:
                lin_pred[k, j] = _rigid_prediction(model, L)
            else:
                rest_pred[k, j] = sim.output_response(slin.rest, f, L)
                lin_pred[k, j] = (sim.output_response(lin_k, f, L) if lin_k is not None
                                  else rest_pred[k, j])
            if oracle is not None:
                F = model.frame @ L[:3]
                T = model.frame @ L[3:]
                point = oracle.platform_com + model.site_offset
                _, g = sh.forced_response(oracle, spin_w, f, point, F, T)
                exact[k, j, leg_cols] = g
        if progress:
            progress(1)
    return _Predictions(lin_pred, rest_pred, exact)


def _waterfalls(record: sim.RunUpRecord, schedule: sim.SpeedSchedule, names, low_speed: float,
                fmax_hz: float) -> dict[str, ot.Waterfall]:
    win_s = min(max(WATERFALL_MIN_WINDOW_S, WATERFALL_REVOLUTIONS * 2 * np.pi / low_speed),
                0.25 * schedule.duration)
    if record.time_s[-1] - record.time_s[0] <= win_s:
        return {}
    return {name: ot.waterfall(record.time_s, record.speed, record.outputs[:, c],
                               window_s=win_s, slices=WATERFALL_SLICES, fmax_hz=fmax_hz)
            for c, name in enumerate(names)}


def _campbell_note(camp: Campbell | None, nv: int, wheels: int) -> str:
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


def run_runup(scenario: Scenario, *, mount: str | None = None, spin: bool = True,
              progress: Progress = SILENT) -> RunUpResult:
    """Run a ``run_up`` scenario (see the module docstring).

    Args:
      scenario: validated scenario with analysis.method run_up and excitation.kind imbalance.
      mount: 'isolator' or 'rigid' (wheel on a rigid mount: the platform is fixed and the
        outputs are the mount force and torque); default ``model.mount`` (see mount_of).
      spin: False keeps the wheels at rest while the applied loads follow the profile (no
        gyroscopic coupling: what a unit-force FRF times U_s Omega^2 describes); predictions
        then use the model at rest. Needs excitation.imbalance.method: applied.
      progress: hears the stages (building the model, linearising, time stepping in
        simulated seconds, linear predictions in windows, modes, waterfalls).
    Raises:
      ScenarioError: the scenario cannot be run as a run-up (message names the key path).
      SimulationDiverged: the time stepping blew up (message names the DOF and the step).
    """
    t_wall = time.perf_counter()
    timings: dict[str, float] = {}
    clock = [t_wall, "building the model"]

    def say(text: str, total: float | None = None, unit: str = "", resolution: float = 1.0
            ) -> None:  # time each stage; tell the caller what runs now
        now = time.perf_counter()
        timings[clock[1]] = timings.get(clock[1], 0.0) + now - clock[0]
        clock[:] = [now, text]
        if text != "done":
            progress.stage(text, total, unit, resolution=resolution)

    progress.stage(clock[1])
    mount = mount_of(scenario) if mount is None else mount
    check_runup(scenario, mount=mount)
    rigid = mount == "rigid"
    if not spin and scenario.excitation.imbalance.method is ImbalanceMethod.PHYSICAL:
        raise ScenarioError("excitation.imbalance.method: 'physical' imbalance needs the wheel "
                            "to spin (spin=False works with 'applied' only)")
    a = scenario.analysis
    imb = scenario.excitation.imbalance
    prof = a.run_up.profile
    dist = disturbance_model(imb)
    phases = wheel_phases(scenario)
    physical = imb.method is ImbalanceMethod.PHYSICAL
    prescribed = prof.control == "prescribed"
    model = runup_model(scenario, mount=mount)
    plant = compile_plant(model.generated)
    bplant = compile_plant(runup_model(scenario, mount=mount, balanced=True).generated)
    schedule = sim.speed_schedule(prof)
    top = max(prof.start_rpm, prof.stop_rpm) * sim.RPM
    say("linearising")
    slin = sim.spinning_linearization(bplant, top) if plant.model.nv > 1 else None
    orders = tuple(float(h) for h in a.run_up.orders)
    load_orders = dist.orders()
    applied = dist if not physical else (dist.without_imbalance()
                                         if len(dist.without_imbalance().orders()) else None)
    drive = _drive(model, applied, phases, rigid=rigid, spin=spin)
    w0 = schedule(0.0)[1].item()
    lin0 = (slin.at(w0 if spin else 0.0) if slin is not None and
            a.settle.initial_state is InitialState.LINEAR_STEADY_STATE else None)
    x0 = _initial_state(plant, lin0, dist, w0, load_orders, phases, spin=spin)
    fmax = _top_frequency(scenario, dist)
    decimation = max(1, int(1.0 / (a.timestep_s * fmax * SAMPLES_PER_PERIOD)))

    def diverged(step: int, last: np.ndarray) -> str:
        return divergence_message(plant, slin.rest, a, "run-up", step, last)

    log = scenario.outputs.log
    frames = None
    if log.mcap or log.rerun:  # frames for log.mcap / recording.rrd (outputs.logs.runup)
        frames = sim.log_steps(schedule, float(plant.model.opt.timestep),
                               top_order=max([*orders, *load_orders, 1.0]),
                               frames_per_period=log.frames_per_period, periods=log.periods)

    say("time stepping", schedule.duration, "s simulated", 0.1)
    record = sim.simulate(plant, drive, schedule, initial_state=x0, decimation=decimation,
                          keep_frames=frames, progress=progress.advance,
                          diverged=diverged if slin is not None else None)

    # Order tracking, after the settling time.
    settle_t = settling_time(scenario)
    windows, taper = _windows(scenario, record, schedule, settle_t)
    track = ot.track_orders(record.time_s, record.angle, record.speed, record.outputs, orders,
                            windows, taper=taper,
                            rates=record.rates if np.any(plant.W1) else None)
    say("linear predictions", len(track.time_s), "windows")
    # One sparse LU per window and model. SuperLU's dense kernels call BLAS: multithreaded
    # OpenBLAS on a loaded 2-core machine made each factorisation 4-100x slower (measured
    # 0.2-4.8 s instead of 0.045 s on the 8-cell cube).
    with one_thread():
        pred = _predict(track, dist, phases, slin, model, plant, spin=spin,
                        oracle=_oracle(scenario, model), progress=progress.advance)
        say("modes")
        camp = (_campbell(bplant, slin, top, CAMPBELL_FMAX_FACTOR * fmax)
                if slin is not None and not rigid else None)
    crossings = _crossings(camp, schedule, orders, prof.kind)
    # Resonances of the model the run actually has: spinning, or at rest when spin is off.
    near = _near_resonance(track, camp if spin or camp is None else _at_rest(camp))
    transient = _sweep_transients(track, crossings)
    say("waterfalls")
    waterfalls = _waterfalls(record, schedule, plant.output_names,
                             min(prof.start_rpm, prof.stop_rpm) * sim.RPM, 1.25 * fmax)
    say("done")
    units = tuple(o.unit for o in model.generated.outputs)
    notes = {"mount": "rigid" if rigid else "isolator", "spin": str(spin).lower(),
             "wheels": str(len(model.wheels)),
             "servo_hz": f"{rotor.SERVO_BANDWIDTH_HZ:g}" if prescribed else "none",
             "linearisation_interpolation_error": f"{slin.interpolation_error:.3g}"
             if slin is not None else "n/a",
             "campbell": _campbell_note(camp, plant.model.nv, len(model.wheels))}
    return RunUpResult(scenario=scenario, generated=model.generated, record=record, track=track,
                       output_names=plant.output_names, output_units=units, linear=pred.linear,
                       at_rest=pred.at_rest, exact=pred.exact, near_resonance=near,
                       sweep_transient=transient,
                       campbell=camp, crossings=crossings, waterfalls=waterfalls,
                       disturbance=dist, phases_rad=phases, steps=record.steps,
                       wall_time_s=time.perf_counter() - t_wall, notes=notes,
                       stage_times_s={k: round(v, 3) for k, v in timings.items()})


def resultant_groups(names, units) -> dict[str, tuple[int, ...]]:
    """Outputs that are the x, y, z components of one quantity, {base name: (ix, iy, iz)}
    (``accel_top_x/y/z`` -> ``accel_top``), same unit."""
    index = {n: i for i, n in enumerate(names)}
    out = {}
    for n in names:
        if not n.endswith("_x"):
            continue
        base = n[:-2]
        cols = [index.get(f"{base}_{a}") for a in "xyz"]
        if None not in cols and len({units[c] for c in cols}) == 1:
            out[base] = tuple(cols)
    return out


def resultant(amplitude: np.ndarray, cols: tuple[int, ...]) -> np.ndarray:
    """sqrt(sum |A_c|^2) over the components ``cols`` of the last axis: the amplitude of the
    resultant order vector (the FRF reports' resultant)."""
    return np.sqrt(np.sum(np.abs(amplitude[..., list(cols)]) ** 2, axis=-1))


def mean_over_speed(rpm: np.ndarray, values: np.ndarray) -> float:
    """Mean of ``values`` over the speed range (trapezoid rule in rpm, so it does not depend
    on where the windows fall); the plain mean where the speed does not vary."""
    order = np.argsort(rpm)
    x, y = np.asarray(rpm, float)[order], np.asarray(values, float)[order]
    if x[-1] - x[0] <= 1e-9 * max(abs(x[-1]), 1.0):
        return float(np.mean(y))
    return float(np.trapezoid(y, x) / (x[-1] - x[0]))


def significant(result: RunUpResult) -> np.ndarray:
    """(n_ord x n_out) bool: outputs whose predicted amplitude is not negligible (see
    NEGLIGIBLE_FRACTION) for that order, among outputs of the same unit."""
    peak = np.max(np.abs(result.linear), axis=0)  # (n_ord x n_out)
    out = np.zeros_like(peak, dtype=bool)
    units = np.array(result.output_units)
    for u in set(result.output_units):
        cols = units == u
        ref = np.max(peak[:, cols], axis=1, keepdims=True)
        out[:, cols] = peak[:, cols] > NEGLIGIBLE_FRACTION * np.where(ref > 0, ref, np.inf)
    return out
