"""Read FRFs to correlate: a run folder's (frf.uff, frf.csv) and a measured file (UFF 58 or a
CSV in the frf.csv layout), as curves keyed for matching."""

from __future__ import annotations

import csv
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from satsim.errors import DataFileError
from satsim.outputs.frf.uff import CHANNELS_CSV, FRF_UFF

#: UFF 58 function types read as FRFs: 4 frequency response function, 5 transmissibility.
FRF_FUNCTION_TYPES = (4, 5)
UFF_SUFFIXES = (".uff", ".unv", ".uf")


@dataclass(frozen=True)
class Curve:
    """One FRF to match.

    Attributes:
      key: ("uff", response node, |direction|, reference node, |direction|) or ("csv", name).
      label: what to call it (output / input, or the frf.csv output name).
      freqs_hz: (n,) increasing frequencies (Hz).
      h: (n,) complex FRF, or real magnitudes where the file has no phase; UFF curves are
        turned to positive directions (multiplied by the signs of both direction codes).
      has_phase: False for magnitude-only curves.
    """

    key: tuple
    label: str
    freqs_hz: np.ndarray
    h: np.ndarray
    has_phase: bool


def _sign(direction: int) -> int:
    return -1 if direction < 0 else 1


def uff_curves(path: Path, *, what: str) -> tuple[list[Curve], list[int]]:
    """Datasets 58 of ``path`` as curves, and the study cases (``ver_num``) seen.

    Raises:
      DataFileError: unreadable, or no FRF dataset 58 (naming ``what`` and the file).
    """
    import pyuff

    try:
        sets = pyuff.UFF(str(path)).read_sets()
    except Exception as err:  # noqa: BLE001 (pyuff raises bare Exceptions)
        raise DataFileError(f"{what} {path}: cannot be read as a universal file ({err})") from None
    sets = [sets] if isinstance(sets, dict) else list(sets)
    frfs = [s for s in sets if s.get("type") == 58 and s.get("func_type") in FRF_FUNCTION_TYPES]
    if not frfs:
        types = sorted({s.get("type") for s in sets if s.get("type") is not None})
        raise DataFileError(f"{what} {path}: no FRF dataset 58 (function type 4 or 5); the "
                            f"file has datasets {types}")
    curves, cases = [], []
    for s in frfs:
        f = np.asarray(s["x"], dtype=float)
        h = np.asarray(s["data"])
        rsp, ref = int(s["rsp_dir"]), int(s["ref_dir"])
        order = np.argsort(f)
        label = str(s.get("id1", "")).strip() or f"{s['rsp_node']}:{rsp}/{s['ref_node']}:{ref}"
        curves.append(Curve(key=("uff", int(s["rsp_node"]), abs(rsp), int(s["ref_node"]),
                                 abs(ref)),
                            label=label, freqs_hz=f[order],
                            h=(h * _sign(rsp) * _sign(ref))[order],
                            has_phase=bool(np.iscomplexobj(h))))
        cases.append(int(s.get("ver_num", 0)))
    return curves, sorted(set(cases))


def csv_curves(path: Path, *, what: str) -> list[Curve]:
    """Curves of a CSV in the frf.csv layout: ``frequency_hz`` and, per output,
    ``<out>_mag`` (or ``<out>_db``) with ``<out>_phase_deg`` where known.

    Raises:
      DataFileError: unreadable, no ``frequency_hz``, no magnitude column, repeated frequencies
        (a study table) or non-numeric values.
    """
    try:
        with Path(path).open(newline="") as fh:
            rows = list(csv.DictReader(fh))
    except (OSError, UnicodeDecodeError, csv.Error) as err:
        raise DataFileError(f"{what} {path}: cannot be read as CSV ({err})") from None
    if not rows or "frequency_hz" not in rows[0]:
        raise DataFileError(f"{what} {path}: needs a 'frequency_hz' column and one row per "
                            "frequency (the frf.csv layout)")
    cols = list(rows[0])

    def column(name: str) -> np.ndarray:
        try:
            return np.array([float(r[name]) for r in rows])
        except (TypeError, ValueError):
            raise DataFileError(f"{what} {path}: column {name!r} has a value that is not a "
                                "number") from None

    f = column("frequency_hz")
    if len(np.unique(f)) != len(f):
        raise DataFileError(f"{what} {path}: frequencies repeat (a study table?); give one "
                            "row per frequency")
    order = np.argsort(f)
    names = list(dict.fromkeys(c[:-4] if c.endswith("_mag") else c[:-3] for c in cols
                               if c.endswith("_mag") or (c.endswith("_db") and not any(
                                   c.endswith(s) for s in ("_exact_db", "_lumped_db",
                                                           "_linear_db", "_transient_db")))))
    curves = []
    for n in names:
        mag = column(f"{n}_mag") if f"{n}_mag" in cols else 10 ** (column(f"{n}_db") / 20)
        has_phase = f"{n}_phase_deg" in cols
        h = mag * np.exp(1j * np.radians(column(f"{n}_phase_deg"))) if has_phase else mag
        curves.append(Curve(("csv", n), n, f[order], h[order], has_phase))
    if not curves:
        raise DataFileError(f"{what} {path}: no '<output>_mag' or '<output>_db' column")
    return curves


def is_uff(path: Path) -> bool:
    """By suffix (.uff, .unv, .uf), else by content (a universal file starts with '-1')."""
    path = Path(path)
    if path.suffix.lower() in UFF_SUFFIXES:
        return True
    if path.suffix.lower() == ".csv":
        return False
    try:
        with path.open("rb") as fh:
            head = fh.read(64).split()
    except OSError:
        return False
    return bool(head) and head[0] == b"-1"


def measured_curves(path: Path) -> tuple[str, list[Curve]]:
    """("uff" or "csv", curves) of a measured file."""
    path = Path(path)
    if not path.is_file():
        raise DataFileError(f"MEASURED {path}: not a file")
    if is_uff(path):
        curves, cases = uff_curves(path, what="MEASURED")
        if len(cases) > 1:
            raise DataFileError(f"MEASURED {path}: holds {len(cases)} cases (version numbers "
                                f"{cases}); give one case per file")
        return "uff", curves
    return "csv", csv_curves(path, what="MEASURED")


def run_curves(run: Path, kind: str) -> list[Curve]:
    """The run folder's curves of ``kind`` ("uff": frf.uff, "csv": frf.csv), labelled by
    output and input (frf_channels.csv) for UFF.

    Raises:
      DataFileError: not a run folder, no such file, or a study run (several cases).
    """
    run = Path(run)
    if kind == "uff":
        path = run / FRF_UFF
        if not path.is_file():
            raise DataFileError(f"RUN_DIR {run}: has no {FRF_UFF}; rerun it with this satsim "
                                "(`satsim run SCENARIO --out RUN_DIR`)")
        curves, cases = uff_curves(path, what="RUN_DIR")
        if len(cases) > 1:
            raise DataFileError(f"RUN_DIR {run}: is a study ({len(cases)} cases); compare one "
                                "case's run with a measurement")
        names = {}
        if (run / CHANNELS_CSV).is_file():
            with (run / CHANNELS_CSV).open(newline="") as fh:
                for r in csv.DictReader(fh):
                    key = ("uff", int(r["response_node"]), abs(int(r["response_direction"])),
                           int(r["reference_node"]), abs(int(r["reference_direction"])))
                    names[key] = f"{r['output']} / {r['input']}"
        return [Curve(c.key, names.get(c.key, c.label), c.freqs_hz, c.h, c.has_phase)
                for c in curves]
    path = run / "frf.csv"
    if not path.is_file():
        raise DataFileError(f"RUN_DIR {run}: not a satsim run folder (no frf.csv)")
    return csv_curves(path, what="RUN_DIR")
