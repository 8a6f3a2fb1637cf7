"""FRF tables (frf.csv): one row per frequency (and per study case)."""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import numpy as np

from satsim.analysis.frf import SweepFrf, to_db


def column_units(sweep: SweepFrf) -> dict[str, str]:
    """Unit of every frf.csv column."""
    units = {"frequency_hz": "Hz"}
    for o in sweep.outputs:
        units[f"{o.name}_mag"] = o.unit
        units[f"{o.name}_db"] = f"dB re 1 {o.unit}"
        units[f"{o.name}_phase_deg"] = "deg"
        if o.exact is not None:
            units[f"{o.name}_exact_db"] = f"dB re 1 {o.unit}"
        if o.reference is not None:
            units[f"{o.name}_lumped_db"] = f"dB re 1 {o.unit}"
        if sweep.method != "frequency_domain":
            units[f"{o.name}_linear_db"] = f"dB re 1 {o.unit}"
            units[f"{o.name}_transient_db"] = f"dB re |{o.name}| (residual transient)"
    return units


def frf_columns(sweep: SweepFrf) -> dict[str, np.ndarray]:
    """Column name -> values, in the order of frf.csv."""
    cols: dict[str, np.ndarray] = {"frequency_hz": sweep.freqs_hz}
    for o in sweep.outputs:
        cols[f"{o.name}_mag"] = np.abs(o.response)
        cols[f"{o.name}_db"] = o.db
        cols[f"{o.name}_phase_deg"] = o.phase_deg
        if o.exact is not None:
            cols[f"{o.name}_exact_db"] = to_db(o.exact)
        if o.reference is not None:
            cols[f"{o.name}_lumped_db"] = to_db(o.reference)
        if sweep.method != "frequency_domain":
            cols[f"{o.name}_linear_db"] = to_db(o.linear)
            cols[f"{o.name}_transient_db"] = o.transient_db
    return cols


def write_frf_csv(path: Path, sweeps: list[tuple[Any, SweepFrf]], study_column: str | None) -> None:
    """Write frf.csv; with a study, every row carries the case's parameter value last."""
    header: list[str] | None = None
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        for value, sweep in sweeps:
            cols = frf_columns(sweep)
            if header is None:
                header = list(cols) + ([study_column] if study_column else [])
                writer.writerow(header)
            for i in range(len(sweep.freqs_hz)):
                row = [f"{cols[c][i]:.10g}" for c in cols]
                writer.writerow(row + ([value] if study_column else []))
