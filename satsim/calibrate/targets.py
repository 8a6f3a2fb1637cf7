"""What a calibration fits: the measured channels matched to the scenario's outputs as
``satsim compare`` matches them (a CSV's ``<output>_mag`` / ``_db`` columns by output name; a
UFF's datasets 58 by response and reference node and direction), on the measured lines in
the band; and each matched channel's model curve from a case's result."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from satsim.analysis.nodes import channels
from satsim.errors import DataFileError
from satsim.outputs.compare.curves import Curve, measured_curves
from satsim.pipeline.frf import report_response
from satsim.simulation.plant import Plant

#: Fewest measured lines a matched channel needs in the band.
MIN_LINES = 3


@dataclass(frozen=True)
class Target:
    """One matched channel.

    Attributes:
      label: the measured channel's name (output, or output / input for UFF).
      freqs_hz: (n,) the measured lines in the band (the model is evaluated there).
      h: (n,) the measured FRF (complex, or magnitudes where the file has no phase).
      has_phase: whether ``h`` has phase.
      report: the scenario's report (frf.csv output) it is, for a CSV; else None.
      component: (input, output index, sign) of the per-component FRF it is, for a UFF.
    """

    label: str
    freqs_hz: np.ndarray
    h: np.ndarray
    has_phase: bool
    report: str | None = None
    component: tuple[str, int, int] | None = None

    def model_curve(self, model: LinearFrf, index: np.ndarray) -> np.ndarray:
        """The model's FRF of this channel at its lines (``index``: where they sit in the
        evaluated frequencies); magnitudes where the measurement has none."""
        if self.report is not None:
            h = model.report(self.report)[index]
        else:
            inp, k, sign = self.component
            h = sign * model.h[index, k, model.plant.input_index(inp)]
        return h if self.has_phase else np.abs(h)


@dataclass(frozen=True)
class LinearFrf:
    """The linearised FRF of every output per unit of every input at the evaluated lines
    (``h``: n_freqs x n_outputs x n_inputs) and the plant it belongs to; ``basis``: the
    Krylov basis it was projected on (None: solved directly), for nearby evaluations."""

    plant: Plant
    h: np.ndarray
    basis: np.ndarray | None = None

    def report(self, name: str) -> np.ndarray:
        """A report's FRF (frf.csv's column: resultant magnitude, phase of its first
        component), as ``pipeline.frf.run_case`` makes it."""
        rep = next(r for r in self.plant.source.report_list() if r.name == name)
        cols = [self.plant.output_index(c) for c in rep.components]
        return report_response(self.h[:, cols, self.plant.input_index(rep.input)])


def _uff_keys(plant: Plant) -> dict[tuple, tuple[str, int, int]]:
    """UFF key of every (input, output) pair -> (input, output index, sign to the positive
    directions ``compare``'s curves are turned to)."""
    ch = channels(plant)
    out = {}
    for k, name in enumerate(plant.output_names):
        rsp = ch.outputs[name]
        for inp in plant.input_names:
            ref = ch.inputs[inp]
            sign = (-1 if rsp.direction < 0 else 1) * (-1 if ref.direction < 0 else 1)
            out[("uff", rsp.node, abs(rsp.direction), ref.node, abs(ref.direction))] = \
                (inp, k, sign)
    return out


def _in_band(curve: Curve, band: tuple[float, float] | None) -> Curve:
    if band is None:
        return curve
    sel = (curve.freqs_hz >= band[0] - 1e-9) & (curve.freqs_hz <= band[1] + 1e-9)
    return Curve(curve.key, curve.label, curve.freqs_hz[sel], curve.h[sel], curve.has_phase)


def match(measured: Path, plant: Plant, reports: list[str],
          band: tuple[float, float] | None) -> tuple[str, list[Target], list[str]]:
    """(format, the matched channels, the measured channels left unmatched).

    Raises:
      DataFileError: unreadable file, no channel matching an output, or a band (``--band``)
        that holds fewer than MIN_LINES measured lines of every matched channel.
    """
    fmt, curves = measured_curves(measured)
    keys = _uff_keys(plant) if fmt == "uff" else {("csv", r): r for r in reports}
    matched = [c for c in curves if c.key in keys]
    if not matched:
        how = ("response/reference node and direction (as in a run's frf_channels.csv)"
               if fmt == "uff" else "column name (<output>_mag or <output>_db)")
        raise DataFileError(
            f"MEASURED {measured}: none of its {len(curves)} FRF(s) matches an output of the "
            f"scenario by {how}; measured: {', '.join(c.label for c in curves[:6])}"
            f"{', ...' if len(curves) > 6 else ''}; scenario: {', '.join(reports[:8])}"
            f"{', ...' if len(reports) > 8 else ''}")
    targets = []
    for c in matched:
        inside = _in_band(c, band)
        if len(inside.freqs_hz) < MIN_LINES:
            continue
        ok = np.abs(inside.h) > 0
        spec = keys[c.key]
        targets.append(Target(
            label=c.label, freqs_hz=inside.freqs_hz[ok], h=inside.h[ok],
            has_phase=c.has_phase, report=spec if fmt == "csv" else None,
            component=spec if fmt == "uff" else None))
    if not targets:
        lo = min(float(c.freqs_hz.min()) for c in matched)
        hi = max(float(c.freqs_hz.max()) for c in matched)
        raise DataFileError(f"--band {band[0]:g}:{band[1]:g}: holds fewer than {MIN_LINES} "
                            f"measured lines of every matched channel; the measurement covers "
                            f"{lo:.6g}-{hi:.6g} Hz")
    unmatched = [c.label for c in curves if c.key not in keys]
    return fmt, targets, unmatched


def lines(targets: list[Target]) -> np.ndarray:
    """Every target's lines, sorted and unique: where the model is evaluated (Hz)."""
    return np.unique(np.concatenate([t.freqs_hz for t in targets]))
