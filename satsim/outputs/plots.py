"""PNG plots of FRFs (matplotlib, no display needed)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from satsim.analysis.frf import SweepFrf, to_db  # noqa: E402


def plot_frf(path: Path, sweeps: list[tuple[Any, SweepFrf]], *, title: str,
             study_label: str | None = None) -> None:
    """One panel per output: the run's FRF (markers for time domain) with linear and exact curves."""
    names = [o.name for o in sweeps[0][1].outputs]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.8 * len(names) + 0.6), squeeze=False,
                             sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for j, name in enumerate(names):
        ax = axes[j, 0]
        for k, (value, sweep) in enumerate(sweeps):
            o = sweep.output(name)
            f = sweep.freqs_hz
            c = colors[k % len(colors)]
            tag = "" if value is None else f"{study_label or 'value'} = {value:g}  "
            if sweep.method == "frequency_domain":
                ax.semilogx(f, o.db, "-", color=c, label=f"{tag}linearised MuJoCo")
            else:
                ax.semilogx(f, to_db(o.linear), "-", color=c, lw=1, alpha=0.6,
                            label=f"{tag}linearised MuJoCo")
                ax.semilogx(f, o.db, "o", color=c, ms=3, label=f"{tag}MuJoCo sine dwell")
            if o.exact is not None:
                ax.semilogx(f, to_db(o.exact), "--", color="k" if len(sweeps) == 1 else c,
                            lw=1, label=f"{tag}exact" if len(sweeps) == 1 or k == 0 else None)
        unit = sweeps[0][1].output(name).unit
        ax.set_ylabel(f"{name}\n(dB re 1 {unit})")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axes[-1, 0].set_xlabel("frequency (Hz)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
