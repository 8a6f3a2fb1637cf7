"""Run-up pipeline: scenario -> imbalanced, driven wheel model(s) -> rollout -> order tracks.

``run_runup`` runs ``analysis.method: run_up`` scenarios on a flywheel model (``isolator``:
one wheel; ``cube``: one per wheel unit): every wheel follows ``analysis.run_up.profile``
(one speed schedule), each from its own starting angle (``wheel_phases``), with
``excitation.imbalance`` loads (applied as controls, or carried by the rotors' mass
properties; each wheel's dynamic imbalance turned by its ``dynamic_phases``). The responses
are order-tracked against wheel speed, and each tracked point sits beside the steady-state
prediction of MuJoCo's model linearised about the spinning wheels (``linear``: the FRF of
every wheel's load channels times that wheel's load phasors, summed; its dynamic-imbalance
part ``linear_dynamic`` apart, so the prediction at any common change of the dynamic
imbalances' phase is a superposition) and, for an isolator on rigid ground, the analytic
platform on legs with the gyroscopic matrix (``exact``). No files are written here
(``satsim.outputs.runup.files`` writes them).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from satsim.analysis import campbell as cb
from satsim.analysis import order_tracking as ot
from satsim.analysis import runup as ra
from satsim.errors import ScenarioError
from satsim.excitation.imbalance import (
    WheelDisturbance,
    disturbance_model,
    dynamic_phases,
    load_phasors,
    split_load_phasors,
    wheel_phases,
)
from satsim.excitation.schedule import RAD_S_PER_RPM, speed_schedule
from satsim.modelgen import GeneratedModel, rotor, runup_model
from satsim.progress import SILENT, Progress, StageClock
from satsim.scenario.models import mount_of
from satsim.scenario.schema import (
    ImbalanceMethod,
    InitialState,
    IsolatorModel,
    Method,
    Mount,
    Scenario,
    SpeedControl,
)
from satsim.simulation import linear, spinning
from satsim.simulation import runup as sim
from satsim.simulation.plant import Plant, compile_plant
from satsim.simulation.records import divergence_message
from satsim.simulation.stepping import state_at
from satsim.simulation.threads import one_thread
from satsim.theory import spinning_hexapod as sh
from satsim.theory.wheel_unit import documented_mount_frame, documented_unit

#: Fewest samples kept per period of the highest tracked or applied frequency.
SAMPLES_PER_PERIOD = 16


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
        phase and delta), at each window's speed.
      linear_dynamic: (n_win x n_ord x n_out) complex: the part of ``linear`` that the
        dynamic imbalances make (sum over wheels of e^{i delta_w} times the response to D_w,
        excitation.imbalance.split_load_phasors): turning every wheel's dynamic imbalance
        by a further Delta gives linear + (e^{i Delta} - 1) linear_dynamic.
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
        schedule's angle phi, phi(0) = 0; wheel w turns at phases_rad[w] + phi);
        dynamic_phases_rad: (n_wheels,) each wheel's delta (excitation.imbalance).
      steps: time steps; wall_time_s; stage_times_s: wall time of each stage (s).
    """

    scenario: Scenario
    generated: GeneratedModel
    record: sim.RunUpRecord
    track: ot.OrderTrack
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    linear: np.ndarray
    linear_dynamic: np.ndarray
    at_rest: np.ndarray | None
    exact: np.ndarray | None
    near_resonance: np.ndarray
    sweep_transient: np.ndarray
    campbell: cb.Campbell | None
    crossings: tuple[cb.Crossing, ...]
    waterfalls: dict[str, ot.Waterfall]
    disturbance: WheelDisturbance
    phases_rad: np.ndarray
    dynamic_phases_rad: np.ndarray
    steps: int
    wall_time_s: float
    notes: dict[str, str] = field(default_factory=dict)
    stage_times_s: dict[str, float] = field(default_factory=dict)


def check_runup(scenario: Scenario, *, mount: str | None = None) -> None:
    """Refuse a run-up that cannot run, before any stepping: what the schema cannot decide
    (``mount``, run_runup's override of ``model.mount``; the order-tracking windows the speed
    schedule leaves: ``analysis.runup.window_problems``).

    Raises:
      ScenarioError: one line per problem, each naming its key path (``mount``: run_runup's
        argument of that name), the bad value and what is allowed.
    """
    mount = mount_of(scenario.model, mount)
    a, model = scenario.analysis, scenario.model
    problems = []
    if a.method != Method.RUN_UP:
        problems.append(f"analysis.method: {a.method!r} is not a run-up; allowed: "
                        f"'run_up'")
    if mount == Mount.RIGID and not isinstance(model, IsolatorModel):
        problems.append("model.mount: 'rigid' mounts a single wheel on the ground; allowed "
                        "with model.kind: 'isolator' only")
    elif mount == Mount.RIGID and model.plate is not None:
        problems.append("model.mount: 'rigid' mounts the wheel on the ground; remove model.plate")
    problems += ra.window_problems(scenario)
    if problems:
        raise ScenarioError(problems)


@dataclass(frozen=True)
class _Oracle:
    """The analytic spinning platform on legs and the wheel's mount frame (columns e1, e2, a),
    both from the documented geometry (``theory.wheel_unit``), not the generator's."""

    platform: sh.SpinningPlatform
    frame: np.ndarray


def _oracle(scenario: Scenario, model: rotor.RotorModel) -> _Oracle | None:
    """The reference of an isolator on rigid ground (None for other models)."""
    m = scenario.model
    if not isinstance(m, IsolatorModel) or model.rigid or m.plate is not None:
        return None
    iso, w = m.isolator, m.flywheel
    geo = documented_unit(iso, w)
    servo = model.servo
    platform = sh.SpinningPlatform(
        base=geo.base, platform=geo.platform, leg_stiffness=iso.leg_stiffness,
        leg_damping=iso.leg_damping, platform_mass=iso.platform_mass,
        platform_com=geo.platform_com, platform_inertia=geo.platform_inertia,
        rotor_mass=w.mass, rotor_center=geo.wheel_center, spin_axis=geo.spin_axis,
        rotor_polar=geo.wheel_polar, rotor_transverse=geo.wheel_transverse,
        servo_stiffness=servo.kp if servo else 0.0, servo_damping=servo.kv if servo else 0.0)
    return _Oracle(platform, documented_mount_frame(geo.spin_axis))


def _rigid_prediction(model: rotor.RotorModel, L: np.ndarray) -> np.ndarray:
    """Mount force and torque (world axes) of mount-frame load phasors L (6,)."""
    return np.concatenate([model.frame @ L[:3], model.frame @ L[3:]])


def _initial_state(plant, lin: linear.LinearModel | None, dist: WheelDisturbance,
                   speed: float, orders, phases: np.ndarray, deltas: np.ndarray, *,
                   spin: bool = True) -> np.ndarray:
    """Wheels at ``speed``, each at its starting angle (at rest at angle 0 if not ``spin``);
    the structure in the linearised model's steady state under the loads at ``speed`` (if
    lin; dynamic imbalances at ``deltas``)."""
    m = plant.model
    dq = np.zeros(m.nv)
    qvel = np.zeros(m.nv)
    if lin is not None:
        for h in orders:
            L = load_phasors(dist, h, speed, phases, dynamic_phases=deltas)
            if not np.any(L):
                continue
            X = linear.steady_state(lin, h * speed / (2 * np.pi), L)
            dq += X.imag
            qvel += (1j * h * speed * X).imag
    if spin:
        hinges = spinning.hinge_dofs(m)
        qvel[hinges] += speed
        dq[hinges] += phases
    return state_at(m, dq, qvel)


def _top_frequency(scenario: Scenario, dist: WheelDisturbance) -> float:
    """Highest tracked or applied order frequency of the run (Hz)."""
    a = scenario.analysis
    top = a.run_up.top_speed_rpm() * RAD_S_PER_RPM
    return max([*a.run_up.orders, *dist.orders(), 1.0]) * top / (2 * np.pi)


def sweep_crossings(scenario: Scenario, *, mount: str | None = None) -> tuple[cb.Crossing, ...]:
    """The order-line crossings of a run-up scenario and their quasi-steady measure, from the
    linearised model alone (no time stepping): a check to run before a long sweep."""
    mount = mount_of(scenario.model, mount)
    check_runup(scenario, mount=mount)
    prof = scenario.analysis.run_up.profile
    bplant = compile_plant(runup_model(scenario, mount=mount, balanced=True).generated)
    if bplant.model.nv < 2:
        return ()
    top = scenario.analysis.run_up.top_speed_rpm() * RAD_S_PER_RPM
    dist = disturbance_model(scenario.excitation.imbalance)
    fmax = cb.CAMPBELL_FMAX_FACTOR * _top_frequency(scenario, dist)
    camp = cb.campbell(bplant, spinning.spinning_linearization(bplant, top), top, fmax)
    orders = tuple(float(h) for h in scenario.analysis.run_up.orders)
    return cb.crossings(camp, speed_schedule(prof), orders, prof.kind)


def _drive(model: rotor.RotorModel, applied: WheelDisturbance | None, phases: np.ndarray,
           deltas: np.ndarray, *, rigid: bool, spin: bool) -> sim.WheelDrive:
    wheels = tuple(sim.DrivenWheel.of(w, p, d) for w, p, d in zip(model.wheels, phases, deltas))
    return sim.WheelDrive(wheels=wheels, applied=applied, load_via_xfrc=rigid, spinning=spin)


@dataclass(frozen=True)
class _Predictions:
    linear: np.ndarray
    linear_dynamic: np.ndarray
    at_rest: np.ndarray | None
    exact: np.ndarray | None


def _predict(track: ot.OrderTrack, dist: WheelDisturbance, phases: np.ndarray,
             deltas: np.ndarray, slin: spinning.SpinningLinearization | None,
             model: rotor.RotorModel, plant, *, spin: bool, oracle: _Oracle | None,
             progress: Callable[[int], None] | None = None) -> _Predictions:
    """Steady-state predictions at every tracked speed and order (the loads' dOmega/dt terms,
    <= 0.3 % of the U Omega^2 terms on the shipped sweeps, are left out): the model
    linearised while spinning (at rest when not ``spin``) and the part of it that the dynamic
    imbalances at ``deltas`` make (solved with it, one factorisation), at rest, and the
    analytic oracle."""
    rigid = model.rigid
    lin_pred = np.zeros(track.amplitude.shape, dtype=complex)
    lin_dyn = np.zeros_like(lin_pred)
    rest_pred = None if rigid or slin is None else np.zeros_like(lin_pred)
    exact = np.full(track.amplitude.shape, np.nan, dtype=complex) if oracle is not None else None
    leg_cols = ([plant.output_index(f"leg_force_{c}") for c in "xyz"]
                if oracle is not None else [])
    for k, w in enumerate(track.speed):
        spin_w = w if spin else 0.0
        lin_k = slin.at(spin_w) if rest_pred is not None and spin else None
        for j, h in enumerate(track.orders):
            split = split_load_phasors(dist, h, w, phases)
            L, Ld = split.combine(deltas), split.dynamic_at(deltas)
            f = h * w / (2 * np.pi)
            if rigid:
                lin_pred[k, j], lin_dyn[k, j] = (_rigid_prediction(model, x) for x in (L, Ld))
            else:
                loads = np.stack([L, Ld], axis=1)
                rest = spinning.output_response(slin.rest, f, loads)
                rest_pred[k, j] = rest[:, 0]
                both = spinning.output_response(lin_k, f, loads) if lin_k is not None else rest
                lin_pred[k, j], lin_dyn[k, j] = both.T
            if oracle is not None:  # the loads act at the wheel's mass centre
                F = oracle.frame @ L[:3]
                T = oracle.frame @ L[3:]
                _, g = sh.forced_response(oracle.platform, spin_w, f,
                                          oracle.platform.rotor_center, F, T)
                exact[k, j, leg_cols] = g
        if progress:
            progress(1)
    return _Predictions(lin_pred, lin_dyn, rest_pred, exact)


@dataclass(frozen=True)
class RunUpBuilt:
    """What a run-up's check built for its run (``prepare_runup``): the driven, imbalanced
    model it steps and its plant, the balanced twin's plant (the model that is linearised)
    and the mount."""

    model: rotor.RotorModel
    plant: Plant
    balanced: Plant
    mount: str

    @property
    def generated(self) -> GeneratedModel:
        return self.model.generated


def prepare_runup(scenario: Scenario, *, mount: str | None = None) -> RunUpBuilt:
    """Check a run-up (``check_runup``) and build its two models, compiled (MuJoCo's own
    refusals, e.g. a mass below mjMINVAL, raise here)."""
    mount = mount_of(scenario.model, mount)
    check_runup(scenario, mount=mount)
    model = runup_model(scenario, mount=mount)
    balanced = runup_model(scenario, mount=mount, balanced=True)
    return RunUpBuilt(model, compile_plant(model.generated), compile_plant(balanced.generated),
                      mount)


@dataclass(frozen=True)
class _Loads:
    """The disturbance model, each wheel's angle and dynamic-imbalance phase at t = 0."""

    dist: WheelDisturbance
    phases: np.ndarray
    deltas: np.ndarray


def _loads(scenario: Scenario) -> _Loads:
    return _Loads(disturbance_model(scenario.excitation.imbalance), wheel_phases(scenario),
                  dynamic_phases(scenario))


def _step(scenario: Scenario, built: RunUpBuilt, slin: spinning.SpinningLinearization | None,
          loads: _Loads, schedule, *, spin: bool, clock: StageClock,
          progress: Progress) -> sim.RunUpRecord:
    """The time stepping: the wheels on the schedule from the linearised steady state at the
    start speed, decimated to SAMPLES_PER_PERIOD of the top frequency; the log frames."""
    a = scenario.analysis
    plant, dist = built.plant, loads.dist
    physical = scenario.excitation.imbalance.method is ImbalanceMethod.PHYSICAL
    orders = tuple(float(h) for h in a.run_up.orders)
    load_orders = dist.orders()
    applied = dist if not physical else (dist.without_imbalance()
                                         if len(dist.without_imbalance().orders()) else None)
    drive = _drive(built.model, applied, loads.phases, loads.deltas,
                   rigid=built.mount == Mount.RIGID, spin=spin)
    w0 = schedule(0.0)[1].item()
    lin0 = (slin.at(w0 if spin else 0.0) if slin is not None and
            a.settle.initial_state is InitialState.LINEAR_STEADY_STATE else None)
    x0 = _initial_state(plant, lin0, dist, w0, load_orders, loads.phases, loads.deltas,
                        spin=spin)
    fmax = _top_frequency(scenario, dist)
    decimation = max(1, int(1.0 / (a.timestep_s * fmax * SAMPLES_PER_PERIOD)))

    def diverged(step: int, last: np.ndarray) -> str:
        return divergence_message(plant, slin.rest, a, "run-up", step, last)

    log = scenario.outputs.log
    frames = None
    if log.mcap or log.rerun:  # frames for log.mcap / recording.rrd (outputs.logs.runup)
        frames = sim.log_steps(schedule, a.timestep_s,
                               top_order=max([*orders, *load_orders, 1.0]),
                               frames_per_period=log.frames_per_period, periods=log.periods)
    clock.stage("time stepping", schedule.duration, "s simulated", resolution=0.1)
    return sim.simulate(plant, drive, schedule, initial_state=x0, decimation=decimation,
                        keep_frames=frames, progress=progress.advance,
                        diverged=diverged if slin is not None else None)


def _notes(built: RunUpBuilt, slin: spinning.SpinningLinearization | None, camp, *,
           spin: bool, prescribed: bool) -> dict[str, str]:
    """The run's settings in words (summary.json ``notes``)."""
    wheels = len(built.model.wheels)
    return {"mount": "rigid" if built.mount == Mount.RIGID else "isolator",
            "spin": str(spin).lower(), "wheels": str(wheels),
            "servo_hz": f"{rotor.SERVO_BANDWIDTH_HZ:g}" if prescribed else "none",
            "linearisation_interpolation_error": f"{slin.interpolation_error:.3g}"
            if slin is not None else "n/a",
            "campbell": cb.campbell_note(camp, built.plant.model.nv, wheels)}


def run_runup(scenario: Scenario, *, mount: str | None = None, spin: bool = True,
              progress: Progress = SILENT, built: RunUpBuilt | None = None) -> RunUpResult:
    """Run a ``run_up`` scenario (see the module docstring).

    Args:
      scenario: validated scenario with analysis.method run_up and excitation.kind imbalance.
      mount: 'isolator' or 'rigid' (wheel on a rigid mount: the platform is fixed and the
        outputs are the mount force and torque); default ``model.mount``
        (``scenario.models.mount_of``).
      spin: False keeps the wheels at rest while the applied loads follow the profile (no
        gyroscopic coupling: what a unit-force FRF times U_s Omega^2 describes); predictions
        then use the model at rest. Needs excitation.imbalance.method: applied.
      progress: hears the stages (building the model, linearising, time stepping in
        simulated seconds, linear predictions in windows, modes, waterfalls).
      built: what ``prepare_runup(scenario, mount=mount)`` returned (checked and compiled
        already: not done again).
    Raises:
      ScenarioError: the scenario cannot be run as a run-up (message names the key path).
      SimulationDiverged: the time stepping blew up (message names the DOF and the step).
    """
    clock = StageClock(progress, "building the model")
    built = built or prepare_runup(scenario, mount=mount)
    if not spin and scenario.excitation.imbalance.method is ImbalanceMethod.PHYSICAL:
        raise ScenarioError("excitation.imbalance.method: 'physical' imbalance needs the wheel "
                            "to spin (spin=False works with 'applied' only)")
    a = scenario.analysis
    prof = a.run_up.profile
    loads = _loads(scenario)
    plant, bplant, rigid = built.plant, built.balanced, built.mount == Mount.RIGID
    schedule = speed_schedule(prof)
    top = a.run_up.top_speed_rpm() * RAD_S_PER_RPM
    clock.stage("linearising")
    slin = spinning.spinning_linearization(bplant, top) if plant.model.nv > 1 else None
    record = _step(scenario, built, slin, loads, schedule, spin=spin, clock=clock,
                   progress=progress)
    fmax = _top_frequency(scenario, loads.dist)

    # Order tracking, after the settling time.
    settle_t = ra.settling_time(scenario)
    windows, taper = ra.windows(scenario, record, schedule, settle_t)
    orders = tuple(float(h) for h in a.run_up.orders)
    track = ot.track_orders(record.time_s, record.angle, record.speed, record.outputs, orders,
                            windows, taper=taper,
                            rates=record.rates if np.any(plant.W1) else None)
    clock.stage("linear predictions", len(track.time_s), "windows")
    # One sparse LU per window and model. SuperLU's dense kernels call BLAS: multithreaded
    # OpenBLAS on a loaded 2-core machine made each factorisation 4-100x slower (measured
    # 0.2-4.8 s instead of 0.045 s on the 8-cell cube).
    with one_thread():
        pred = _predict(track, loads.dist, loads.phases, loads.deltas, slin, built.model,
                        plant, spin=spin, oracle=_oracle(scenario, built.model),
                        progress=progress.advance)
        clock.stage("modes")
        camp = (cb.campbell(bplant, slin, top, cb.CAMPBELL_FMAX_FACTOR * fmax)
                if slin is not None and not rigid else None)
    crossings = cb.crossings(camp, schedule, orders, prof.kind)
    # Resonances of the model the run actually has: spinning, or at rest when spin is off.
    near = ra.near_resonance(track, camp if spin or camp is None else cb.at_rest(camp))
    transient = ra.sweep_transients(track, crossings)
    clock.stage("waterfalls")
    waterfalls = ra.waterfalls(record, schedule, plant.output_names,
                               min(prof.start_rpm, prof.stop_rpm) * RAD_S_PER_RPM, 1.25 * fmax)
    clock.done()
    return RunUpResult(scenario=scenario, generated=built.generated, record=record,
                       track=track, output_names=plant.output_names,
                       output_units=tuple(o.unit for o in built.generated.outputs),
                       linear=pred.linear, linear_dynamic=pred.linear_dynamic,
                       at_rest=pred.at_rest, exact=pred.exact, near_resonance=near,
                       sweep_transient=transient, campbell=camp, crossings=crossings,
                       waterfalls=waterfalls, disturbance=loads.dist, phases_rad=loads.phases,
                       dynamic_phases_rad=loads.deltas, steps=record.steps,
                       wall_time_s=clock.elapsed(),
                       notes=_notes(built, slin, camp, spin=spin,
                                    prescribed=prof.control == SpeedControl.PRESCRIBED),
                       stage_times_s=clock.times())
