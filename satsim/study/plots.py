"""Study plots: heat maps over two parameters, outputs against one, FRF overlays (Agg)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from satsim.analysis.frf import SweepFrf
from satsim.outputs.frf.plots import plot_frf
from satsim.scenario.schema import Spacing
from satsim.study.evaluate import Outcome
from satsim.study.load import Study
from satsim.study.sampling import parameter_values
from satsim.study.spec import Parameter, SamplingKind

#: Most cases drawn as overlaid FRF curves (one-parameter studies).
MAX_OVERLAY_CASES = 12


def _log(p: Parameter) -> bool:
    if p.range is not None:
        return p.range.spacing == Spacing.LOG
    vals = [v for v in p.values if isinstance(v, (int, float))]
    return len(vals) == len(p.values) and min(vals) > 0 and max(vals) / min(vals) > 50


def _numeric(p: Parameter, outcomes: list[Outcome]) -> bool:
    return all(isinstance(o.values[p.name], (int, float)) and not isinstance(o.values[p.name], bool)
               for o in outcomes)


def _marks(ax, study: Study, best: Outcome | None, xp: Parameter, yp: Parameter) -> None:
    if best is not None:
        ax.plot(best.values[xp.name], best.values[yp.name], "*", ms=14, mfc="w", mec="k",
                label=f"best feasible case {best.index}")
    ref = study.spec.reference
    if ref is not None and xp.name in ref.values and yp.name in ref.values:
        ax.plot(ref.values[xp.name], ref.values[yp.name], "X", ms=10, mfc="r", mec="k",
                label=ref.label)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best", framealpha=0.6)


def _finish(fig, ax, path: Path, xp: Parameter, yp: Parameter, title: str) -> str:
    """Axes scales and labels of a two-parameter plot; save and close; the file name."""
    ax.set_xscale("log" if _log(xp) else "linear")
    ax.set_yscale("log" if _log(yp) else "linear")
    ax.set_xlabel(xp.display)
    ax.set_ylabel(yp.display)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path.name


def heatmaps(folder: Path, study: Study, outcomes: list[Outcome], best: Outcome | None
             ) -> list[str]:
    """heatmap_<output>.png over a two-parameter grid; constraint bounds drawn as contours."""
    xp, yp = study.spec.parameters
    xs, ys = parameter_values(xp), parameter_values(yp)
    names = []
    constraints = {c.output: c for c in study.spec.constraints}
    grids = {o.name: np.array([c.outputs[o.name] for c in outcomes]).reshape(len(xs), len(ys)).T
             for o in study.spec.outputs}
    for out in study.spec.outputs:
        fig, ax = plt.subplots(figsize=(6.4, 5))
        mesh = ax.pcolormesh(xs, ys, grids[out.name], shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label=f"{out.name} ({study.units[out.name]})")
        k = 0
        for name, c in constraints.items():
            for level, side in ((c.min, "min"), (c.max, "max")):
                if level is not None and np.nanmin(grids[name]) < level < np.nanmax(grids[name]):
                    color = ("w", "r", "m", "c")[k % 4]
                    ax.contour(xs, ys, grids[name], levels=[level], colors=color,
                               linestyles="-" if side == "min" else "--", linewidths=1.3)
                    ax.plot([], [], color=color, ls="-" if side == "min" else "--",
                            label=f"{name} = {level:g} ({side})")
                    k += 1
        _marks(ax, study, best, xp, yp)
        names.append(_finish(fig, ax, folder / f"heatmap_{out.name}.png", xp, yp,
                             f"{study.spec.name}: {out.name}"))
    return names


def scatters(folder: Path, study: Study, outcomes: list[Outcome], best: Outcome | None
             ) -> list[str]:
    """scatter_<output>.png: the cases over the first two parameters, coloured by output."""
    xp, yp = study.spec.parameters[:2]
    x = [o.values[xp.name] for o in outcomes]
    y = [o.values[yp.name] for o in outcomes]
    names = []
    for out in study.spec.outputs:
        fig, ax = plt.subplots(figsize=(6.4, 5))
        sc = ax.scatter(x, y, c=[o.outputs[out.name] for o in outcomes], s=18, cmap="viridis")
        fig.colorbar(sc, ax=ax, label=f"{out.name} ({study.units[out.name]})")
        _marks(ax, study, best, xp, yp)
        names.append(_finish(fig, ax, folder / f"scatter_{out.name}.png", xp, yp,
                             f"{study.spec.name}: {out.name} ({len(outcomes)} cases)"))
    return names


def versus(folder: Path, study: Study, outcomes: list[Outcome]) -> list[str]:
    """outputs.png: every output against the one parameter."""
    p = study.spec.parameters[0]
    outs = study.spec.outputs
    fig, axes = plt.subplots(len(outs), 1, figsize=(7, 2.4 * len(outs) + 0.6), squeeze=False,
                             sharex=True)
    x = [o.values[p.name] for o in outcomes]
    for ax, out in zip(axes[:, 0], outs):
        ax.plot(x, [o.outputs[out.name] for o in outcomes], "o-", ms=3)
        ax.set_ylabel(f"{out.name}\n({study.units[out.name]})", fontsize=8)
        ax.set_xscale("log" if _log(p) else "linear")
        ax.grid(True, which="both", alpha=0.3)
    axes[-1, 0].set_xlabel(p.display)
    fig.suptitle(study.spec.name, fontsize=10)
    fig.tight_layout()
    fig.savefig(folder / "outputs.png", dpi=110)
    plt.close(fig)
    return ["outputs.png"]


def overlays(folder: Path, study: Study, outcomes: list[Outcome]) -> list[str]:
    """frf_<scenario>.png: the FRF of every case of a one-parameter study, overlaid."""
    p = study.spec.parameters[0]
    names = []
    for scen in study.spec.scenarios:
        sweeps = [(o.values[p.name], o.frf[scen]) for o in outcomes
                  if o.frf and scen in o.frf and o.frf[scen].outputs]
        if sweeps:
            plot_frf(folder / f"frf_{scen}.png", sweeps, title=f"{study.spec.name}: {scen}",
                     study_label=p.display)
            names.append(f"frf_{scen}.png")
    return names


def study_plots(folder: Path, study: Study, outcomes: list[Outcome], best: Outcome | None
                ) -> list[str]:
    """The plots that fit the study's shape; the file names written."""
    params = study.spec.parameters
    ok = [o for o in outcomes if not o.error]
    if not ok or not all(_numeric(p, outcomes) for p in params[:2]):
        return []
    if len(params) == 1:
        names = versus(folder, study, outcomes)
        return names + overlays(folder, study, outcomes)
    if len(params) == 2 and study.spec.sampling.kind == SamplingKind.GRID:
        return heatmaps(folder, study, outcomes, best)
    return scatters(folder, study, outcomes, best)


def search_plot(path: Path, study: Study, history: tuple[Outcome, ...], best: Outcome,
                feasible: list[bool]) -> None:
    """Every case the optimiser ran over the first two parameters, coloured by objective."""
    xp, yp = study.spec.parameters[:2]
    obj = study.spec.objective.output
    fig, ax = plt.subplots(figsize=(6.4, 5))
    values = np.array([o.outputs[obj] for o in history])
    finite = values[np.isfinite(values)]
    norm = matplotlib.colors.Normalize(*(np.percentile(finite, [1, 99]) if len(finite) else (0, 1)))
    for flag, marker, label in ((True, "o", "feasible"), (False, "x", "infeasible")):
        sel = [o for o, f in zip(history, feasible) if f is flag]
        if sel:
            ax.scatter([o.values[xp.name] for o in sel], [o.values[yp.name] for o in sel],
                       c=[o.outputs[obj] for o in sel], marker=marker, s=14, cmap="viridis",
                       norm=norm, label=label)
    fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap="viridis"), ax=ax,
                 label=f"{obj} ({study.units[obj]})")
    ax.plot(best.values[xp.name], best.values[yp.name], "*", ms=16, mfc="w", mec="k",
            label="optimum")
    ref = study.spec.reference
    if ref is not None:
        ax.plot(ref.values[xp.name], ref.values[yp.name], "X", ms=10, mfc="r", mec="k",
                label=ref.label)
    ax.set_xlim(xp.range.start, xp.range.stop)
    ax.set_ylim(yp.range.start, yp.range.stop)
    ax.legend(fontsize=7, loc="best")
    _finish(fig, ax, path, xp, yp, f"{study.spec.name}: {len(history)} cases run")


def frf_pair(path: Path, curves: list[tuple[str, SweepFrf]], *, title: str) -> None:
    """One panel per FRF output: the labelled sweeps' curves in dB."""
    names = [o.name for o in curves[0][1].outputs]
    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.8 * len(names) + 0.6), squeeze=False,
                             sharex=True)
    styles: list[dict[str, Any]] = [{"color": "C0", "lw": 1.6}, {"color": "C3", "ls": "--"}]
    for ax, name in zip(axes[:, 0], names):
        for (label, sweep), style in zip(curves, styles * len(curves)):
            ax.semilogx(sweep.freqs_hz, sweep.output(name).db, label=label, **style)
        ax.set_ylabel(f"{name}\n(dB re 1 {curves[0][1].output(name).unit})", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[-1, 0].set_xlabel("frequency (Hz)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
