"""Time-domain logs of a run: log.mcap and recording.rrd (placeholder until issue 7 lands)."""

from __future__ import annotations

from pathlib import Path


def write_logs(folder: Path, *, scenario_text: str, scenario, results) -> None:
    """Write log.mcap and recording.rrd into ``folder`` (not yet implemented: writes nothing)."""
    return None
