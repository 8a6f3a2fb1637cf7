"""Results tables: one row per case (CSV always, Parquet where pyarrow is installed)."""

from __future__ import annotations

import csv
import importlib.util
import json
import math
from pathlib import Path
from typing import Any

from satsim.study.evaluate import Outcome


def case_rows(outcomes: list[Outcome], *, index: str = "case") -> list[dict[str, Any]]:
    """{index, parameters..., outputs..., error} per outcome, in the outcomes' order."""
    return [{index: o.index, **o.values, **o.outputs, "error": o.error} for o in outcomes]


def _cell(v: Any) -> str:
    """Exact text of a value: floats round-trip (repr), other YAML values as JSON."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (int, str)):
        return str(v)
    return json.dumps(v, sort_keys=True)


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    columns = list(rows[0]) if rows else []
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh, lineterminator="\n")
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_cell(row[c]) for c in columns])


def parquet_available() -> bool:
    return importlib.util.find_spec("pyarrow") is not None


def _column(values: list[Any]):
    import pyarrow as pa

    if all(isinstance(v, bool) for v in values):
        return pa.array(values, type=pa.bool_())
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return pa.array(values, type=pa.int64())
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return pa.array([float(v) for v in values], type=pa.float64())
    if all(isinstance(v, str) for v in values):
        return pa.array(values, type=pa.string())
    return pa.array([_cell(v) for v in values], type=pa.string())


def write_parquet(path: Path, rows: list[dict[str, Any]]) -> bool:
    """Write a Parquet table; False (nothing written) where pyarrow is not installed."""
    if not parquet_available() or not rows:
        return False
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table({c: _column([r[c] for r in rows]) for c in rows[0]})
    pq.write_table(table, path)
    return True


def write_tables(folder: Path, stem: str, rows: list[dict[str, Any]]) -> list[str]:
    """``stem``.csv and, where possible, ``stem``.parquet; the names written."""
    write_csv(folder / f"{stem}.csv", rows)
    names = [f"{stem}.csv"]
    if write_parquet(folder / f"{stem}.parquet", rows):
        names.append(f"{stem}.parquet")
    return names


def finite_or_none(v: float) -> float | None:
    """For JSON: NaN and infinities become null."""
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None
