"""``write_logs``: describe each case's model, lay the traces on one time line, write
``log.mcap`` (``mcap_writer``) and/or ``recording.rrd`` (``rerun_writer``)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from satsim.analysis.frf import SweepFrf
from satsim.modelgen import GeneratedModel
from satsim.outputs.logs.common import AUTO_MAGNIFY_FRACTION, MCAP_FILE, RRD_FILE, LogExtension
from satsim.outputs.logs.kinematics import max_displacement, poses
from satsim.outputs.logs.mcap_writer import write_mcap
from satsim.outputs.logs.model import model_info
from satsim.outputs.logs.rerun_writer import write_rrd
from satsim.outputs.logs.timeline import layout
from satsim.pipeline.frf import CaseResult
from satsim.simulation.plant import Plant


@dataclass(frozen=True)
class LoggedCase:
    """What the logs read of one case: its model (and its compiled plant, when at hand: not
    compiled again), its traces, its FRF (None: no FRF curves) and its study value."""

    generated: GeneratedModel
    traces: tuple
    frf: SweepFrf | None = None
    study_value: Any = None
    plant: Plant | None = None

    @classmethod
    def of(cls, case: CaseResult) -> LoggedCase:
        return cls(case.generated, case.traces, case.frf, case.study_value, case.plant)


@dataclass(frozen=True)
class LogSummary:
    """What write_logs wrote: files, frames, messages per MCAP topic, the magnification."""

    files: tuple[Path, ...]
    frames: int
    messages: dict[str, int] = field(default_factory=dict)
    magnify: float = 1.0
    magnify_auto: bool = True


def write_logs(folder: Path, *, scenario_text: str, scenario,
               results: Sequence[LoggedCase | CaseResult],
               extension: LogExtension | None = None) -> LogSummary:
    """Write ``log.mcap`` and/or ``recording.rrd`` into ``folder``.

    Args:
      folder: the run folder (being written).
      scenario_text: the scenario YAML as run (stored in both files).
      scenario: the validated Scenario; ``scenario.outputs.log`` says what to write.
      results: one LoggedCase (or FRF CaseResult) per study case, with its traces.
      extension: more channels and views (see LogExtension), e.g. a run-up's.
    """
    folder = Path(folder)
    if not results:
        raise ValueError("write_logs: results is empty; give one LoggedCase per study case")
    results = [r if isinstance(r, LoggedCase) else LoggedCase.of(r) for r in results]
    log = scenario.outputs.log
    ext = extension or LogExtension()
    infos = [model_info(r.generated, absolute_outputs=ext.absolute_outputs,
                        plant=r.plant) for r in results]
    segments = layout(results, infos)
    true = [poses(infos[s.case], np.asarray(s.trace.qpos)) for s in segments]
    files: list[Path] = []
    messages: dict[str, int] = {}
    if log.mcap:
        path = folder / MCAP_FILE
        messages = write_mcap(path, scenario_text=scenario_text, scenario=scenario,
                               results=results, infos=infos, segments=segments, true=true,
                               ext=ext)
        files.append(path)
    magnify, auto = 1.0, log.magnify is None
    if log.rerun:
        if auto:
            disp = max((max_displacement(infos[s.case], np.asarray(s.trace.qpos), p)
                        for s, p in zip(segments, true)), default=0.0)
            size = max(i.extent for i in infos)
            magnify = AUTO_MAGNIFY_FRACTION * size / disp if disp > 0 else 1.0
        else:
            magnify = float(log.magnify)
        path = folder / RRD_FILE
        write_rrd(path, scenario_text=scenario_text, scenario=scenario, results=results,
                   infos=infos, segments=segments, true=true, magnify=magnify, auto=auto,
                   ext=ext)
        files.append(path)
    frames = sum(len(s.trace.time_s) for s in segments)
    return LogSummary(tuple(files), frames, messages, magnify, auto)
