"""PNG plots of FRFs (matplotlib, no display needed)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from satsim.analysis.frf import TRUST_THRESHOLD_DB, SweepFrf, to_db
from satsim.scenario.schema import Method


def plot_frf(path: Path, sweeps: list[tuple[Any, SweepFrf]], *, title: str,
             study_label: str | None = None) -> None:
    """One panel per output: the run's FRF (markers for time domain) with linear and exact curves."""
    names = [o.name for o in sweeps[0][1].outputs]
    height = 2.8 * len(names) + 0.6  # inches
    fig, axes = plt.subplots(len(names), 1, figsize=(8, height), squeeze=False, sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, name in enumerate(names):
        ax = axes[j, 0]
        flagged = False  # one legend entry for the untrusted lines of every case
        for k, (value, sweep) in enumerate(sweeps):
            o = sweep.output(name)
            f = sweep.freqs_hz
            c = colors[k % len(colors)]
            case = None if value is None else f"{study_label or 'value'} = {value:g}"
            if sweep.method == Method.FREQUENCY_DOMAIN:
                ax.semilogx(f, o.db, "-", color=c, label=case or "linearised MuJoCo")
            else:
                ax.semilogx(f, to_db(o.linear), "-", color=c, lw=1, alpha=0.6,
                            label=None if case else "linearised MuJoCo")
                what = "MuJoCo " + sweep.method.replace("_", " ")
                ax.semilogx(f, o.db, "o", color=c, ms=3, label=case or what)
                bad = o.untrusted
                if bad.any():  # only lines whose residual transient is too large
                    ax.semilogx(f[bad], o.db[bad], "x", color="red", ms=7, mew=1.5,
                                label=None if flagged else
                                f"residual transient > {TRUST_THRESHOLD_DB:g} dB re response "
                                f"(untrusted)")
                    flagged = True
            if o.reference is not None:
                ax.semilogx(f, to_db(o.reference), ":", color="0.3", lw=1.2,
                            label=None if k else o.reference_label)
            if o.exact is not None:
                ax.semilogx(f, to_db(o.exact), "--", color="k" if case is None else c, lw=1,
                            label=None if case else "exact (closed form)")
        unit = sweeps[0][1].output(name).unit
        ax.set_ylabel(f"{name}\n(dB re 1 {unit})")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("frequency (Hz)")
    if len(sweeps) > 1:
        title += "\nmarkers: MuJoCo sine dwell, thin line: linearised MuJoCo, dashed: exact"
    fig.suptitle(title, fontsize=10, y=1 - 0.1 / height, va="top")
    # Fixed margins in inches (room for the two-line y labels, the x label and a two-line
    # title): tight_layout drew the 8-panel cube figure once more only to measure it (1.8 s
    # of 2.5).
    fig.subplots_adjust(left=1.0 / 8, right=1 - 0.15 / 8, bottom=0.55 / height,
                        top=1 - (0.75 if len(sweeps) > 1 else 0.45) / height, hspace=0.12)
    fig.savefig(path, dpi=120)
    plt.close(fig)
