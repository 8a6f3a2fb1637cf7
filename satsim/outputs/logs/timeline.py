"""The run's time line: dwell traces laid end to end (``Segment``, ``layout``), log times.

The dwells, which each restart at t = 0 in simulation, are laid end to end in the order
case, input, frequency; a run-up is one trace on its own time line (its simulation time).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from satsim.outputs.logs.model import ModelInfo

#: Nanoseconds per second (log times are integer ns).
NS = 1_000_000_000


@dataclass(frozen=True)
class Segment:
    """One dwell trace on the run's time line: timeline t = offset_s + (t_dwell - t0_s).

    ``input_index`` is -1 for a trace without a drive input (a run-up)."""

    case: int
    input_index: int
    trace: Any  # satsim.simulation.records.Trace
    offset_s: float
    t0_s: float

    def timeline(self, t: np.ndarray) -> np.ndarray:
        return self.offset_s + (np.asarray(t, dtype=float) - self.t0_s)

    @property
    def end_s(self) -> float:
        return float(self.timeline(self.trace.state_time_s[-1]))


def layout(results, infos: list[ModelInfo]) -> list[Segment]:
    """Dwells end to end: each starts one frame interval after the previous one's last state."""
    out = []
    offset = 0.0
    for c, (res, info) in enumerate(zip(results, infos)):
        for tr in res.traces:
            t = np.asarray(tr.time_s, dtype=float)
            if not len(t):
                continue
            h = float(tr.state_time_s[0] - t[0])
            step = float(t[1] - t[0]) if len(t) > 1 else h
            index = (info.input_names.index(tr.input_name)
                     if tr.input_name in info.input_names else -1)
            seg = Segment(case=c, input_index=index, trace=tr, offset_s=offset,
                          t0_s=float(t[0]))
            out.append(seg)
            offset = seg.end_s + step
    return out


def log_ns(t_s: np.ndarray) -> np.ndarray:
    """Time line seconds -> integer log times (ns)."""
    return np.round(np.asarray(t_s) * NS).astype(np.int64)


def frame_freqs(trace) -> np.ndarray:
    """(n,) frequency of each frame (Hz): a dwell's drive frequency, or a run-up's per frame."""
    return np.broadcast_to(np.asarray(trace.freq_hz, dtype=float), np.shape(trace.time_s))


def freq_meta(trace):
    """A trace's frequency for the timeline metadata: a number, or [first, last] per frame."""
    f = np.asarray(trace.freq_hz, dtype=float)
    return float(f) if f.ndim == 0 else [float(f[0]), float(f[-1])]
