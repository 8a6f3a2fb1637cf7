"""Compare a run with a measurement: match outputs, interpolate onto the run's grid, write
compare.png and compare.json (mean |dB difference|, FRAC, peak-frequency shifts)."""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.analysis.correlation import (
    MAX_PEAK_RATIO,
    PEAK_COUNT,
    common_band,
    frac,
    interpolate,
    mean_abs_db_difference,
    peak_shifts,
)
from satsim.analysis.frf import to_db
from satsim.errors import DataFileError
from satsim.outputs.compare.curves import Curve, measured_curves, run_curves

#: At most this many matched outputs are drawn in compare.png (all are in compare.json).
MAX_PLOTTED = 16

DEFINITIONS = {
    "band_hz": "frequencies covered by both the run and the measurement",
    "mean_abs_db_difference": "frequency-weighted mean over the band of |20 log10|H_run| - "
                              "20 log10|H_measured||, measurement interpolated onto the run's "
                              "grid (log magnitude and unwrapped phase, linear in frequency)",
    "frac": "frequency response assurance criterion |sum conj(H_run) H_measured|^2 / "
            "(sum |H_run|^2 sum |H_measured|^2) over the band's run grid points; on magnitudes "
            "where the measurement has no phase (phase_used false)",
    "peaks": f"the {PEAK_COUNT} largest run peaks in the band (parabolic refinement in dB), "
             f"each paired with the nearest measured peak (own grid) within a factor "
             f"{MAX_PEAK_RATIO} in frequency; shift = measured - run",
}


def _key_text(c: Curve) -> dict:
    if c.key[0] == "uff":
        return {"response_node": c.key[1], "response_direction": c.key[2],
                "reference_node": c.key[3], "reference_direction": c.key[4]}
    return {"column": c.key[1]}


def _correlate(model: Curve, measured: Curve) -> dict | None:
    band = common_band(model.freqs_hz, measured.freqs_hz)
    if band is None:
        return None
    sel = (model.freqs_hz >= band[0]) & (model.freqs_hz <= band[1])
    if sel.sum() < 2:
        return None
    f = model.freqs_hz[sel]
    h_model = model.h[sel]
    h_meas = interpolate(measured.freqs_hz, measured.h, f)
    phase = model.has_phase and measured.has_phase
    if not phase:
        h_model, h_meas = np.abs(h_model), np.abs(h_meas)
    return {
        "output": model.label, "measured_label": measured.label, **_key_text(model),
        "band_hz": [band[0], band[1]], "points": int(sel.sum()), "phase_used": phase,
        "mean_abs_db_difference": mean_abs_db_difference(f, h_model, h_meas),
        "frac": frac(h_model, h_meas),
        "peaks": peak_shifts(model.freqs_hz, model.h, measured.freqs_hz, measured.h, band),
    }


def _plot(path: Path, pairs: list[tuple[Curve, Curve, dict]], title: str) -> None:
    shown = pairs[:MAX_PLOTTED]
    fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.6 * len(shown) + 0.6), squeeze=False)
    for ax, (model, meas, row) in zip(axes[:, 0], shown):
        ax.plot(meas.freqs_hz, to_db(meas.h), color="C1", lw=1.0, label="measured")
        ax.plot(model.freqs_hz, to_db(model.h), color="C0", lw=1.4, label="run")
        ax.axvspan(*row["band_hz"], color="C2", alpha=0.06, lw=0)
        for p in row["peaks"]:
            ax.plot(p["model_hz"], p["model_db"], "v", color="C0", ms=5)
            if p["measured_hz"] is not None:
                ax.plot(p["measured_hz"], p["measured_db"], "v", color="C1", ms=5)
        ax.set_title(f"{model.label}: FRAC {row['frac']:.3f}, mean |dB diff| "
                     f"{row['mean_abs_db_difference']:.2f} dB", fontsize=9)
    save_channel_figure(path, fig, axes, title, shown=len(shown), total=len(pairs))


def save_channel_figure(path: Path, fig, axes, title: str, *, shown: int, total: int) -> None:
    """A figure of one FRF panel per channel (dB against log frequency): each panel's grid and
    legend, the x label, the title saying how many of how many channels it shows; saved, closed."""
    for ax in axes[:, 0]:
        ax.set_xscale("log")
        ax.set_ylabel("dB")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("frequency (Hz)")
    more = f" (first {shown} of {total})" if total > shown else ""
    fig.suptitle(title + more, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def compare_measured(run: Path, measured: Path, out: Path) -> dict:
    """Correlate run folder ``run`` with the measured FRF file ``measured``; write
    ``out``/compare.png and compare.json; return the comparison.

    UFF 58 datasets match the run's frf.uff by response and reference node and direction
    (|code|; opposite signs flip the measured FRF); CSV columns match frf.csv's output names.

    Raises:
      DataFileError: unreadable files, nothing matched, or no matched output with a common
        band of at least two run frequencies (exit code 2; nothing written).
    """
    run, measured, out = Path(run), Path(measured), Path(out)
    fmt, meas = measured_curves(measured)
    model = {c.key: c for c in run_curves(run, fmt)}
    matched = [(model[m.key], m) for m in meas if m.key in model]
    if not matched:
        how = ("response/reference node and direction (frf_nodes.csv, frf_channels.csv)"
               if fmt == "uff" else "column name (<output>_mag, <output>_db)")
        raise DataFileError(
            f"MEASURED {measured}: none of its {len(meas)} FRF(s) matches an output of {run} "
            f"by {how}; measured: {', '.join(c.label for c in meas[:6])}"
            f"{', ...' if len(meas) > 6 else ''}; run: "
            f"{', '.join(c.label for c in list(model.values())[:6])}"
            f"{', ...' if len(model) > 6 else ''}")
    pairs, no_band = [], []
    for mod, mea in matched:
        row = _correlate(mod, mea)
        if row is None:
            no_band.append(mod.label)
        else:
            pairs.append((mod, mea, row))
    if not pairs:
        m0, x0 = matched[0]
        raise DataFileError(
            f"MEASURED {measured}: covers no common band with {run} (at least two of the run's "
            f"frequencies inside the measured range); e.g. {m0.label}: run "
            f"{m0.freqs_hz.min():.6g}-{m0.freqs_hz.max():.6g} Hz, measured "
            f"{x0.freqs_hz.min():.6g}-{x0.freqs_hz.max():.6g} Hz")
    used = {m.key for m, _ in matched}
    summary = {}
    if (run / "summary.json").is_file():
        try:
            summary = json.loads((run / "summary.json").read_text())
        except json.JSONDecodeError:
            summary = {}
    result = {
        "run": str(run), "measured": str(measured), "format": fmt,
        "scenario": summary.get("scenario"),
        "matched": [row for _, _, row in pairs],
        "no_common_band": no_band,
        "unmatched_measured": [m.label for m in meas if m.key not in model],
        "unmatched_run": [c.label for k, c in model.items() if k not in used],
        "definitions": DEFINITIONS,
    }
    out.mkdir(parents=True, exist_ok=True)
    _plot(out / "compare.png", pairs, f"{summary.get('scenario') or run.name} vs {measured.name}")
    (out / "compare.json").write_text(json.dumps(result, indent=2) + "\n")
    return result
