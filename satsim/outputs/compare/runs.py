"""Compare two run folders: overlay their FRFs and report the change of their band means."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.errors import ScenarioError


def _read(run: Path) -> tuple[dict, dict[str, np.ndarray]]:
    try:
        summary = json.loads((run / "summary.json").read_text())
        with (run / "frf.csv").open() as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, json.JSONDecodeError) as err:
        raise ScenarioError(f"{run}: not a satsim run folder ({err})") from None
    cols = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]
            if k == "frequency_hz" or k.endswith("_mag")}
    return summary, cols


def compare_runs(run_a: Path, run_b: Path, out: Path) -> dict:
    """Write compare.png and compare.json into ``out``; return the comparison.

    ``mean_accel_1_100hz`` changes are percentages, 100 (B - A) / A; band means in dB are
    differences B - A in dB.
    """
    sa, ca = _read(run_a)
    sb, cb = _read(run_b)
    result: dict = {"run_a": str(run_a), "run_b": str(run_b),
                    "scenario_a": sa.get("scenario"), "scenario_b": sb.get("scenario")}
    if "mean_accel_1_100hz" in sa and "mean_accel_1_100hz" in sb:
        ma, mb = sa["mean_accel_1_100hz"], sb["mean_accel_1_100hz"]
        result["mean_accel_1_100hz_a"] = ma
        result["mean_accel_1_100hz_b"] = mb
        result["mean_accel_change_percent"] = {
            k: 100.0 * (mb[k] - ma[k]) / ma[k] for k in ma if k in mb}
    if "mean_transmissibility_db_30_200hz" in sa and "mean_transmissibility_db_30_200hz" in sb:
        ta, tb = sa["mean_transmissibility_db_30_200hz"], sb["mean_transmissibility_db_30_200hz"]
        result["mean_transmissibility_change_db"] = {k: tb[k] - ta[k] for k in ta if k in tb}
    names = [k[:-4] for k in ca if k.endswith("_mag") and k in cb]
    main = [n for n in names if n in ("accel_top", "accel_side")] or names
    if not main:
        raise ScenarioError(f"{run_a} and {run_b} have no FRF output in common")
    fig, axes = plt.subplots(len(main), 1, figsize=(8, 3 * len(main) + 0.5), squeeze=False)
    for ax, n in zip(axes[:, 0], main):
        unit = sa.get("units", {}).get(f"{n}_mag", "")
        for label, s, c in ((sa.get("scenario", "A"), sa, ca), (sb.get("scenario", "B"), sb, cb)):
            ax.semilogy(c["frequency_hz"], c[f"{n}_mag"], label=label)
        ax.set_ylabel(f"{n} ({unit})")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("frequency (Hz)")
    fig.suptitle(f"{sa.get('scenario')} vs {sb.get('scenario')}")
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "compare.png", dpi=120)
    plt.close(fig)
    (out / "compare.json").write_text(json.dumps(result, indent=2) + "\n")
    return result
