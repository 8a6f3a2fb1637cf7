"""The README's jitter maps: the cube's speed map with the rigid and the elastic bottom joint,
side by side (issue 17).

    python bench/jitter_maps.py [--png docs/jitter_map.png]

Runs ``scenarios/cube_rigid_speedmap.yaml`` and ``scenarios/cube_elastic_speedmap.yaml``
(200 speeds 1000-8000 rpm, six HR12 wheels, the 20 kg optical payload on the top plate, the
main job's 12-cell cube), prints per quantity the worst case at its worst speed, its mean
over speed, the RSS and the worst over the static/dynamic relative phase, rigid vs elastic,
and draws the payload's line-of-sight rotation (worst case and RSS, with the RSS band over the
relative phase) against wheel speed for both.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.analysis.runup import mean_over_speed
from satsim.pipeline.speed_map import run_speed_map
from satsim.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
JOINTS = ("rigid", "elastic")
QUANTITIES = ("accel_top", "accel_side", "accel_payload", "los_payload")
MICRO = {"rad": (1e6, "urad"), "m/s^2": (1e3, "mm/s^2")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--png", type=Path, default=ROOT / "docs" / "jitter_map.png")
    args = ap.parse_args()
    maps = {j: run_speed_map(load_scenario(ROOT / "scenarios" / f"cube_{j}_speedmap.yaml"))
            for j in JOINTS}
    print(f"{'quantity':<14} {'':<8} {'worst':>9} {'at rpm':>7} {'mean':>9} {'rss':>9} "
          f"{'any phase':>9}  (worst case over wheels and orders; unit)")
    for q in QUANTITIES:
        for j in JOINTS:
            r = maps[j]
            tb, unit = r.tables[q], r.quantity_units[q]
            f, shown = MICRO[unit]
            rpm = r.speeds_rpm[:, 0]
            k = int(tb.worst.argmax())
            print(f"{q:<14} {j:<8} {f * tb.worst[k]:9.4g} {rpm[k]:7.0f} "
                  f"{f * mean_over_speed(rpm, tb.worst):9.4g} {f * tb.rss.max():9.4g} "
                  f"{f * tb.worst_any_phase.max():9.4g}  {shown}")
        rigid, elastic = (maps[j].tables[q].worst for j in JOINTS)
        peak = 100 * (elastic.max() / rigid.max() - 1)
        means = {j: mean_over_speed(maps[j].speeds_rpm[:, 0], maps[j].tables[q].worst)
                 for j in JOINTS}  # each map on its own points (peaks refined)
        mean = 100 * (means["elastic"] / means["rigid"] - 1)
        print(f"{'':<14} elastic vs rigid: worst {peak:+.0f} %, mean {mean:+.0f} %")
    rpm = np.linspace(1000.0, 8000.0, 2001)  # both maps on one grid (their points differ)
    rigid, elastic = (np.interp(rpm, maps[j].speeds_rpm[:, 0], maps[j].tables["los_payload"].worst)
                      for j in JOINTS)
    high = rpm > 4000.0
    ratio = rigid / elastic
    print(f"los_payload worst case, rigid / elastic above 4000 rpm: {ratio[high].min():.2g} to "
          f"{ratio[high].max():.2g}")
    worse = elastic > rigid
    edges = np.flatnonzero(np.diff(np.r_[0, worse.astype(int), 0]))
    for lo, hi in zip(edges[::2], edges[1::2]):
        print(f"  elastic above rigid at {rpm[lo]:.0f}-{rpm[hi - 1]:.0f} rpm, up to "
              f"{(elastic[lo:hi] / rigid[lo:hi]).max():.2g} times")
    fig, ax = plt.subplots(figsize=(8, 4.2))
    for j, colour in zip(JOINTS, ("tab:red", "tab:blue")):
        r = maps[j]
        tb, rpm = r.tables["los_payload"], r.speeds_rpm[:, 0]
        ax.plot(rpm, 1e6 * tb.worst, color=colour, lw=1.5, label=f"{j} bottom: worst case")
        ax.plot(rpm, 1e6 * tb.rss, color=colour, lw=1.0, ls="--", label=f"{j} bottom: RSS")
        ax.fill_between(rpm, 1e6 * tb.rss_phase_min, 1e6 * tb.rss_phase_max, color=colour,
                        alpha=0.15, lw=0)
    ax.set_yscale("log")
    ax.set_xlabel("wheel speed, all six wheels (rpm)")
    ax.set_ylabel("payload line-of-sight rotation (urad)")
    ax.set_title("Jitter map: HR12 imbalance of six wheels, 20 kg payload on the top plate "
                 "(band: RSS over the static/dynamic relative phase)", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.png, dpi=110)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
