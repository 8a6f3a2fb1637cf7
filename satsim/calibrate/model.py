"""One evaluation of a calibration: parameter values -> the scenario's linearised FRF at the
measured lines -> the residuals of the chosen objective (a pure function; pickled to the
worker processes with everything it needs)."""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from satsim.analysis.correlation import MAX_PEAK_RATIO, PEAK_COUNT, frac, refined_peaks
from satsim.calibrate.params import Param, with_values
from satsim.calibrate.targets import LinearFrf, Target
from satsim.modelgen import generate
from satsim.scenario.load import set_path, validate
from satsim.simulation.linear import linearize, outputs_of, projected_states
from satsim.simulation.plant import compile_plant
from satsim.simulation.threads import one_thread


class Objective(str, enum.Enum):
    """What a calibration minimises (the sum of squares of its residuals)."""

    LOG_MAGNITUDE = "logmag"  # 20 log10|H_model| - 20 log10|H_measured| at every line (dB)
    COMPLEX = "complex"  # (H_model - H_measured) / |H_measured|, real and imaginary parts
    FRAC = "frac"  # 1 - FRAC of every channel
    PEAK_FREQUENCY = "peak"  # log frequency ratio of each measured peak to the nearest model peak


#: What each objective's residual is, for summary.json.
OBJECTIVE_TEXT = {
    Objective.LOG_MAGNITUDE: "20 log10|H_model| - 20 log10|H_measured| at every measured line "
                             "of every matched channel (dB)",
    Objective.COMPLEX: "(H_model - H_measured) / |H_measured|, real and imaginary parts, at "
                       "every measured line (needs the measured phase)",
    Objective.FRAC: "1 - FRAC per matched channel (complex where the measurement has phase)",
    Objective.PEAK_FREQUENCY: f"ln(f_model / f_measured) of each of the {PEAK_COUNT} largest "
                              f"measured peaks of every channel against the nearest model peak "
                              f"(ln {MAX_PEAK_RATIO:g} where none lies within a factor "
                              f"{MAX_PEAK_RATIO:g})",
}


#: Evaluations kept per process (``Problem.case``).
RECENT_CASES = 4
_RECENT: dict[tuple[int, bytes], LinearFrf] = {}


@dataclass(frozen=True)
class Problem:
    """Everything one evaluation needs (plain data).

    Attributes:
      raw: the scenario mapping, its method the frequency domain at ``freqs_hz``.
      params: the fitted parameters.
      targets: the matched measured channels.
      freqs_hz: every target's lines (``targets.lines``).
      objective: what the residuals are.
    """

    raw: dict
    params: tuple[Param, ...]
    targets: tuple[Target, ...]
    freqs_hz: np.ndarray
    objective: Objective

    @classmethod
    def of(cls, raw: dict, params: list[Param], targets: list[Target], freqs_hz: np.ndarray,
           objective: Objective) -> Problem:
        raw = set_path(raw, "analysis.method", "frequency_domain")
        raw = set_path(raw, "analysis.frequencies_hz", [float(f) for f in freqs_hz])
        raw = {k: v for k, v in raw.items() if k != "study"}
        return cls(raw, tuple(params), tuple(targets), np.asarray(freqs_hz), objective)

    def case(self, values: np.ndarray, basis: np.ndarray | None = None) -> LinearFrf:
        """The linearised FRF at ``values`` (generated, compiled and linearised as
        ``satsim run`` does; one thread: the evaluations run side by side), projected from
        ``basis`` where given (a nearby evaluation's: the finite differences about it). The
        last few are kept: the refinement asks again for the basis of its point."""
        key = (id(self), np.asarray(values, float).tobytes())
        if key not in _RECENT:
            with one_thread():
                scenario = validate(with_values(self.raw, list(self.params), values))
                plant = compile_plant(generate(scenario))
                lin = linearize(plant, dense=False)
                if basis is not None and basis.shape[0] != lin.nv:
                    basis = None  # a parameter that changes the mesh: start afresh
                states, used = projected_states(lin, self.freqs_hz, basis=basis)
                _RECENT[key] = LinearFrf(plant, outputs_of(lin, states, self.freqs_hz), used)
            while len(_RECENT) > RECENT_CASES:
                _RECENT.pop(next(iter(_RECENT)))
        return _RECENT[key]

    def curves(self, case: LinearFrf) -> list[np.ndarray]:
        """Each target's model curve at its lines."""
        return [t.model_curve(case, np.searchsorted(self.freqs_hz, t.freqs_hz))
                for t in self.targets]

    def residuals(self, values: np.ndarray, basis: np.ndarray | None = None) -> np.ndarray:
        """The objective's residual vector at ``values`` (``basis``: as ``case``)."""
        return residuals(self.objective, self.targets, self.curves(self.case(values, basis)))


def residuals(objective: Objective, targets: tuple[Target, ...] | list[Target],
              curves: list[np.ndarray]) -> np.ndarray:
    """The residual vector of ``objective`` for the model ``curves`` (one per target)."""
    out = []
    for t, h in zip(targets, curves):
        if objective is Objective.LOG_MAGNITUDE:
            out.append(20 * np.log10(np.maximum(np.abs(h), 1e-300) / np.abs(t.h)))
        elif objective is Objective.COMPLEX:
            d = (h - t.h) / np.abs(t.h)
            out += [d.real, d.imag]
        elif objective is Objective.FRAC:
            out.append(np.array([1.0 - frac(h, t.h)]))
        else:
            out.append(peak_residuals(t.freqs_hz, h, t.h))
    return np.concatenate(out)


def peak_residuals(f_hz: np.ndarray, h_model: np.ndarray, h_measured: np.ndarray
                   ) -> np.ndarray:
    """ln(f_model / f_measured) for each of the PEAK_COUNT largest measured peaks (the
    nearest model peak; ln MAX_PEAK_RATIO where none is within that ratio): one residual per
    measured peak, so the vector keeps its length while the model's peaks move."""
    model = [p.frequency_hz for p in refined_peaks(f_hz, h_model)]
    out = []
    for q in refined_peaks(f_hz, h_measured)[:PEAK_COUNT]:
        r = min((np.log(f / q.frequency_hz) for f in model), key=abs, default=np.inf)
        out.append(r if abs(r) <= np.log(MAX_PEAK_RATIO) else np.log(MAX_PEAK_RATIO))
    return np.array(out)
