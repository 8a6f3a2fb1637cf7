"""Run-up outputs: runup.csv, the summary dict and the PNGs of a ``RunUpResult``."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from satsim.analysis.campbell import QUASI_STEADY_MIN_RATIO
from satsim.analysis.frf import resultant, to_db
from satsim.analysis.imbalance_phase import PHASE_SHIFTS_DEG, PHASE_STEP_DEG, over_dynamic_phase
from satsim.analysis.runup import (
    RINGING_DECAY_TIMES,
    WINDOW_REVOLUTIONS,
    mean_over_speed,
    resultant_groups,
    significant,
)
from satsim.outputs.provenance import summary_header
from satsim.outputs.run_folder import write_columns_csv
from satsim.outputs.runup.settings import runup_settings
from satsim.pipeline.runup import RunUpResult

CSV_FILE = "runup.csv"
PLOTS = {"orders": "runup_orders.png", "waterfall": "waterfall.png",
         "campbell": "campbell.png"}
#: Phase reference of every amplitude in runup.csv.
PHASE_CONVENTION = ("y(t) = amp * sin(order * phi(t) + phase), phi = wheel angle from the "
                    "rotor's local +x (where the static imbalance sits) at phi = 0; with "
                    "several wheels phi is the schedule's angle (phi(0) = 0) and wheel w "
                    "turns at wheel_phases_deg[w] + phi")


def _has_exact(result: RunUpResult, c: int) -> bool:
    return result.exact is not None and bool(np.all(np.isfinite(result.exact[:, :, c])))


def column_units(result: RunUpResult) -> dict[str, str]:
    """Unit of every runup.csv column."""
    units = {"time_s": "s", "wheel_speed_rpm": "rpm", "order": "1", "frequency_hz": "Hz",
             "near_resonance": "1 if within a mode's band (else 0)",
             "sweep_transient": ("1 if within max(2 zeta f_n, sqrt(sweep rate)) of a mode "
                                 "that the order crosses faster than quasi-steady or within "
                                 f"{RINGING_DECAY_TIMES:g} decay times after the crossing "
                                 "(else 0)")}
    for name, unit in zip(result.output_names, result.output_units):
        units[f"{name}_amp"] = unit
        units[f"{name}_db"] = f"dB re 1 {unit}"
        units[f"{name}_phase_deg"] = "deg"
        units[f"{name}_linear_amp"] = unit
        units[f"{name}_linear_phase_deg"] = "deg"
        if result.at_rest is not None:
            units[f"{name}_at_rest_amp"] = unit
        if _has_exact(result, result.output_names.index(name)):
            units[f"{name}_exact_amp"] = unit
    for base, cols in _groups(result).items():
        unit = result.output_units[cols[0]]
        units[f"{base}_amp"] = f"{unit} (resultant: sqrt of the sum of the squared x, y, z amps)"
        units[f"{base}_linear_amp"] = unit
        for end in ("min", "max"):
            units[f"{base}_linear_{end}_over_dynamic_phase_amp"] = (
                f"{unit} ({end} of the linear resultant over every wheel's dynamic imbalance "
                f"turned by the same further 0 ... {PHASE_SHIFTS_DEG[-1]:g} deg)")
    return units


def _groups(result: RunUpResult) -> dict[str, tuple[int, ...]]:
    return resultant_groups(result.generated.report_list(), result.output_names)


def runup_columns(result: RunUpResult) -> dict[str, np.ndarray]:
    """Column -> values; one row per (window, order), windows in time order."""
    tr = result.track
    nw, no = len(tr.time_s), len(tr.orders)
    cols: dict[str, np.ndarray] = {
        "time_s": np.repeat(tr.time_s, no),
        "wheel_speed_rpm": np.repeat(tr.rpm, no),
        "order": np.tile(tr.orders, nw),
        "frequency_hz": tr.frequency_hz.reshape(-1),
        "near_resonance": result.near_resonance.reshape(-1).astype(int),
        "sweep_transient": result.sweep_transient.reshape(-1).astype(int),
    }
    for c, name in enumerate(result.output_names):
        a = tr.amplitude[:, :, c].reshape(-1)
        lin = result.linear[:, :, c].reshape(-1)
        cols[f"{name}_amp"] = np.abs(a)
        cols[f"{name}_db"] = to_db(a)
        cols[f"{name}_phase_deg"] = np.degrees(np.angle(a))
        cols[f"{name}_linear_amp"] = np.abs(lin)
        cols[f"{name}_linear_phase_deg"] = np.degrees(np.angle(lin))
        if result.at_rest is not None:
            cols[f"{name}_at_rest_amp"] = np.abs(result.at_rest[:, :, c].reshape(-1))
        if _has_exact(result, c):
            cols[f"{name}_exact_amp"] = np.abs(result.exact[:, :, c].reshape(-1))
    for base, group in _groups(result).items():
        cols[f"{base}_amp"] = resultant(tr.amplitude, group).reshape(-1)
        cols[f"{base}_linear_amp"] = resultant(result.linear, group).reshape(-1)
        amp = np.stack([_phase_spread(result, j, group).amplitude for j in range(no)], axis=-1)
        cols[f"{base}_linear_min_over_dynamic_phase_amp"] = amp.min(axis=0).reshape(-1)
        cols[f"{base}_linear_max_over_dynamic_phase_amp"] = amp.max(axis=0).reshape(-1)
    return cols


def _phase_spread(result: RunUpResult, j: int, group: tuple[int, ...]):
    """Order j's linear resultant of ``group`` over the common change of the deltas."""
    return over_dynamic_phase(result.linear[:, j], result.linear_dynamic[:, j], group)


#: What the summary's ``dynamic_phase_spread`` varies, and how.
PHASE_SPREAD_NOTE = (
    "every wheel's dynamic imbalance turned by the same further Delta about its spin axis "
    f"(excitation.imbalance.dynamic_phase_deg + Delta), Delta = 0, {PHASE_STEP_DEG:g}, ..., "
    f"{PHASE_SHIFTS_DEG[-1]:g} deg ({len(PHASE_SHIFTS_DEG)} values; Delta = 0: the configured "
    "deltas); static imbalance, harmonics and wheel angles unchanged; on the linear "
    "prediction (model linearised about the spinning wheels), by superposition: linear + "
    "(e^{i Delta} - 1) x its dynamic-imbalance part. peak_db, mean_over_speed_db: "
    "[min, max] over Delta of the peak over speed and of the mean over speed, dB re the "
    "configured deltas' value; at_any_speed_db: [min, max] over Delta and speed of each "
    "speed's change; worst_case: the largest amplitude over Delta and speed")


def _db_range(values: np.ndarray) -> list[float] | None:
    finite = values[np.isfinite(values)]
    return [float(finite.min()), float(finite.max())] if finite.size else None


def phase_spread_summary(result: RunUpResult) -> dict[str, Any]:
    """Per resultant quantity and order: the linear prediction's worst case and spread over a
    common change of every wheel's dynamic-imbalance phase (PHASE_SPREAD_NOTE)."""
    tr = result.track
    out: dict[str, Any] = {}
    for base, group in _groups(result).items():
        for j, h in enumerate(tr.orders):
            spread = _phase_spread(result, j, group)
            amp = spread.amplitude
            i, k = spread.worst()
            out[f"{base}@{h:g}"] = {
                "unit": result.output_units[group[0]],
                "worst_case": {"amplitude": float(amp[i, k]), "rpm": float(tr.rpm[k]),
                               "frequency_hz": float(tr.frequency_hz[k, j]),
                               "delta_change_deg": float(spread.shifts_deg[i])},
                "configured_peak": {"amplitude": float(amp[0].max()),
                                    "rpm": float(tr.rpm[int(np.argmax(amp[0]))])},
                "peak_db": _db_range(spread.change_db(amp.max(axis=1))),
                "mean_over_speed_db": _db_range(spread.change_db(
                    [mean_over_speed(tr.rpm, a) for a in amp])),
                "at_any_speed_db": _db_range(spread.change_db(amp)),
            }
    return out


def resultant_summary(result: RunUpResult) -> dict[str, Any]:
    """Per resultant quantity and order: its mean over the speed range (tracked, linearised
    spinning model, model at rest) and its peak."""
    tr = result.track
    out: dict[str, Any] = {}
    for base, group in _groups(result).items():
        for j, h in enumerate(tr.orders):
            amp = resultant(tr.amplitude[:, j], group)
            k = int(np.argmax(amp))
            entry = {"unit": result.output_units[group[0]],
                     "mean_over_speed": mean_over_speed(tr.rpm, amp),
                     "mean_over_speed_linear": mean_over_speed(
                         tr.rpm, resultant(result.linear[:, j], group)),
                     "peak": {"rpm": float(tr.rpm[k]), "frequency_hz": float(tr.frequency_hz[k, j]),
                              "amplitude": float(amp[k])}}
            if result.at_rest is not None:
                entry["mean_over_speed_at_rest"] = mean_over_speed(
                    tr.rpm, resultant(result.at_rest[:, j], group))
            out[f"{base}@{h:g}"] = entry
    return out


def write_runup_csv(path: Path, result: RunUpResult) -> None:
    cols = runup_columns(result)
    write_columns_csv(path, cols)


def _max_err(a: np.ndarray, b: np.ndarray, mask: np.ndarray) -> float | None:
    if not mask.any():
        return None
    return float(np.max(np.abs(to_db(a[mask]) - to_db(b[mask]))))


def _peaks(result: RunUpResult) -> dict[str, Any]:
    """Per output and order: the tracked amplitude's peak over speed."""
    tr = result.track
    peaks: dict[str, Any] = {}
    for c, name in enumerate(result.output_names):
        for j, h in enumerate(tr.orders):
            amp = np.abs(tr.amplitude[:, j, c])
            k = int(np.argmax(amp))
            peaks[f"{name}@{h:g}"] = {"rpm": float(tr.rpm[k]),
                                      "frequency_hz": float(tr.frequency_hz[k, j]),
                                      "amplitude": float(amp[k]), "unit": result.output_units[c]}
    return peaks


def _errors(result: RunUpResult, far: np.ndarray, steady: np.ndarray) -> dict[str, dict]:
    """Per significant output and order: the largest dB error of each prediction, by where."""
    tr = result.track
    sig = significant(result.linear, result.output_units)
    err: dict[str, dict] = {"linear": {}, "linear_far": {}, "linear_steady": {}, "exact": {}}
    every = np.ones(len(tr.time_s), dtype=bool)
    for c, name in enumerate(result.output_names):
        for j, h in enumerate(tr.orders):
            if not sig[j, c]:
                continue
            key = f"{name}@{h:g}"
            tracked, lin = tr.amplitude[:, j, c], result.linear[:, j, c]
            err["linear"][key] = _max_err(tracked, lin, every)
            err["linear_far"][key] = _max_err(tracked, lin, far[:, j])
            err["linear_steady"][key] = _max_err(tracked, lin, steady[:, j])
            if _has_exact(result, c):
                err["exact"][key] = _max_err(tracked, result.exact[:, j, c], every)
    return err


def _run_up_entry(result: RunUpResult, settings: dict[str, Any]) -> dict[str, Any]:
    """The summary's ``run_up``: the profile, orders and how the run-up was tracked."""
    return {
        "profile": settings["profile"],
        "orders": settings["orders"],
        "imbalance_method": settings["imbalance_method"],
        "window_revolutions": WINDOW_REVOLUTIONS,
        "decimation": result.record.decimation,
        "windows": settings["windows"],
        "motor_reaction": settings["motor_reaction"],
        **result.notes,
    }


def _disturbance_entry(result: RunUpResult, settings: dict[str, Any]) -> dict[str, Any]:
    """The summary's ``disturbance``: the imbalance model and the wheels' phases."""
    imb = result.scenario.excitation.imbalance
    dist = result.disturbance
    return {"static_kg_m": dist.static, "dynamic_kg_m2": dist.dynamic,
            "harmonics": [x.model_dump() for x in imb.harmonics],
            "harmonic_phases_rad": dist.phases.tolist(), "seed": dist.seed,
            "wheel_phases_deg": settings["wheel_phases_deg"],
            "wheel_phases_source": ("excitation.imbalance.phases_deg"
                                    if imb.phases_deg is not None else
                                    "default: wheel 0 at 0, others drawn from the "
                                    "seed (satsim.excitation.imbalance.wheel_phases)"),
            "dynamic_phase_deg": settings["dynamic_phase_deg"],
            "source": imb.source}


def _quasi_steady_entry(result: RunUpResult) -> dict[str, Any]:
    """The summary's ``quasi_steady``: the criterion and every resonance crossing."""
    return {
        "criterion": (f"time in the half-power band >= {QUASI_STEADY_MIN_RATIO:g} decay "
                      "time constants: sweep rate <= 4 pi zeta^2 f^2 / "
                      f"{QUASI_STEADY_MIN_RATIO:g}"),
        "all_crossings_quasi_steady": all(c.quasi_steady for c in result.crossings),
        "crossings": [{"order": c.order, "mode": c.mode, "rpm": c.rpm,
                       "frequency_hz": c.freq_hz, "damping_ratio": c.damping_ratio,
                       "whirl": c.whirl, "sweep_rate_hz_s": c.sweep_rate_hz_s,
                       "ratio": None if not np.isfinite(c.ratio) else c.ratio,
                       "cycles_in_band": None if not np.isfinite(c.cycles_in_band)
                       else c.cycles_in_band,
                       "quasi_steady": c.quasi_steady} for c in result.crossings],
    }


def _campbell_entries(result: RunUpResult) -> dict[str, Any]:
    """The natural frequencies at rest and at top speed (none without a Campbell diagram)."""
    camp = result.campbell
    out: dict[str, Any] = {}
    if camp is not None:
        out["natural_frequencies_hz_at_rest"] = camp.freqs_hz[0].tolist()
        out["damping_ratios_at_rest"] = camp.damping_ratios[0].tolist()
        if camp.spinning:
            out["natural_frequencies_hz_at_top_speed"] = camp.freqs_hz[-1].tolist()
            out["whirl_at_top_speed"] = camp.whirl[-1].tolist()
        out["top_speed_rpm"] = float(camp.rpm[-1])
    return out


def runup_summary(result: RunUpResult, *, wall_time_s: float | None = None) -> dict[str, Any]:
    """The summary.json content of a run-up (JSON types only)."""
    sc = result.scenario
    settings = runup_settings(result)
    far = ~(result.near_resonance | result.sweep_transient)
    steady = ~result.sweep_transient
    err = _errors(result, far, steady)
    out: dict[str, Any] = {
        **summary_header(sc, force_amplitude=False),
        "run_up": _run_up_entry(result, settings),
        "disturbance": _disturbance_entry(result, settings),
        "phase_convention": PHASE_CONVENTION,
        "units": column_units(result),
        "time_steps": result.steps,
        "peaks": _peaks(result),
        "max_abs_error_db_vs_linear": err["linear"],
        "max_abs_error_db_vs_linear_away_from_resonance": err["linear_far"],
        "windows_away_from_resonance": int(far.sum()),
        "max_abs_error_db_vs_linear_outside_sweep_transients": err["linear_steady"],
        "windows_outside_sweep_transients": int(steady.sum()),
        "order_resultants": resultant_summary(result),
        "dynamic_phase_spread": {"varied": PHASE_SPREAD_NOTE,
                                 "resultants": phase_spread_summary(result)},
        "quasi_steady": _quasi_steady_entry(result),
        "wall_time_s": round(result.wall_time_s if wall_time_s is None else wall_time_s, 3),
        "wall_time_s_by_stage": result.stage_times_s,
    }
    if err["exact"]:
        out["max_abs_error_db_vs_exact"] = err["exact"]
    out.update(_campbell_entries(result))
    return out


def write_runup(folder: Path, result: RunUpResult, *, plot: bool = True,
                wall_time_s: float | None = None) -> dict[str, Any]:
    """Write runup.csv and (with ``plot``) runup_orders.png, waterfall.png, campbell.png into
    ``folder``; return the summary dict (for summary.json)."""
    from satsim.outputs.runup import plots as runup_plots

    folder = Path(folder)
    write_runup_csv(folder / CSV_FILE, result)
    if plot:
        runup_plots.plot_orders(folder / PLOTS["orders"], result)
        if result.waterfalls:
            runup_plots.plot_waterfall(folder / PLOTS["waterfall"], result)
        runup_plots.plot_campbell(folder / PLOTS["campbell"], result)
    return runup_summary(result, wall_time_s=wall_time_s)
