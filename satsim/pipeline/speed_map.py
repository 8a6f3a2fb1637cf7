"""Speed-map pipeline: scenario -> model linearised about the spinning wheels -> steady
response to every wheel's disturbance orders at every speed -> worst case and RSS.

``run_speed_map`` runs ``analysis.method: speed_map`` scenarios on a flywheel model
(``isolator``: one wheel; ``cube``: one per wheel unit). At every point of
``analysis.speed_map`` each wheel's harmonic disturbance (``excitation.imbalance``: static
and dynamic imbalance at order 1 and the harmonic table, amplitudes proportional to
Omega^2) drives MuJoCo's model linearised about the wheels spinning at that point's speeds
(``simulation.speed_response``: gyroscopic coupling and spin servos included; the rotors
balanced, the loads applied at each wheel's mass centre as in a run-up with ``method:
applied``). Each wheel and order is solved on its own and split into the part that does
not depend on the static/dynamic relative phase and the dynamic imbalance's part, so the
combinations (``analysis.speed_map``) cover the phases no one knows. No time stepping; no
files are written here (``satsim.outputs.speed_map`` writes them).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from satsim.analysis.speed_map import (
    SpeedMapTable,
    peak_points,
    quantities,
    quantity_units,
    speed_map_table,
)
from satsim.excitation.imbalance import (
    WheelDisturbance,
    disturbance_model,
    dynamic_phases,
    split_load_phasors,
    wheel_phases,
)
from satsim.excitation.schedule import RAD_S_PER_RPM
from satsim.modelgen import GeneratedModel, rotor, runup_model
from satsim.progress import SILENT, Progress, StageClock
from satsim.scenario.schema import Scenario, SpeedControl, wheel_count
from satsim.simulation import speed_response as sr
from satsim.simulation.plant import Plant, compile_plant
from satsim.simulation.threads import one_thread


@dataclass(frozen=True)
class SpeedMapResult:
    """A speed map.

    Attributes:
      speeds_rpm: (n_speeds x n_wheels) every wheel's speed at every map point.
      orders: the orders mapped.
      output_names, output_units: the model's outputs (units of a response to real loads).
      static_part, dynamic_part: (n_speeds x n_wheels x n_orders x n_outputs) complex
        response amplitudes y = Im(Y e^{i h phi_w}) to each wheel's loads at each order:
        the part independent of the static/dynamic relative phase, and the dynamic
        imbalance's part at relative phase 0 (``analysis.speed_map``).
      delta_rad: (n_wheels,) the configured relative phases.
      phases_rad: (n_wheels,) each wheel's angle at t = 0 (enters the coherent sum).
      tables: quantity -> its combinations; quantity_units: quantity -> unit.
      common_schedule: every wheel at the same speed at every point.
      linearity_error: ``SpeedModel.linearity_error``.
    """

    scenario: Scenario
    generated: GeneratedModel
    speeds_rpm: np.ndarray
    orders: tuple[float, ...]
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    static_part: np.ndarray
    dynamic_part: np.ndarray
    delta_rad: np.ndarray
    phases_rad: np.ndarray
    tables: dict[str, SpeedMapTable]
    quantity_units: dict[str, str]
    common_schedule: bool
    disturbance: WheelDisturbance
    linearity_error: float
    wall_time_s: float
    stage_times_s: dict[str, float] = field(default_factory=dict)
    notes: dict[str, str] = field(default_factory=dict)


def speed_groups(speeds_rpm: np.ndarray) -> tuple[tuple[int, ...], ...]:
    """Wheels (columns) with identical speeds at every map point, grouped, in first-wheel
    order."""
    groups: list[list[int]] = []
    for w in range(speeds_rpm.shape[1]):
        for g in groups:
            if np.array_equal(speeds_rpm[:, g[0]], speeds_rpm[:, w]):
                g.append(w)
                break
        else:
            groups.append([w])
    return tuple(tuple(g) for g in groups)


def _columns(dist: WheelDisturbance, orders, phases: np.ndarray, group_of: list[int],
             n_inputs: int) -> list[sr.Column]:
    """Wheel-major, then order, then the part independent of the static/dynamic relative
    phase and the dynamic imbalance's (``split_load_phasors``, per (rad/s)^2)."""
    splits = {h: split_load_phasors(dist, h, 1.0, phases) for h in orders}
    cols = []
    for w in range(len(phases)):
        for h in orders:
            for part in (splits[h].fixed[w], splits[h].dynamic[w]):
                u = np.zeros(n_inputs, dtype=complex)
                u[6 * w:6 * w + 6] = part
                cols.append(sr.Column(load=u, group=group_of[w], order=h))
    return cols


#: Peak refinement (``analysis.speed_map.refine_peaks``): a peak's bracket is bisected until it
#: spans this fraction of the map (0.14 rpm of 1000-8000 rpm: a 24 Hz mode of damping ratio
#: 0.1 % is 3 rpm wide at half power), in at most REFINE_ROUNDS rounds.
REFINE_WIDTH = 2e-5
REFINE_ROUNDS = 20
#: Only peaks at least this fraction of their quantity's largest value on the grid are
#: refined (the refinement is for the worst cases), one per grid point.
PEAK_FRACTION = 0.3


def _worst(Y: np.ndarray, cols: tuple[int, ...], delta: np.ndarray, coherent: bool
           ) -> np.ndarray:
    c = list(cols)
    return speed_map_table(Y[:, :, :, 0][..., c], Y[:, :, :, 1][..., c], delta,
                           coherent=coherent).worst


def refine_peaks(rpm: np.ndarray, Y: np.ndarray, solve, qty: dict[str, tuple[int, ...]],
                 delta: np.ndarray, coherent: bool, count: int
                 ) -> tuple[np.ndarray, np.ndarray, int]:
    """Bisect the ``count`` highest interior peaks of every quantity's worst case on the grid
    until each bracket spans REFINE_WIDTH of the map.

    ``rpm`` (n x n_wheels) and ``Y`` (n x n_wheels x n_orders x 2 x n_outputs: static and
    dynamic parts) are the grid, in map order; ``solve(rows)`` gives Y at new rows. New
    points lie on the map's path (each wheel's speed interpolated in the map parameter t,
    0 at the first point, 1 at the last). Each round a peak moves to the best of its point
    and its two neighbours and adds the midpoints of its bracket. Returns the merged map, in
    order, and the number of points added."""
    t = np.linspace(0.0, 1.0, len(rpm))
    peaks: dict[int, tuple[int, ...]] = {}  # grid point -> the first quantity peaking there
    for cols in qty.values():
        worst = _worst(Y, cols, delta, coherent)
        for k in peak_points(worst, count):
            if worst[k] >= PEAK_FRACTION * worst.max():
                peaks.setdefault(k, cols)
    peaks = [(cols, t[k]) for k, cols in sorted(peaks.items())]
    added = 0
    for _ in range(REFINE_ROUNDS):
        new: set[float] = set()
        moved = []
        worst_of: dict[tuple[int, ...], np.ndarray] = {}  # this round's, per quantity
        for cols, at in peaks:
            if cols not in worst_of:
                worst_of[cols] = _worst(Y, cols, delta, coherent)
            worst = worst_of[cols]
            i = int(np.searchsorted(t, at))
            i = i - 1 + int(np.argmax(worst[i - 1:i + 2]))  # climb to the best neighbour
            i = min(max(i, 1), len(t) - 2)
            moved.append((cols, t[i]))
            if t[i + 1] - t[i - 1] > REFINE_WIDTH:
                new.update((0.5 * (t[i - 1] + t[i]), 0.5 * (t[i] + t[i + 1])))
        peaks = moved
        new_t = np.array(sorted(new.difference(t.tolist())))
        if not new_t.size:
            break
        rows = np.column_stack([np.interp(new_t, t, rpm[:, w]) for w in range(rpm.shape[1])])
        order = np.argsort(np.concatenate([t, new_t]), kind="stable")
        t = np.concatenate([t, new_t])[order]
        rpm = np.vstack([rpm, rows])[order]
        Y = np.concatenate([Y, solve(rows)])[order]
        added += len(new_t)
    return rpm, Y, added


def run_speed_map(scenario: Scenario, *, speeds_rpm: np.ndarray | None = None,
                  plant: Plant | None = None, progress: Progress = SILENT) -> SpeedMapResult:
    """Run a ``speed_map`` scenario (see the module docstring).

    Args:
      speeds_rpm: (n_speeds x n_wheels) every wheel's speed at every point instead of
        ``analysis.speed_map``'s (e.g. a run-up's tracked speeds; not refined).
      plant: the compiled balanced run-up model of this scenario if the caller has it
        (``preflight.prepare``).
    Raises:
      ScenarioError: the scenario cannot be mapped (message names the key path).
    """
    clock = StageClock(progress, "building the model")
    sm = scenario.analysis.speed_map
    if plant is None:  # the loads are applied: rotors balanced
        plant = compile_plant(runup_model(scenario, balanced=True).generated)
    generated = plant.source
    n_w = wheel_count(scenario.model)
    rpm = (sm.speeds_rpm(n_w) if speeds_rpm is None
           else np.asarray(speeds_rpm, dtype=float).reshape(-1, n_w))
    groups = speed_groups(rpm)
    group_of = [next(i for i, g in enumerate(groups) if w in g) for w in range(n_w)]
    speeds = np.column_stack([rpm[:, g[0]] for g in groups]) * RAD_S_PER_RPM
    dist = disturbance_model(scenario.excitation.imbalance)
    orders = tuple(float(h) for h in (sm.orders or dist.orders()))
    phases = wheel_phases(scenario)
    delta = dynamic_phases(scenario)

    common = len(groups) == 1
    qty = quantities(generated.report_list(), plant.output_names)
    clock.stage("linearising")
    with one_thread():  # sparse LUs: see pipeline.runup (BLAS threads on a loaded machine)
        smodel = sr.speed_model(plant, groups, float(np.max(speeds)), n_wheels=n_w)
        clock.stage("solving", len(rpm), "speeds")
        cols = _columns(dist, orders, phases, group_of, plant.G.shape[0])
        solved = sr.speed_responses(smodel, speeds, cols, progress=progress.advance)
        Y = solved.values.reshape(len(rpm), n_w, len(orders), 2, -1)
        added = 0
        if speeds_rpm is None and sm.refine_peaks:
            def solve(rows: np.ndarray) -> np.ndarray:
                at = np.column_stack([rows[:, g[0]] for g in groups]) * RAD_S_PER_RPM
                return sr.speed_responses(smodel, at, cols, basis=solved.basis).values.reshape(
                    len(rows), n_w, len(orders), 2, -1)

            rpm, Y, added = refine_peaks(rpm, Y, solve, qty, delta, common, sm.refine_peaks)
    clock.stage("combining")
    fixed, dyn = Y[:, :, :, 0, :], Y[:, :, :, 1, :]
    units = plant.output_units
    tables = {name: speed_map_table(fixed[..., list(c)], dyn[..., list(c)], delta,
                                    coherent=common) for name, c in qty.items()}
    clock.done()
    prescribed = scenario.analysis.run_up.profile.control == SpeedControl.PRESCRIBED
    notes = {"wheels": str(n_w), "speed_groups": str(len(groups)),
             "servo_hz": (f"{rotor.SERVO_BANDWIDTH_HZ:g}" if prescribed else "none"),
             "loads": "applied at each wheel's mass centre (rotors balanced)",
             "solver": solved.method, "basis_size": str(solved.basis_size),
             "exact_solves": str(solved.exact_solves),
             "max_relative_residual": f"{solved.max_residual:.3g}",
             "refined_points": str(added)}
    return SpeedMapResult(scenario=scenario, generated=generated, speeds_rpm=rpm,
                          orders=orders, output_names=plant.output_names, output_units=units,
                          static_part=fixed, dynamic_part=dyn, delta_rad=delta,
                          phases_rad=phases, tables=tables,
                          quantity_units=quantity_units(generated.report_list()),
                          common_schedule=common, disturbance=dist,
                          linearity_error=smodel.linearity_error,
                          wall_time_s=clock.elapsed(),
                          stage_times_s=clock.times(),
                          notes=notes)
