"""Progress reporting interface: named stages of known size, advanced as the work is done.

The physics stages report through it; what shows the progress (``satsim.outputs.progress``:
a bar per stage on stderr) is chosen by the caller, so the pipeline needs no terminal.
"""

from __future__ import annotations

from typing import Protocol


class Progress(Protocol):
    """Receiver of progress reports."""

    def stage(self, name: str, total: float | None = None, unit: str = "", *,
              resolution: float = 1.0) -> None:
        """A stage begins: ``total`` ``unit`` of work (None: unknown, e.g. a linearisation),
        shown in whole multiples of ``resolution`` (1 for counts, 0.1 for seconds)."""

    def advance(self, amount: float) -> None:
        """``amount`` more units of the current stage are done."""


class Silent:
    """A Progress that shows nothing."""

    def stage(self, name: str, total: float | None = None, unit: str = "", *,
              resolution: float = 1.0) -> None:
        pass

    def advance(self, amount: float) -> None:
        pass


SILENT = Silent()
