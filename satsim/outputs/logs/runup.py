"""Logs of a run-up (``analysis.method: run_up``): ``log.mcap`` and ``recording.rrd``.

``write_runup_logs`` hands the frames a run-up kept (``RunUpRecord.trace``, a
``satsim.simulation.runup.RunUpTrace`` at the steps of ``log_steps``) to
``satsim.outputs.logs.write.write_logs`` as one trace on the run-up's own time line (its
simulation time), so the model, poses, plates, sensors, outputs and hinges are logged as for
a dwell, and adds through a ``LogExtension``:

- MCAP: ``/wheel_speed`` (rpm), ``/loads`` (N, N m), ``/motors`` (N m, rad, rad/s) per
  frame, ``/orders`` (the order tracks against wheel speed, one message per window) and the
  metadata record ``run_up``;
- Rerun: ``series/wheel_speed_rpm/...``, ``series/loads/...``, ``series/motor/...`` on the
  ``time`` timeline, ``orders/<output>/order<h>/...`` on ``wheel_speed_rpm`` and ``time``.

Channels and units: docs/logging.md ("Run-ups").
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from satsim.excitation.schedule import RAD_S_PER_RPM
from satsim.modelgen.rotor import WheelNames
from satsim.outputs.logs.common import LogExtension, entity_path
from satsim.outputs.logs.mcap_writer import channel_schema
from satsim.outputs.logs.model import ModelInfo
from satsim.outputs.logs.timeline import Segment, frame_freqs, log_ns
from satsim.outputs.logs.write import LoggedCase, LogSummary, write_logs
from satsim.outputs.runup.settings import runup_settings
from satsim.simulation import runup as sim
from satsim.simulation.spinning import wheel_names


def load_unit(name: str) -> str:
    """Unit of a load channel: N for ``..load_force_*``, N m for ``..load_torque_*``."""
    return "N m" if "load_torque" in name else "N"


def _motor_units(names: WheelNames) -> dict[str, str]:
    return {names.motor: "N m", names.servo_angle: "rad", names.servo_speed: "rad/s"}


def _json(message: dict) -> str:
    return json.dumps(message, separators=(",", ":"), allow_nan=False)


class RunUpLogs(LogExtension):
    """The run-up's own channels and views (see the module docstring)."""

    absolute_outputs = True
    frequency_label = "wheel rotation frequency, order 1 (Hz)"
    timeline_text = ("Time line `time`: the run-up's simulation time (s); the frames come "
                     "in bursts where the whole sweep would exceed the frame budget (see "
                     "docs/logging.md). `series/drive_frequency_hz` is the speed schedule's "
                     "rotation frequency (order 1, Hz), `series/wheel_speed_rpm` the wheel "
                     "speeds. Order tracks are on the `wheel_speed_rpm` timeline (rpm) and "
                     "on `time` (window centres).")

    def __init__(self, result):
        self.result = result
        self.trace = result.record.trace

    # ---------------------------------------------------------------------------- MCAP

    def metadata(self) -> dict[str, dict[str, str]]:
        s = runup_settings(self.result)
        log = self.result.scenario.outputs.log
        tr = self.trace
        return {"run_up": {
            "profile": json.dumps(s["profile"]),
            "orders": json.dumps(s["orders"]),
            "motor_reaction": s["motor_reaction"],
            "imbalance_method": s["imbalance_method"],
            "wheel_phases_deg": json.dumps(s["wheel_phases_deg"]),
            "dynamic_phase_deg": json.dumps(s["dynamic_phase_deg"]),
            "frames": str(len(tr.time_s)),
            "max_frames": str(sim.MAX_LOG_FRAMES),
            "frame_rule": (f"{log.frames_per_period} frames per period of the highest order "
                           f"at the current speed (equally spaced in wheel angle); if that "
                           f"exceeds {sim.MAX_LOG_FRAMES} frames, bursts of "
                           f"{log.periods:g} periods of that order at evenly spaced start "
                           f"times (satsim.simulation.runup.log_steps)"),
            "windows": str(s["windows"]),
        }}

    def mcap(self, ch, infos: list[ModelInfo], segments: list[Segment]) -> None:
        info, seg = infos[0], segments[0]
        tr = self.trace
        common = {"input": tr.input_name, "case": seg.case}
        freq = frame_freqs(tr).tolist()
        ns_sens, ns_state = log_ns(seg.timeline(tr.time_s)), log_ns(seg.timeline(tr.state_time_s))
        m = info.model
        wheels = wheel_names(m)

        hinges = [w.hinge for w in wheels]
        dofs = [int(m.jnt_dofadr[m.joint(h).id]) for h in hinges]
        rpm = np.asarray(tr.qvel, dtype=float)[:, dofs] / RAD_S_PER_RPM
        schedule_rpm = np.asarray(tr.schedule_speed, dtype=float) / RAD_S_PER_RPM
        cid = ch.channel("/wheel_speed", "satsim.WheelSpeed", channel_schema(
            "satsim.WheelSpeed", "Wheel speeds after the step, at t_s: each wheel's hinge "
            "speed relative to its housing and the speed profile's, in rpm "
            "(rad/s x 60 / 2 pi)",
            {"speed_rpm": {"type": "object", "description": "hinge joint -> its speed (rpm)",
                           "properties": {h: {"type": "number"} for h in hinges}},
             "schedule_rpm": {"type": "number", "description": "the speed profile's wheel "
                              "speed (analysis.run_up.profile) at t_s (rpm)"}}),
            {"unit": "rpm", "wheels": json.dumps(hinges)})
        ch.add(cid, "/wheel_speed", ns_state, [
            _json({"speed_rpm": dict(zip(hinges, row)), "schedule_rpm": s, "t_s": t,
                   "freq_hz": f, **common})
            for row, s, t, f in zip(rpm.tolist(), schedule_rpm.tolist(),
                                    np.asarray(tr.state_time_s).tolist(), freq)])

        t_s = np.asarray(tr.time_s).tolist()
        if tr.loads is not None:
            _held_values(
                ch, "/loads", "satsim.WheelLoads", "Applied imbalance (and harmonic) loads at "
                "each wheel's mass centre, held over [t_s, t_s + timestep]: forces (N) and "
                "torques (N m) along the wheel's mount frame e1, e2, a (load_force_r1/_r2/"
                "_axial, load_torque_r1/_r2/_axial), sampled at the step midpoint and "
                "hold-compensated (docs/runup.md); as actuator controls, or as xfrc_applied "
                "on a rigid mount", "values", {n: load_unit(n) for n in tr.load_names},
                np.asarray(tr.loads), (ns_sens, t_s, freq, common),
                frame="each wheel's mount frame e1, e2, a")
        acts = _actuators(m)
        units = {n: u for w in wheels for n, u in _motor_units(w).items() if n in acts}
        _held_values(
            ch, "/motors", "satsim.Motors", "Each wheel's drive controls, held over [t_s, "
            "t_s + timestep]: motor feedforward torque I dOmega/dt (N m, *wheel_motor), and "
            "with a prescribed speed the PD servo's set points, angle (rad, "
            "*wheel_servo_angle) and speed (rad/s, *wheel_servo_speed)", "ctrl", units,
            np.asarray(tr.ctrl)[:, [acts[n] for n in units]], (ns_sens, t_s, freq, common))

        self._orders(ch, seg)

    def _orders(self, ch, seg: Segment) -> None:
        r = self.result
        track = r.track
        units = dict(zip(r.output_names, r.output_units))
        curves = self._curves()
        per_order = {
            "order": {"type": "number", "description": "order h (multiple of the wheel speed)"},
            "frequency_hz": {"type": "number", "description": "h x wheel speed / 2 pi (Hz)"},
            "near_resonance": {"type": "integer", "description": "1 if within a mode's "
                               "half-power band (else 0)"},
            "sweep_transient": {"type": "integer", "description": "1 where a sweep cannot "
                                "follow the steady state (runup.csv's sweep_transient)"},
            "phase_deg": {"type": "object", "description": "output -> phase of the tracked "
                          "amplitude (deg; y = amp sin(h phi + phase))"},
            **{f"{kind}_amplitude" if kind != "tracked" else "amplitude": {
                "type": "object", "description": f"output -> {text} (output unit, channel "
                "metadata 'units')"} for kind, text, _ in curves},
        }
        cid = ch.channel("/orders", "satsim.OrderTrack", channel_schema(
            "satsim.OrderTrack", "Order tracks against wheel speed, one message per tracking "
            "window at its centre t_s (as runup.csv): the window's mean wheel speed (rpm) "
            "and per order the tracked amplitude and phase of every output with the "
            "predictions beside it",
            {"wheel_speed_rpm": {"type": "number", "description": "weighted mean wheel speed "
                                 "over the window (rpm)"},
             "revolutions": {"type": "number", "description": "window length (revolutions)"},
             "orders": {"type": "array", "items": {"type": "object",
                                                   "properties": per_order}}}),
            {"units": json.dumps(units), "phase_convention": "y(t) = amp * sin(order * phi(t) "
             "+ phase), phi the speed schedule's angle (phi(0) = 0)"})
        names = r.output_names
        amplitudes = [np.abs(values) for _, _, values in curves]
        messages = []
        for k in range(len(track.time_s)):
            orders = []
            for j, h in enumerate(track.orders):
                entry = {"order": float(h), "frequency_hz": float(track.frequency_hz[k, j]),
                         "near_resonance": int(r.near_resonance[k, j]),
                         "sweep_transient": int(r.sweep_transient[k, j]),
                         "phase_deg": dict(zip(names, np.degrees(
                             np.angle(track.amplitude[k, j])).tolist()))}
                for (kind, _, values), amp in zip(curves, amplitudes):
                    key = "amplitude" if kind == "tracked" else f"{kind}_amplitude"
                    entry[key] = {names[c]: float(amp[k, j, c]) for c in _finite_outputs(values)}
                orders.append(entry)
            messages.append(_json({
                "wheel_speed_rpm": float(track.rpm[k]),
                "revolutions": float(track.revolutions[k]), "orders": orders,
                "t_s": float(track.time_s[k]),
                "freq_hz": float(track.speed[k] / (2 * np.pi)), "input": self.trace.input_name,
                "case": seg.case}))
        ch.add(cid, "/orders", log_ns(seg.timeline(track.time_s)), messages)

    def _curves(self) -> list[tuple[str, str, np.ndarray]]:
        """(kind, what it is, n_win x n_ord x n_out complex amplitudes) of each curve."""
        r = self.result
        out = [("tracked", "tracked amplitude of the time-domain run-up", r.track.amplitude),
               ("linear", "steady-state amplitude of the model linearised while spinning",
                r.linear)]
        if r.at_rest is not None:
            what = "steady-state amplitude of the model at rest (unit-force FRF x loads)"
            out.append(("at_rest", what, r.at_rest))
        if r.exact is not None:
            out.append(("exact", "analytic spinning platform on legs (leg forces only)",
                        r.exact))
        return out

    # --------------------------------------------------------------------------- Rerun

    def rerun(self, rr, rec, infos: list[ModelInfo], segments: list[Segment]) -> None:
        info, seg = infos[0], segments[0]
        tr = self.trace
        m = info.model
        state_idx = [rr.TimeColumn("time", duration=seg.timeline(tr.state_time_s))]
        sens_idx = [rr.TimeColumn("time", duration=seg.timeline(tr.time_s))]

        def series(path: str, label: str, values, idx) -> None:
            rec.log(path, rr.SeriesLines(names=label), static=True)
            rec.send_columns(path, indexes=idx,
                             columns=rr.Scalars.columns(scalars=np.asarray(values, float)))

        wheels = wheel_names(m)
        for w in wheels:
            dof = int(m.jnt_dofadr[m.joint(w.hinge).id])
            series(entity_path("series/wheel_speed_rpm", w.hinge), f"{w.hinge} (rpm)",
                   np.asarray(tr.qvel)[:, dof] / RAD_S_PER_RPM, state_idx)
        series("series/wheel_speed_rpm/schedule", "speed profile (rpm)",
               np.asarray(tr.schedule_speed) / RAD_S_PER_RPM, state_idx)
        if tr.loads is not None:
            for c, name in enumerate(tr.load_names):
                series(entity_path("series/loads", name), f"{name} ({load_unit(name)})",
                       np.asarray(tr.loads)[:, c], sens_idx)
        acts = _actuators(m)
        for w in wheels:
            if w.motor in acts:
                series(entity_path("series/motor", w.motor), f"{w.motor} feedforward torque (N m)",
                       np.asarray(tr.ctrl)[:, acts[w.motor]], sens_idx)

        r = self.result
        track = r.track
        idx = [rr.TimeColumn("wheel_speed_rpm",
                             sequence=np.round(track.rpm).astype(np.int64)),
               rr.TimeColumn("time", duration=seg.timeline(track.time_s))]
        for kind, _, values in self._curves():
            for c in _finite_outputs(values):
                name, unit = r.output_names[c], r.output_units[c]
                for j, h in enumerate(track.orders):
                    series(entity_path("orders", name, f"order{h:g}", kind),
                           f"{name} order {h:g} {kind} ({unit})", np.abs(values[:, j, c]), idx)

    def views(self, rrb) -> list:
        return [rrb.TimeSeriesView(origin="series/wheel_speed_rpm", name="wheel speed (rpm)"),
                rrb.TimeSeriesView(origin="orders",
                                   name="order tracks (output units) — timeline wheel_speed_rpm"),
                rrb.TimeSeriesView(origin="series/loads", name="imbalance loads (N, N m)"),
                rrb.TimeSeriesView(origin="series/motor", name="motor torque (N m)")]


def _held_values(ch, topic: str, title: str, description: str, key: str,
                 units: dict[str, str], values: np.ndarray, stamps: tuple,
                 **metadata: str) -> None:
    """A channel of messages {key: {name: value}}, one per frame (names and units from
    ``units``, values (n x len(units))); stamps: (log times ns, t_s, freq_hz, common)."""
    ns, t_s, freq, common = stamps
    names = list(units)
    cid = ch.channel(topic, title, channel_schema(title, description, {key: {
        "type": "object", "description": "name -> value (unit: channel metadata 'units')",
        "properties": {n: {"type": "number", "description": u} for n, u in units.items()}}}),
        {"units": json.dumps(units), **metadata})
    ch.add(cid, topic, ns, [_json({key: dict(zip(names, row)), "t_s": t, "freq_hz": f, **common})
                            for row, t, f in zip(values.tolist(), t_s, freq)])


def _actuators(m) -> dict[str, int]:
    return {m.actuator(i).name: i for i in range(m.nu)}


def _finite_outputs(values: np.ndarray) -> list[int]:
    """Outputs whose curve is finite everywhere (the analytic curve has leg forces only)."""
    return [c for c in range(values.shape[-1]) if np.all(np.isfinite(values[..., c]))]


def write_runup_logs(folder: Path, *, scenario_text: str, result) -> LogSummary:
    """Write ``log.mcap`` and/or ``recording.rrd`` of a run-up into ``folder``.

    Args:
      folder: the run folder (being written).
      scenario_text: the scenario YAML as run.
      result: satsim.pipeline.runup.RunUpResult whose ``record.trace`` holds the frames (run_runup
        keeps them when outputs.log.mcap or outputs.log.rerun is on).
    """
    if result.record.trace is None:
        raise ValueError("write_runup_logs: the run-up kept no frames; run_runup keeps them "
                         "only when outputs.log.mcap or outputs.log.rerun is on")
    return write_logs(folder, scenario_text=scenario_text, scenario=result.scenario,
                      results=[LoggedCase(result.generated, (result.record.trace,))],
                      extension=RunUpLogs(result))
