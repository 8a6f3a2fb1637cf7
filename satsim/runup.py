"""Run-up pipeline: scenario -> imbalanced, driven wheel model -> rollout -> order tracks.

``run_runup`` runs ``analysis.method: run_up`` scenarios: the wheel follows
``analysis.run_up.profile`` with ``excitation.imbalance`` loads (applied as controls, or
carried by the rotor's mass properties), the responses are order-tracked against wheel
speed, and each tracked point sits beside the steady-state prediction of MuJoCo's model
linearised about the spinning wheel (``linear``) and, on rigid ground, the analytic platform
on legs with the gyroscopic matrix (``exact``). No files are written here
(``satsim.outputs.runup_files`` writes them).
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
from satsim.modelgen.isolator import isolator_geometry
from satsim.scenario.schema import (
    MIN_STEPS_PER_PERIOD,
    ImbalanceMethod,
    InitialState,
    IsolatorModel,
    Method,
    Scenario,
)
from satsim.simulation import linear
from satsim.simulation import runup as sim
from satsim.simulation.plant import compile_plant
from satsim.simulation.stepping import state_at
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
#: (dense eigenvalues of the state-space matrix at every speed).
CAMPBELL_SPEEDS = 41
CAMPBELL_MAX_NV = 400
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
#: Outputs whose predicted order amplitude is below this fraction of the largest output of
#: the same unit are left out of dB error measures (e.g. the axial force of a radial load).
NEGLIGIBLE_FRACTION = 1e-3


@dataclass(frozen=True)
class Campbell:
    """Damped natural frequencies of the spinning model against wheel speed.

    Attributes:
      rpm: (n_speeds,); freqs_hz, damping_ratios: (n_speeds x n_modes) sorted by frequency
      at each speed; whirl: (n_speeds x n_modes) +1 forward, -1 backward, 0 neither.
    """

    rpm: np.ndarray
    freqs_hz: np.ndarray
    damping_ratios: np.ndarray
    whirl: np.ndarray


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
      record: decimated time series (sim.RunUpRecord).
      track: order tracks (analysis.order_tracking.OrderTrack), n_win windows x n_ord orders.
      output_names, output_units: (n_out,) as in the model (units N, m/s^2, N m).
      linear: (n_win x n_ord x n_out) complex steady-state prediction of the linearised
        spinning MuJoCo model under the disturbance model, at each window's speed.
      at_rest: same from the model linearised with the wheel at rest (no gyroscopic coupling):
        the paper's unit-force FRF times the imbalance loads; None on a rigid mount.
      exact: same from the analytic platform on legs (rigid ground; NaN where an output has no
        analytic counterpart), or None.
      near_resonance: (n_win x n_ord) bool: the order's frequency is inside the half-power band
        of a mode of the spinning model there.
      campbell: modal frequencies against speed (None where the model has no modes or is too
        big); crossings: order-line crossings within the run.
      waterfalls: output name -> short-time spectra against speed.
      disturbance: the disturbance model used; steps: time steps; wall_time_s.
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
    campbell: Campbell | None
    crossings: tuple[Crossing, ...]
    waterfalls: dict[str, ot.Waterfall]
    disturbance: WheelDisturbance
    steps: int
    wall_time_s: float
    notes: dict[str, str] = field(default_factory=dict)


def mount_of(scenario: Scenario) -> str:
    """'rigid' or 'isolator': ``model.mount`` where the schema has it (default isolator)."""
    return str(getattr(scenario.model, "mount", "isolator"))


def _check(scenario: Scenario, rigid: bool) -> None:
    a, model = scenario.analysis, scenario.model
    problems = []
    if a.method is not Method.RUN_UP:
        problems.append(f"analysis.method: {a.method.value!r} is not a run-up; run_runup needs "
                        f"'run_up'")
    if scenario.excitation.kind != "imbalance":
        problems.append(f"excitation.kind: {scenario.excitation.kind!r} cannot drive a run-up; "
                        f"allowed: 'imbalance'")
    if not isinstance(model, IsolatorModel):
        problems.append(f"model.kind: run_up needs a flywheel model ('isolator'), got "
                        f"{model.kind!r}")
    elif model.plate is not None and rigid:
        problems.append("model.mount: 'rigid' mounts the wheel on the ground; remove model.plate")
    p = a.run_up.profile
    dist = disturbance_model(scenario.excitation.imbalance)
    top = max(p.start_rpm, p.stop_rpm) * sim.RPM / (2 * np.pi)
    hmax = max([*a.run_up.orders, *dist.orders(), 1.0])
    limit = 1.0 / (MIN_STEPS_PER_PERIOD * a.timestep_s)
    if hmax * top > limit:
        problems.append(
            f"analysis.timestep_s: order {hmax:g} at {max(p.start_rpm, p.stop_rpm):g} rpm is "
            f"{hmax * top:g} Hz, which timestep_s = {a.timestep_s:g} cannot resolve: allowed "
            f"frequencies are <= 1/({MIN_STEPS_PER_PERIOD} * timestep_s) = {limit:g} Hz; lower "
            f"the timestep, the speed or the orders")
    if problems:
        raise ScenarioError(problems)


def _oracle(scenario: Scenario, model: rotor.RotorModel) -> sh.SpinningPlatform | None:
    """The analytic spinning platform on legs for an isolator on rigid ground."""
    m = scenario.model
    if model.rigid or m.plate is not None:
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
                   speed: float, orders, *, spin: bool = True) -> np.ndarray:
    """Wheel at ``speed`` (at rest if not ``spin``); the structure in the linearised model's
    steady state under the loads at ``speed`` (if lin)."""
    m = plant.model
    dq = np.zeros(m.nv)
    qvel = np.zeros(m.nv)
    if lin is not None:
        for h in orders:
            L = order_phasors(dist, h, speed)
            if not np.any(L):
                continue
            X = linear.steady_state(lin, h * speed / (2 * np.pi), L)
            dq += X.imag
            qvel += (1j * h * speed * X).imag
    if spin:
        qvel[sim.hinge_dof(m)] += speed
    return state_at(m, dq, qvel)


def _campbell(slin: sim.SpinningLinearization, top_speed: float, rot_dofs: np.ndarray,
              axis: np.ndarray) -> Campbell | None:
    """Modes of the spinning model at CAMPBELL_SPEEDS speeds from rest to ``top_speed``.

    rot_dofs: (3,) DOFs of the platform's rotation (free joint, world-aligned at qpos0);
    axis: (3,) the spin axis in world axes (whirl sense).
    """
    nv = slin.rest.nv
    if nv > CAMPBELL_MAX_NV or len(rot_dofs) != 3:
        return None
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


def _platform_rotation(plant) -> tuple[np.ndarray, np.ndarray]:
    """Rotation DOFs of the platform's free joint (empty if fixed) and the world spin axis."""
    m = plant.model
    body = m.body(rotor.PLATFORM).id
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    wheel = m.body(rotor.WHEEL).id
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
                    whirl=np.zeros_like(camp.whirl))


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


def runup_model(scenario: Scenario, *, mount: str | None = None,
                balanced: bool = False) -> rotor.RotorModel:
    """The MJCF a run-up simulates (``balanced``: the same without the rotor's imbalance, the
    model that is linearised); for ``satsim generate`` and model checks."""
    mount = mount_of(scenario) if mount is None else mount
    if mount not in ("isolator", "rigid"):
        raise ScenarioError(f"model.mount: {mount!r} is not allowed; allowed: 'isolator', 'rigid'")
    imb = scenario.excitation.imbalance
    physical = imb.method is ImbalanceMethod.PHYSICAL and not balanced
    return rotor.runup_mjcf(generate(scenario), static=imb.static, dynamic=imb.dynamic,
                            physical=physical,
                            prescribed=scenario.analysis.run_up.profile.control == "prescribed",
                            rigid=mount == "rigid")


def sweep_crossings(scenario: Scenario, *, mount: str | None = None) -> tuple[Crossing, ...]:
    """The order-line crossings of a run-up scenario and their quasi-steady measure, from the
    linearised spinning model alone (no time stepping): a check to run before a long sweep."""
    mount = mount_of(scenario) if mount is None else mount
    _check(scenario, mount == "rigid")
    prof = scenario.analysis.run_up.profile
    bplant = compile_plant(runup_model(scenario, mount=mount, balanced=True).generated)
    if bplant.model.nv < 2:
        return ()
    top = max(prof.start_rpm, prof.stop_rpm) * sim.RPM
    rot_dofs, axis = _platform_rotation(bplant)
    camp = _campbell(sim.spinning_linearization(bplant, top), top, rot_dofs, axis)
    orders = tuple(float(h) for h in scenario.analysis.run_up.orders)
    return _crossings(camp, sim.speed_schedule(prof), orders, prof.kind)


def run_runup(scenario: Scenario, *, mount: str | None = None, spin: bool = True,
              progress: Callable[[float], None] | None = None) -> RunUpResult:
    """Run a ``run_up`` scenario (see the module docstring).

    Args:
      scenario: validated scenario with analysis.method run_up and excitation.kind imbalance.
      mount: 'isolator' or 'rigid' (wheel on a rigid mount: the platform is fixed and the
        outputs are the mount force and torque); default ``model.mount`` (see mount_of).
      spin: False keeps the wheel at rest while the applied loads follow the profile (no
        gyroscopic coupling: what a unit-force FRF times U_s Omega^2 describes); predictions
        then use the model at rest. Needs excitation.imbalance.method: applied.
      progress: called with the simulated time (s) after each chunk of steps.
    Raises:
      ScenarioError: the scenario cannot be run as a run-up (message names the key path).
    """
    t_wall = time.perf_counter()
    mount = mount_of(scenario) if mount is None else mount
    if mount not in ("isolator", "rigid"):
        raise ScenarioError(f"model.mount: {mount!r} is not allowed; allowed: 'isolator', 'rigid'")
    rigid = mount == "rigid"
    _check(scenario, rigid)
    if not spin and scenario.excitation.imbalance.method is ImbalanceMethod.PHYSICAL:
        raise ScenarioError("excitation.imbalance.method: 'physical' imbalance needs the wheel "
                            "to spin (spin=False works with 'applied' only)")
    a = scenario.analysis
    imb = scenario.excitation.imbalance
    prof = a.run_up.profile
    dist = disturbance_model(imb)
    physical = imb.method is ImbalanceMethod.PHYSICAL
    prescribed = prof.control == "prescribed"
    model = runup_model(scenario, mount=mount)
    plant = compile_plant(model.generated)
    bplant = compile_plant(runup_model(scenario, mount=mount, balanced=True).generated)
    schedule = sim.speed_schedule(prof)
    top = max(prof.start_rpm, prof.stop_rpm) * sim.RPM
    slin = sim.spinning_linearization(bplant, top) if plant.model.nv > 1 else None
    orders = tuple(float(h) for h in a.run_up.orders)
    load_orders = dist.orders()
    applied = dist if not physical else (dist.without_imbalance()
                                         if len(dist.without_imbalance().orders()) else None)
    drive = sim.WheelDrive(spin_inertia=model.rotor.spin_inertia, servo=model.servo,
                           applied=applied, load_via_xfrc=rigid, site_offset=model.site_offset,
                           frame=model.frame, spinning=spin)
    w0 = schedule(0.0)[1].item()
    lin0 = (slin.at(w0 if spin else 0.0) if slin is not None and
            a.settle.initial_state is InitialState.LINEAR_STEADY_STATE else None)
    x0 = _initial_state(plant, lin0, dist, w0, load_orders, spin=spin)
    fmax = max([*orders, *load_orders]) * top / (2 * np.pi)
    decimation = max(1, int(1.0 / (a.timestep_s * fmax * SAMPLES_PER_PERIOD)))
    record = sim.simulate(plant, drive, schedule, initial_state=x0,
                          decimation=decimation, progress=progress)

    # Order tracking, after the settling time.
    settle_t = max(a.settle.min_time_s, a.settle.cycles * 2 * np.pi / w0)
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
    track = ot.track_orders(record.time_s, record.angle, record.speed, record.outputs, orders,
                            windows, taper=taper,
                            rates=record.rates if np.any(plant.W1) else None)

    # Predictions at every tracked speed (steady state at that speed: the loads' dOmega/dt
    # terms, <= 0.3 % of the U Omega^2 terms on the shipped sweep, are left out).
    sp = _oracle(scenario, model)
    lin_pred = np.zeros(track.amplitude.shape, dtype=complex)
    rest_pred = None if rigid or slin is None else np.zeros_like(lin_pred)
    lin_rest = None if rest_pred is None else slin.at(0.0)
    exact = np.full(track.amplitude.shape, np.nan, dtype=complex) if sp is not None else None
    leg_cols = [plant.output_index(f"leg_force_{c}") for c in "xyz"] if sp is not None else []
    for k, w in enumerate(track.speed):
        spin_w = w if spin else 0.0
        lin_k = slin.at(spin_w) if slin is not None and not rigid else None
        for j, h in enumerate(orders):
            L = order_phasors(dist, h, w)
            f = h * w / (2 * np.pi)
            if rigid:
                lin_pred[k, j] = _rigid_prediction(model, L)
            else:
                lin_pred[k, j] = sim.output_response(lin_k, f, L)
                rest_pred[k, j] = sim.output_response(lin_rest, f, L)
            if sp is not None:
                F = model.frame @ L[:3]
                T = model.frame @ L[3:]
                point = sp.platform_com + model.site_offset
                _, g = sh.forced_response(sp, spin_w, f, point, F, T)
                exact[k, j, leg_cols] = g

    rot_dofs, axis = _platform_rotation(bplant)
    camp = _campbell(slin, top, rot_dofs, axis) if slin is not None and not rigid else None
    crossings = _crossings(camp, schedule, orders, prof.kind)
    # Resonances of the model the run actually has: spinning, or at rest when spin is off.
    near = _near_resonance(track, camp if spin or camp is None else _at_rest(camp))
    low = min(prof.start_rpm, prof.stop_rpm) * sim.RPM
    win_s = min(max(WATERFALL_MIN_WINDOW_S, WATERFALL_REVOLUTIONS * 2 * np.pi / low),
                0.25 * schedule.duration)
    waterfalls = {}
    if record.time_s[-1] - record.time_s[0] > win_s:
        for c, name in enumerate(plant.output_names):
            waterfalls[name] = ot.waterfall(record.time_s, record.speed, record.outputs[:, c],
                                            window_s=win_s, slices=WATERFALL_SLICES,
                                            fmax_hz=1.25 * fmax)
    units = tuple(o.unit for o in model.generated.outputs)
    notes = {"mount": "rigid" if rigid else "isolator", "spin": str(spin).lower(),
             "servo_hz": f"{rotor.SERVO_BANDWIDTH_HZ:g}" if prescribed else "none",
             "linearisation_interpolation_error": f"{slin.interpolation_error:.3g}"
             if slin is not None else "n/a"}
    return RunUpResult(scenario=scenario, generated=model.generated, record=record, track=track,
                       output_names=plant.output_names, output_units=units, linear=lin_pred,
                       at_rest=rest_pred, exact=exact, near_resonance=near, campbell=camp,
                       crossings=crossings, waterfalls=waterfalls, disturbance=dist,
                       steps=record.steps, wall_time_s=time.perf_counter() - t_wall,
                       notes=notes)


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
