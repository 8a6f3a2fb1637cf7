"""UFF building blocks shared by satsim's files: units (164), nodes (15), text fields, checks."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np

from satsim.analysis.nodes import Node, NodeRole
from satsim.errors import OutputError

#: UFF "specific data types" (records 8-11 of dataset 58, record 6 of dataset 55).
DATA_TYPE = {"unknown": 0, "general": 1, "displacement": 8, "reaction force": 9,
             "velocity": 11, "acceleration": 12, "excitation force": 13, "frequency": 18}
#: Colours (UFF 15 / 82 colour numbers) by node role, for tools that colour nodes.
ROLE_COLOUR = {NodeRole.BODY: 1, NodeRole.VERTEX: 2, NodeRole.SITE: 8, NodeRole.PATTERN: 11,
               NodeRole.GROUND: 7, NodeRole.POINT: 10}


def text(value: str, width: int) -> str:
    """A UFF text field: ASCII, at most ``width`` characters, never blank ("NONE")."""
    s = value.encode("ascii", "replace").decode("ascii").strip()
    return (s or "NONE")[:width]


def units_dataset() -> dict:
    """Dataset 164: SI units (m, N, degC), so tools scale nothing."""
    return {"type": 164, "units_code": 1, "units_description": "SI: m, N, s",
            "temp_mode": 1, "length": 1.0, "force": 1.0, "temp": 1.0, "temp_offset": 273.15}


def nodes_dataset(nodes: tuple[Node, ...]) -> dict:
    """Dataset 15: node numbers and world coordinates (m), colour by role."""
    xyz = np.array([n.position for n in nodes], dtype=float).reshape(-1, 3)
    if not np.all(np.isfinite(xyz)):
        raise OutputError("UFF dataset 15: a node position is not finite")
    count = len(nodes)
    return {"type": 15, "node_nums": np.array([n.number for n in nodes], dtype=int),
            "def_cs": np.zeros(count, dtype=int), "disp_cs": np.zeros(count, dtype=int),
            "color": np.array([ROLE_COLOUR[n.role] for n in nodes], dtype=int),
            "x": xyz[:, 0], "y": xyz[:, 1], "z": xyz[:, 2]}


def require_finite(values: np.ndarray, what: str, freqs_hz: np.ndarray | None = None) -> None:
    """Refuse non-finite values: pyuff writes NaN as 0 without a word.

    Raises:
      OutputError: naming ``what``, the count and (with ``freqs_hz``) the first frequency.
    """
    bad = ~np.isfinite(np.asarray(values))
    if bad.any():
        where = ""
        if freqs_hz is not None:
            where = f", first at {float(np.asarray(freqs_hz)[np.flatnonzero(bad)[0]]):.6g} Hz"
        raise OutputError(f"{what}: {int(bad.sum())} non-finite value(s){where}; UFF files "
                          "cannot hold NaN or inf (pyuff would write 0), so satsim refuses to "
                          "write them")


def write_sets(path: Path, datasets: list[dict]) -> None:
    """Write datasets with pyuff to ``path`` (replaced)."""
    import pyuff

    path = Path(path)
    if path.exists():
        path.unlink()
    pyuff.UFF(str(path)).write_sets(datasets, mode="overwrite")


@contextlib.contextmanager
def atomic_file(target: Path) -> Iterator[Path]:
    """Yield a scratch path beside ``target``; on success it replaces ``target``, on error it
    is removed (a reader never sees half a file)."""
    target = Path(target).absolute()
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix=f".{target.name}.", dir=target.parent)
    os.close(fd)
    scratch = Path(name)
    umask = os.umask(0)
    os.umask(umask)
    scratch.chmod(0o666 & ~umask)  # mkstemp makes 0600; a written file gets the usual mode
    try:
        yield scratch
    except BaseException:
        scratch.unlink(missing_ok=True)
        raise
    os.replace(scratch, target)
