"""Progress on stderr: one tqdm bar per stage, in whole units, with a remaining time."""

from __future__ import annotations

import math
import sys
from typing import IO

from tqdm import tqdm

#: Counted stages: "<desc>: 42%|####  | 84/200 line [00:03<00:04]"; unknown size: elapsed only.
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} {unit} [{elapsed}<{remaining}]"
OPEN_FORMAT = "{desc} [{elapsed}]"


class _Bar(tqdm):
    """A tqdm bar counting whole multiples of ``resolution``, shown in the stage's unit."""

    def __init__(self, *args, resolution: float = 1.0, **kwargs):
        self._resolution = resolution
        super().__init__(*args, **kwargs)

    @property
    def format_dict(self):
        d = super().format_dict
        d["n_fmt"] = format_amount(d["n"] * self._resolution, self._resolution)
        d["total_fmt"] = ("?" if d["total"] is None
                          else format_amount(d["total"] * self._resolution, self._resolution))
        return d


def format_amount(value: float, resolution: float) -> str:
    """``value`` with as many decimals as ``resolution`` has (1 -> '136', 0.1 -> '6.0')."""
    decimals = max(0, -math.floor(math.log10(resolution) + 1e-9))
    return f"{value:.{decimals}f}"


def whole_units(amount: float, resolution: float) -> int:
    """How many whole ``resolution`` steps ``amount`` holds (round-off below a step is
    forgiven: 5.999999999 s at 0.1 s is 60)."""
    return int(math.floor(amount / resolution + 1e-6))


class StageBars:
    """A Progress (``satsim.progress``) that draws one bar per stage.

    ``prefix`` (e.g. the scenario's name, then the study case) leads every stage's name.
    The bar counts the stage's work in whole units and never past its total; its remaining
    time is tqdm's from this stage's own rate.
    """

    def __init__(self, prefix: str = "", *, disable: bool = False, file: IO[str] | None = None):
        self.prefix = prefix
        self._disable = disable
        self._file = file or sys.stderr
        self._bar: _Bar | None = None
        self._done = 0.0
        self._total: float | None = None
        self._resolution = 1.0

    def stage(self, name: str, total: float | None = None, unit: str = "", *,
              resolution: float = 1.0) -> None:
        self.close()
        self._done, self._total, self._resolution = 0.0, total, resolution
        desc = f"{self.prefix}: {name}" if self.prefix else name
        units = None if total is None else max(1, whole_units(total, resolution))
        self._bar = _Bar(total=units, desc=desc, unit=unit, resolution=resolution,
                         bar_format=BAR_FORMAT if units is not None else OPEN_FORMAT,
                         disable=self._disable, file=self._file, leave=True)

    def advance(self, amount: float) -> None:
        if self._bar is None or self._total is None:
            return
        self._done += amount
        target = min(self._bar.total, whole_units(self._done, self._resolution))
        if target > self._bar.n:
            self._bar.update(target - self._bar.n)

    def close(self) -> None:
        """End the current stage (its bar full if its work is done)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None

    def __enter__(self) -> StageBars:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
