"""Study file schema: parameters to vary, outputs to collect, objective and constraints (strict)."""

from __future__ import annotations

import enum
from typing import Annotated, Any

import numpy as np
from pydantic import Field, field_validator, model_validator

from satsim.scenario.schema import NonNegativeFloat, PositiveFloat, Spacing, Strict

Identifier = Annotated[str, Field(strict=True, pattern=r"^[A-Za-z_][A-Za-z0-9_]*$")]
Number = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Count = Annotated[int, Field(strict=True, ge=1, le=1_000_000)]

#: Table columns that are not parameters or outputs.
RESERVED_COLUMNS = ("case", "error")


class SamplingKind(enum.StrEnum):
    """How cases are made from the parameters."""

    GRID = "grid"  # the full grid
    RANDOM = "random"  # seeded random samples


class CombineHow(enum.StrEnum):
    """How a combine output reduces earlier outputs."""

    MEAN = "mean"
    MAX = "max"
    MIN = "min"
    SUM = "sum"


class MapCombination(enum.StrEnum):
    """How a speed_map output combines the wheels and orders at each speed (the columns of
    ``satsim.analysis.speed_map.SpeedMapTable``)."""

    WORST = "worst"  # sum of every wheel's and order's amplitude (no phases give more)
    RSS = "rss"  # root sum of squares (independent random phases)
    WORST_ANY_PHASE = "worst_any_phase"  # worst, each wheel's static/dynamic phase at its worst
    RSS_PHASE_MIN = "rss_phase_min"  # rss, least over a common change of that phase
    RSS_PHASE_MAX = "rss_phase_max"  # rss, largest over it


class OverSpeed(enum.StrEnum):
    """How a speed_map output reduces its combination over the map's speeds."""

    MAX = "max"  # the largest value at any speed
    MEAN = "mean"  # mean over speed (trapezoid in rpm, satsim.analysis.runup.mean_over_speed)


class Sense(enum.StrEnum):
    """Whether the optimiser minimises or maximises its objective."""

    MINIMIZE = "minimize"
    MAXIMIZE = "maximize"


class OptimizerMethod(enum.StrEnum):
    """The optimiser (scipy)."""

    DIFFERENTIAL_EVOLUTION = "differential_evolution"


class Range(Strict):
    """An interval of parameter values: a grid of ``count`` values (both ends included), the
    bounds of random samples (uniform, or log-uniform for ``spacing: log``), or the bounds the
    optimiser searches (over log10 of the value for ``spacing: log``)."""

    start: Number
    stop: Number
    count: Count | None = None  # needed by sampling.kind: grid
    spacing: Spacing = Spacing.LINEAR

    @model_validator(mode="after")
    def _non_empty(self) -> Range:
        if not self.stop > self.start:
            raise ValueError(f"@stop: empty range: stop ({self.stop:g}) must be > start "
                             f"({self.start:g})")
        if self.spacing == Spacing.LOG and self.start <= 0:
            raise ValueError(f"@start: {self.start:g} is out of range; spacing: log needs "
                             "start > 0")
        return self

    def grid(self) -> list[float]:
        """The ``count`` grid values, as Python floats."""
        n = self.count or 1
        if self.spacing == Spacing.LOG:
            return [float(v) for v in np.geomspace(self.start, self.stop, n)]
        return [float(v) for v in np.linspace(self.start, self.stop, n)]

    def to_unit(self, value: float) -> float:
        """Value -> position in [0, 1] (in log10 for spacing: log)."""
        if self.spacing == Spacing.LOG:
            lo, hi, v = np.log10(self.start), np.log10(self.stop), np.log10(value)
        else:
            lo, hi, v = self.start, self.stop, value
        return float((v - lo) / (hi - lo))

    def from_unit(self, u: float) -> float:
        """Position in [0, 1] -> value (inverse of to_unit; u is clipped to [0, 1])."""
        u = float(np.clip(u, 0.0, 1.0))
        if self.spacing == Spacing.LOG:
            lo, hi = np.log10(self.start), np.log10(self.stop)
            return float(10 ** (lo + u * (hi - lo)))
        return float(self.start + u * (self.stop - self.start))


class Parameter(Strict):
    """One parameter: a scenario key path (or one per scenario) and its values or range."""

    name: Identifier  # column name in the results table
    path: Any  # "model.chain.0.stiffness" (every scenario) or {scenario: key path}
    label: str | None = None  # axis label, e.g. "K_b (N/m)"
    values: Annotated[list[Any], Field(min_length=1)] | None = None
    range: Range | None = None

    @field_validator("path")
    @classmethod
    def _path_type(cls, v: Any) -> Any:
        ok = (isinstance(v, str) and v.strip()) or (
            isinstance(v, dict) and v and all(isinstance(k, str) and isinstance(p, str)
                                              and p.strip() for k, p in v.items()))
        if not ok:
            raise ValueError(f"expected a key path (e.g. model.chain.0.stiffness) or a "
                             f"mapping {{scenario: key path}}, got {type(v).__name__} {v!r}")
        return v

    @model_validator(mode="after")
    def _values_or_range(self) -> Parameter:
        if self.values is None and self.range is None:
            raise ValueError("@range: required field is missing (give range or values)")
        if self.values is not None and self.range is not None:
            raise ValueError("@values: give either values or range, not both")
        return self

    @property
    def display(self) -> str:
        return self.label or self.name

    def paths(self, scenarios: list[str]) -> dict[str, str]:
        """{scenario: key path} this parameter sets."""
        if isinstance(self.path, str):
            return {s: self.path for s in scenarios}
        return dict(self.path)


class Sampling(Strict):
    """How cases are made from the parameters: the full grid, or seeded random samples."""

    kind: SamplingKind = SamplingKind.GRID
    samples: Count | None = None  # random: number of cases
    seed: Annotated[int, Field(strict=True, ge=0)] = 0

    @model_validator(mode="after")
    def _samples(self) -> Sampling:
        if self.kind == SamplingKind.RANDOM and self.samples is None:
            raise ValueError("@samples: required field is missing (sampling.kind: random)")
        if self.kind == SamplingKind.GRID and self.samples is not None:
            raise ValueError("@samples: only used with kind: random")
        return self


class OutputKind(str, enum.Enum):
    """What an output measures."""

    BAND_MEAN_DB = "band_mean_db"  # frequency-weighted mean of 20 log10|H| over band_hz (dB)
    BAND_MEAN = "band_mean"  # frequency-weighted mean of |H| over band_hz (H's unit)
    PEAK_DB = "peak_db"  # highest 20 log10|H| on the grid (in band_hz, default all)
    PEAK_HZ = "peak_hz"  # frequency of that highest value
    MODE_HZ = "mode_hz"  # natural frequency: mode number (1 = lowest) or the stage's mode
    SUPPORT_HZ = "support_hz"  # sqrt(k_stage / mass carried by the stage) / 2 pi (lumped)
    SPEED_MAP = "speed_map"  # a speed-map quantity's combination, max or mean over speed
    VALUE = "value"  # one of the scalars the scenario's method reports (``output``: its name)
    COMBINE = "combine"  # mean / max / min / sum of earlier outputs


#: The kind of case each output kind is measured on (``satsim.methods``'s
#: ``AnalysisMethod.study_outputs``): "frf" an FRF case (its FRF or modes), "speed_map" a
#: speed map, "value" a method's own scalars. Kinds not listed need no case, or any.
KIND_FAMILY = {OutputKind.BAND_MEAN_DB: "frf", OutputKind.BAND_MEAN: "frf",
               OutputKind.PEAK_DB: "frf", OutputKind.PEAK_HZ: "frf", OutputKind.MODE_HZ: "frf",
               OutputKind.SPEED_MAP: "speed_map", OutputKind.VALUE: "value"}

#: Fields each output kind takes besides name and kind (the first group is required).
_KIND_FIELDS: dict[OutputKind, tuple[tuple[str, ...], tuple[str, ...]]] = {
    OutputKind.BAND_MEAN_DB: (("output", "band_hz"), ("scenario",)),
    OutputKind.BAND_MEAN: (("output", "band_hz"), ("scenario",)),
    OutputKind.PEAK_DB: (("output",), ("scenario", "band_hz")),
    OutputKind.PEAK_HZ: (("output",), ("scenario", "band_hz")),
    OutputKind.MODE_HZ: ((), ("scenario", "mode", "stage")),
    OutputKind.SUPPORT_HZ: (("stage",), ("scenario",)),
    OutputKind.SPEED_MAP: (("output",), ("scenario", "combination", "over_speed")),
    OutputKind.VALUE: (("output",), ("scenario",)),
    OutputKind.COMBINE: (("of",), ("how",)),
}


class OutputDef(Strict):
    """One scalar collected per case (a column of the results table)."""

    name: Identifier
    kind: OutputKind
    scenario: Identifier | None = None  # which scenario (default: the only one)
    output: str | None = None  # FRF output (transmissibility), speed-map quantity (accel_top)
    # or a method's scalar (kind: value)
    band_hz: Annotated[list[PositiveFloat], Field(min_length=2, max_length=2)] | None = None
    mode: Annotated[int, Field(strict=True, ge=1)] | None = None
    stage: str | None = None  # lumped chain stage name, e.g. boundary
    of: Annotated[list[Identifier], Field(min_length=1)] | None = None
    how: CombineHow | None = None
    combination: MapCombination | None = None  # speed_map: default worst
    over_speed: OverSpeed | None = None  # speed_map: default max

    @model_validator(mode="before")
    @classmethod
    def _speed_map_defaults(cls, data: Any) -> Any:
        """kind: speed_map without combination or over_speed: worst, max over speed."""
        if isinstance(data, dict) and data.get("kind") == OutputKind.SPEED_MAP.value:
            defaults = {"combination": MapCombination.WORST.value,
                        "over_speed": OverSpeed.MAX.value}
            return {**data, **{k: v for k, v in defaults.items() if data.get(k) is None}}
        return data

    @model_validator(mode="after")
    def _fields_for_kind(self) -> OutputDef:
        required, optional = _KIND_FIELDS[self.kind]
        for f in required:
            if getattr(self, f) is None:
                raise ValueError(f"@{f}: required field is missing (kind: {self.kind.value})")
        allowed = ("name", "kind", *required, *optional)
        for f in type(self).model_fields:
            if f not in allowed and getattr(self, f) is not None:
                raise ValueError(f"@{f}: not used by kind: {self.kind.value}; keys for this "
                                 f"kind: {', '.join(allowed)}")
        if self.kind is OutputKind.MODE_HZ and (self.mode is None) == (self.stage is None):
            raise ValueError("@mode: give mode (1 = lowest) or stage, not both")
        if self.band_hz is not None and not self.band_hz[1] > self.band_hz[0]:
            raise ValueError(f"@band_hz: empty band {self.band_hz}: the upper end must be above "
                             "the lower")
        return self

    @property
    def needs_case(self) -> bool:
        """Whether the value needs the scenario's run (FRF, modes or speed map)."""
        return self.kind not in (OutputKind.SUPPORT_HZ, OutputKind.COMBINE)


class Objective(Strict):
    """What the optimiser minimises (or maximises): one of the outputs."""

    output: Identifier
    sense: Sense = Sense.MINIMIZE


class Constraint(Strict):
    """Bounds on an output: ``min <= value <= max`` (either may be absent)."""

    output: Identifier
    min: Number | None = None
    max: Number | None = None

    @model_validator(mode="after")
    def _bounds(self) -> Constraint:
        if self.min is None and self.max is None:
            raise ValueError("@min: required field is missing (give min, max or both)")
        if self.min is not None and self.max is not None and not self.max > self.min:
            raise ValueError(f"@max: max ({self.max:g}) must be > min ({self.min:g})")
        return self

    def violation(self, value: float) -> float:
        """Relative violation (0 when met): distance past the bound over max(|bound|, 1)."""
        if not np.isfinite(value):
            return np.inf
        v = 0.0
        if self.min is not None and value < self.min:
            v += (self.min - value) / max(abs(self.min), 1.0)
        if self.max is not None and value > self.max:
            v += (value - self.max) / max(abs(self.max), 1.0)
        return float(v)


class Optimizer(Strict):
    """scipy differential evolution over the parameter ranges (each mapped onto [0, 1], in
    log10 for log ranges), constraints as penalties; then a COBYLA polish on the true
    constraints from the best point."""

    method: OptimizerMethod = OptimizerMethod.DIFFERENTIAL_EVOLUTION
    seed: Annotated[int, Field(strict=True, ge=0)] = 0
    popsize: Annotated[int, Field(strict=True, ge=2, le=1000)] = 15  # x number of parameters
    maxiter: Annotated[int, Field(strict=True, ge=1, le=100_000)] = 100
    tol: NonNegativeFloat = 1e-3  # relative spread of the population's values at convergence
    atol: NonNegativeFloat = 0.0
    penalty: PositiveFloat = 1000.0  # added per unit of relative constraint violation
    polish: bool = True
    polish_maxiter: Annotated[int, Field(strict=True, ge=1, le=100_000)] = 200
    polish_step: Annotated[float, Field(strict=True, gt=0, le=0.5)] = 0.02  # in [0, 1] units


class Reference(Strict):
    """Parameter values to evaluate beside the optimum (e.g. the paper's hand-picked ones)."""

    label: str = "reference"
    values: Annotated[dict[Identifier, Number], Field(min_length=1)]


class Verify(Strict):
    """A further scenario (e.g. the plate model) run at the optimum and at the reference."""

    name: Identifier
    scenario: Annotated[str, Field(strict=True, min_length=1)]  # file, relative to the study
    set: dict[str, Any] = Field(default_factory=dict)
    paths: Annotated[dict[Identifier, str], Field(min_length=1)]  # parameter -> key path
    outputs: Annotated[list[OutputDef], Field(min_length=1)]


class Backend(str, enum.Enum):
    """Where cases run."""

    LOCAL = "local"  # concurrent.futures process pool on this machine
    DASK = "dask"  # a Dask distributed cluster (address), or a LocalCluster


class Execution(Strict):
    """Backend and workers. Results do not depend on them."""

    backend: Backend = Backend.LOCAL
    address: Annotated[str, Field(strict=True, pattern=r"^(tcp|tls|ucx|inproc)://\S+$")] | None = None
    workers: Annotated[int, Field(strict=True, ge=1, le=4096)] | None = None  # default: cores
    chunk_size: Annotated[int, Field(strict=True, ge=1, le=100_000)] | None = None

    @model_validator(mode="after")
    def _address_needs_dask(self) -> Execution:
        if self.address is not None and self.backend is not Backend.DASK:
            raise ValueError("@address: only used with backend: dask")
        return self


class StudySpec(Strict):
    """A study or optimisation file."""

    name: Annotated[str, Field(strict=True, pattern=r"^[A-Za-z0-9_.-]+$")]
    description: str = ""
    scenarios: Annotated[dict[Identifier, Annotated[str, Field(strict=True, min_length=1)]],
                         Field(min_length=1)]  # name -> scenario file (relative to this file)
    set: dict[str, Any] = Field(default_factory=dict)  # key path -> value, every scenario
    parameters: Annotated[list[Parameter], Field(min_length=1)]
    sampling: Sampling = Sampling()
    outputs: Annotated[list[OutputDef], Field(min_length=1)]
    objective: Objective | None = None
    constraints: list[Constraint] = Field(default_factory=list)
    optimizer: Optimizer = Optimizer()
    reference: Reference | None = None
    verify: list[Verify] = Field(default_factory=list)
    execution: Execution = Execution()
    plot: bool = True

    def output(self, name: str) -> OutputDef:
        return next(o for o in self.outputs if o.name == name)

    def parameter(self, name: str) -> Parameter:
        return next(p for p in self.parameters if p.name == name)


#: Section paths -> allowed keys, for "unknown key" messages.
SECTIONS: dict[str, type[Strict]] = {
    "": StudySpec, "sampling": Sampling, "objective": Objective, "optimizer": Optimizer,
    "reference": Reference, "execution": Execution,
}
LIST_SECTIONS: dict[str, type[Strict]] = {
    "parameters": Parameter, "outputs": OutputDef, "constraints": Constraint, "verify": Verify,
}
