"""What a calibration writes: summary.json (the fitted values with their 95 % intervals, the
correlations, what the data cannot tell apart, every channel's FRAC, mean |dB difference|
and peak shifts before and after), the calibrated scenario.yaml, calibration.png (measured,
initial and calibrated FRF of every channel) and evaluations.csv."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.analysis.correlation import frac, mean_abs_db_difference, peak_shifts
from satsim.analysis.frf import to_db
from satsim.calibrate import fit
from satsim.calibrate.fit import Evaluations, Search, Statistics
from satsim.calibrate.params import Param
from satsim.calibrate.targets import Target
from satsim.outputs.compare.measured import save_channel_figure

#: At most this many channels are drawn in calibration.png (all are in summary.json).
MAX_PLOTTED = 12


def channel_metrics(t: Target, h: np.ndarray) -> dict[str, Any]:
    """FRAC, mean |dB difference| and peak shifts of a model curve against a target, as
    ``satsim compare`` reports them (on the measured lines)."""
    band = (float(t.freqs_hz[0]), float(t.freqs_hz[-1]))
    return {"frac": frac(h, t.h),
            "mean_abs_db_difference": mean_abs_db_difference(t.freqs_hz, h, t.h),
            "peaks": peak_shifts(t.freqs_hz, h, t.freqs_hz, t.h, band)}


def parameter_table(params: tuple[Param, ...], found: Search, st: Statistics
                    ) -> dict[str, dict[str, Any]]:
    """summary.json ``parameters``: {key path: value, ci95, ...}."""
    out = {}
    for j, p in enumerate(params):
        ci = st.ci95[j]
        value = float(found.values[j])
        out[p.path] = {
            "value": value, "initial": p.initial, "ci95": list(ci) if ci else None,
            "ci95_percent": ([100 * (ci[0] / value - 1), 100 * (ci[1] / value - 1)]
                             if ci and value != 0 else None),
            "scale": "log10" if p.log else "linear", "bounds": [p.lo, p.hi],
            "identifiable": p.path not in st.non_identifiable,
            "at_bound": p.path in st.at_bound,
        }
    return out


def identifiability(params: tuple[Param, ...], st: Statistics) -> list[dict[str, Any]]:
    """summary.json ``non_identifiable``: each combination the data do not determine."""
    out = []
    for a, b, c in st.pairs:
        out.append({"parameters": [a, b], "why": f"estimates correlated {c:+.4f} (beyond "
                    f"+-{fit.MAX_CORRELATION:g}): the data fix a combination of the two, not each"})
    scale = {p.path: ("log10 " if p.log else "") for p in params}
    for s, combo in st.combinations:
        text = " ".join(f"{v:+.2f} {scale[n]}{n}" for n, v in combo.items())
        out.append({"parameters": list(combo), "why": f"singular value {s:.2g} of the "
                    f"largest: the data do not move along {text}"})
    return out


def write_evaluations(path: Path, params: tuple[Param, ...], log: Evaluations) -> None:
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["evaluation", "stage", *[p.path for p in params], "sum_of_squares"])
        for i, (stage, values, cost) in enumerate(log.rows):
            w.writerow([i, stage, *[f"{v:.10g}" for v in values], f"{cost:.10g}"])


def plot(path: Path, targets: list[Target], before: list[np.ndarray],
         after: list[np.ndarray], title: str) -> None:
    """Measured, initial and calibrated magnitude of every channel (dB re 1 of its unit)."""
    shown = list(zip(targets, before, after))[:MAX_PLOTTED]
    fig, axes = plt.subplots(len(shown), 1, figsize=(8, 2.5 * len(shown) + 0.6), squeeze=False)
    for ax, (t, h0, h1) in zip(axes[:, 0], shown):
        ax.plot(t.freqs_hz, to_db(t.h), ".", color="0.4", ms=2.5, label="measured")
        ax.plot(t.freqs_hz, to_db(h0), color="C1", lw=1.0, label="initial")
        ax.plot(t.freqs_hz, to_db(h1), color="C0", lw=1.4, label="calibrated")
        ax.set_title(t.label, fontsize=9)
    save_channel_figure(path, fig, axes, title, shown=len(shown), total=len(targets))
