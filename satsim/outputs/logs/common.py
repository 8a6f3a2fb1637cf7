"""What the log modules share: file names, the magnification rule, the MCAP channel registry,
the extension interface through which a caller adds channels and views (a run-up:
``logs.runup``), the import of the optional writer packages and Rerun entity paths."""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

import numpy as np

from satsim.errors import SatsimError

if TYPE_CHECKING:
    from satsim.outputs.logs.model import ModelInfo
    from satsim.outputs.logs.timeline import Segment

MCAP_FILE = "log.mcap"
RRD_FILE = "recording.rrd"
#: The distributions the writers import (their versions go into both files).
LOG_PACKAGES = ("mcap", "rerun-sdk")

#: Automatic magnification: the largest displacement is drawn as this fraction of the model
#: size (MuJoCo's ``model.stat.extent``), big enough to see, small enough to stay linear.
AUTO_MAGNIFY_FRACTION = 0.05


class Channels:
    """Registers (topic, schema) pairs once; counts messages per topic."""

    def __init__(self, writer):
        self.writer = writer
        self.ids: dict[tuple[str, bytes], int] = {}
        self.schemas: dict[bytes, int] = {}
        self.counts: dict[str, int] = {}

    def channel(self, topic: str, title: str, schema: bytes, metadata: dict[str, str]) -> int:
        key = (topic, schema + json.dumps(metadata, sort_keys=True).encode())
        if key not in self.ids:
            if schema not in self.schemas:
                self.schemas[schema] = self.writer.register_schema(title, "jsonschema", schema)
            self.ids[key] = self.writer.register_channel(topic, "json", self.schemas[schema],
                                                         metadata)
            self.counts.setdefault(topic, 0)
        return self.ids[key]

    def add(self, channel: int, topic: str, ns: np.ndarray, messages: list[str]) -> None:
        """Messages (JSON text) stamped with log times ns (n,)."""
        count = self.counts[topic]
        add = self.writer.add_message
        for seq, (t, text) in enumerate(zip(ns.tolist(), messages), start=count):
            add(channel, t, text.encode(), t, seq)
        self.counts[topic] = count + len(messages)


class LogExtension:
    """What a caller adds to ``write_logs`` (a run-up: satsim.outputs.logs.runup); these
    defaults add nothing.

    Attributes:
      absolute_outputs: the outputs' units are absolute (N, m/s^2), not per newton of drive.
      frequency_label: name of the ``series/drive_frequency_hz`` series.
      timeline_text: what the ``time`` timeline is (Rerun's run info).
    """

    absolute_outputs = False
    frequency_label = "drive frequency (Hz)"
    timeline_text = ("Time line `time`: the dwells laid end to end (each dwell restarts at "
                     "t = 0 in simulation); `series/drive_frequency_hz` says which dwell is on "
                     "screen. FRF curves are on the `frequency_mHz` timeline (millihertz).")

    def metadata(self) -> dict[str, dict[str, str]]:
        """More MCAP metadata records, name -> {key: text}."""
        return {}

    def mcap(self, ch: Channels, infos: list[ModelInfo], segments: list[Segment]) -> None:
        """Add MCAP channels and messages (``ch.channel``, ``ch.add``)."""

    def rerun(self, rr, rec, infos: list[ModelInfo], segments: list[Segment]) -> None:
        """Log more Rerun entities into the recording stream ``rec``."""

    def views(self, rrb) -> list:
        """More tabs for the default Rerun layout."""
        return []


def require(module: str, key: str, package: str):
    """Import ``module`` (a writer's package, for ``outputs.log.<key>``), or say which
    distribution to install."""
    try:
        return __import__(module, fromlist=["_"])
    except ImportError as err:
        raise SatsimError(f"outputs.log.{key}: true needs the Python package {package!r} "
                          f"({err}); install it or set outputs.log.{key}: false") from err


def entity_path(*parts: str) -> str:
    """A Rerun entity path: ``parts[0]`` as is, the other parts escaped (names may hold
    slashes, spaces, ...)."""
    import rerun as rr

    return "/".join([parts[0], *(rr.escape_entity_path_part(p) for p in parts[1:])])
