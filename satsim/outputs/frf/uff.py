"""frf.uff: every output's FRF per drive input as UFF dataset 58, with the node table beside it.

One dataset 58 per (study case, drive input, output component): function type 4 (FRF),
complex double data, abscissa in Hz (flagged even where the grid is), response and reference
node and direction from ``satsim.analysis.nodes``. ``frf_nodes.csv`` lists the nodes and
``frf_channels.csv`` which output and input each dataset holds. Layout: docs/uff.md.
"""

from __future__ import annotations

import csv
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import satsim
from satsim.analysis.nodes import Channels, Dof, channels
from satsim.errors import OutputError
from satsim.outputs.uff_common import (
    DATA_TYPE,
    nodes_dataset,
    require_finite,
    text,
    units_dataset,
    write_sets,
)
from satsim.simulation.plant import compile_plant

FRF_UFF = "frf.uff"
NODES_CSV = "frf_nodes.csv"
CHANNELS_CSV = "frf_channels.csv"
#: A grid whose steps agree to this relative tolerance is written with even spacing.
EVEN_SPACING_RTOL = 1e-9
#: UFF 58 function type: frequency response function.
FUNCTION_FRF = 4


@dataclass(frozen=True)
class FrfKind:
    """What an FRF unit means in UFF terms.

    Attributes:
      function: accelerance, mobility, receptance or transmissibility.
      response: UFF specific data type name of the ordinate numerator.
      unit: ordinate numerator unit label. length_exp, force_exp: its SI unit exponents.
      kind: "motion" (a sensor point) or "reaction" (force into the ground).
    """

    function: str
    response: str
    unit: str
    length_exp: int
    force_exp: int
    kind: str


#: FRF units satsim writes (per newton of drive), by ``OutputSpec.unit``.
UFF_KINDS_BY_UNIT = {
    "m/s^2/N": FrfKind("accelerance", "acceleration", "m/s^2", 1, 0, "motion"),
    "m/s/N": FrfKind("mobility", "velocity", "m/s", 1, 0, "motion"),
    "m/N": FrfKind("receptance", "displacement", "m", 1, 0, "motion"),
    "N/N": FrfKind("transmissibility", "reaction force", "N", 0, 1, "reaction"),
    # Rotations (direction codes 4-6): the same data types, radians carry no length unit.
    "rad/s^2/N": FrfKind("accelerance", "acceleration", "rad/s^2", 0, 0, "motion"),
    "rad/s/N": FrfKind("mobility", "velocity", "rad/s", 0, 0, "motion"),
    "rad/N": FrfKind("receptance", "displacement", "rad", 0, 0, "motion"),
}


@dataclass(frozen=True)
class FrfChannel:
    """One dataset 58: which case, output and input it holds, and its nodes."""

    dataset: int
    case: int
    study_value: Any
    output: str
    input: str
    function: str
    unit: str
    response: Dof
    reference: Dof
    reports: tuple[str, ...]


def is_even(freqs_hz: np.ndarray) -> bool:
    """True for a grid of two or more points with equal steps (EVEN_SPACING_RTOL)."""
    f = np.asarray(freqs_hz, dtype=float)
    if len(f) < 2:
        return False
    step = np.diff(f)
    return bool(step[0] > 0 and np.all(np.abs(step - step[0]) <= EVEN_SPACING_RTOL * step[0]))


def frf_kind(unit: str, output: str) -> FrfKind:
    try:
        return UFF_KINDS_BY_UNIT[unit]
    except KeyError:
        raise OutputError(f"frf.uff: output {output!r} has FRF unit {unit!r}; allowed: "
                          f"{', '.join(UFF_KINDS_BY_UNIT)}") from None


def dataset_58(freqs_hz: np.ndarray, h: np.ndarray, *, kind: FrfKind, response: Dof,
               reference: Dof, ids: tuple[str, str, str, str, str], number: int,
               version: int = 0) -> dict:
    """A pyuff dataset-58 dictionary: complex FRF ``h`` (n,) on ``freqs_hz`` (n,) Hz.

    Raises:
      OutputError: non-finite values (named by ``ids[0]``).
    """
    f = np.asarray(freqs_hz, dtype=float)
    h = np.asarray(h, dtype=complex)
    require_finite(h, f"frf.uff: {ids[0]}", f)
    require_finite(f, f"frf.uff: {ids[0]} frequencies")
    even = is_even(f)
    # A single line is written as an even grid of one point (pyuff needs two abscissae).
    x = f if len(f) > 1 else np.array([f[0], f[0] + 1.0])
    even = even or len(f) == 1
    if even:
        x = f[0] + (f[1] - f[0] if len(f) > 1 else 1.0) * np.arange(max(len(f), 2))
    return {
        "type": 58, "binary": 0,
        "id1": text(ids[0], 80), "id2": text(ids[1], 80), "id3": text(ids[2], 80),
        "id4": text(ids[3], 80), "id5": text(ids[4], 80),
        "func_type": FUNCTION_FRF, "func_id": number, "ver_num": version, "load_case_id": 0,
        "rsp_ent_name": "NONE", "rsp_node": response.node, "rsp_dir": response.direction,
        "ref_ent_name": "NONE", "ref_node": reference.node, "ref_dir": reference.direction,
        "abscissa_spacing": int(even),
        "abscissa_spec_data_type": DATA_TYPE["frequency"], "abscissa_len_unit_exp": 0,
        "abscissa_force_unit_exp": 0, "abscissa_temp_unit_exp": 0,
        "abscissa_axis_lab": "frequency", "abscissa_axis_units_lab": "Hz",
        "ordinate_spec_data_type": DATA_TYPE[kind.response],
        "ordinate_len_unit_exp": kind.length_exp, "ordinate_force_unit_exp": kind.force_exp,
        "ordinate_temp_unit_exp": 0, "ordinate_axis_lab": text(kind.response, 20),
        "ordinate_axis_units_lab": text(kind.unit, 20),
        "orddenom_spec_data_type": DATA_TYPE["excitation force"], "orddenom_len_unit_exp": 0,
        "orddenom_force_unit_exp": 1, "orddenom_temp_unit_exp": 0,
        "orddenom_axis_lab": "excitation force", "orddenom_axis_units_lab": "N",
        "z_axis_spec_data_type": 0, "z_axis_len_unit_exp": 0, "z_axis_force_unit_exp": 0,
        "z_axis_temp_unit_exp": 0, "z_axis_axis_lab": "NONE", "z_axis_axis_units_lab": "NONE",
        "z_axis_value": 0.0,
        "x": x, "data": h,
    }


def frf_datasets(results, *, study_parameter: str | None = None
                 ) -> tuple[Channels, list[FrfChannel], list[dict]]:
    """Channels and datasets 58 of a run's cases (``satsim.pipeline.frf.CaseResult`` each).

    Every case has the same model structure (a study varies parameters), so the node table of
    the first case serves all; positions are those of the first case.
    """
    if not results:
        raise OutputError("frf.uff: no case to write")
    plant = results[0].plant or compile_plant(results[0].generated)
    try:
        ch = channels(plant)
    except ValueError as err:
        raise OutputError(f"frf.uff: {err}") from None
    created = time.strftime("%d-%b-%y %H:%M:%S")
    out_channels, datasets = [], []
    for c, res in enumerate(results, start=1):
        names = [o.name for o in res.generated.outputs]
        units = {o.name: o.unit for o in res.generated.outputs}
        reports = res.generated.report_list()
        if not res.components:
            raise OutputError("frf.uff: the case result has no per-component FRFs")
        case_text = ("NONE" if study_parameter is None
                     else f"case {c}: {study_parameter} = {res.study_value}")
        for inp, table in res.components.items():
            for k, out in enumerate(names):
                kind = frf_kind(units[out], out)
                if kind.kind != ch.kinds[out]:
                    raise OutputError(f"frf.uff: output {out!r} is a {ch.kinds[out]} output but "
                                      f"its unit {units[out]!r} says {kind.kind}")
                rsp, ref = ch.outputs[out], ch.inputs[inp]
                number = len(datasets) + 1
                ids = (f"{kind.function} {out} / {inp}",
                       f"{res.scenario.name} {res.frf.method} (satsim {satsim.__version__})",
                       created, case_text,
                       (f"rsp {rsp.node} {ch.node(rsp.node).name}; "
                        f"ref {ref.node} {ch.node(ref.node).name}"))
                datasets.append(dataset_58(res.frf.freqs_hz, table[:, k], kind=kind,
                                           response=rsp, reference=ref, ids=ids,
                                           number=number, version=c))
                out_channels.append(FrfChannel(
                    dataset=number, case=c, study_value=res.study_value, output=out, input=inp,
                    function=kind.function, unit=units[out], response=rsp, reference=ref,
                    reports=tuple(r.name for r in reports
                                  if r.input == inp and out in r.components)))
    return ch, out_channels, datasets


def write_nodes_csv(path: Path, ch: Channels) -> None:
    """frf_nodes.csv: node, role, name, x_m, y_m, z_m, description."""
    with Path(path).open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["node", "role", "name", "x_m", "y_m", "z_m", "description"])
        for n in ch.nodes:
            w.writerow([n.number, n.role.value, n.name, *(f"{v:.10g}" for v in n.position),
                        n.description])


def write_channels_csv(path: Path, rows: list[FrfChannel], study_parameter: str | None) -> None:
    """frf_channels.csv: one row per dataset 58 (1-based, file order)."""
    with Path(path).open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["dataset", "case", *([study_parameter] if study_parameter else []),
                    "output", "input", "function", "unit", "response_node",
                    "response_direction", "reference_node", "reference_direction",
                    "frf_csv_reports"])
        for r in rows:
            w.writerow([r.dataset, r.case, *([r.study_value] if study_parameter else []),
                        r.output, r.input, r.function, r.unit, r.response.node,
                        r.response.direction, r.reference.node, r.reference.direction,
                        " ".join(r.reports)])


def write_frf_uff(folder: Path, results, *, study_parameter: str | None = None) -> None:
    """Write frf.uff (datasets 164, 15, then one 58 per case, input and output),
    frf_nodes.csv and frf_channels.csv into ``folder`` (a run folder being assembled)."""
    folder = Path(folder)
    ch, rows, sets = frf_datasets(results, study_parameter=study_parameter)
    write_sets(folder / FRF_UFF, [units_dataset(), nodes_dataset(ch.nodes), *sets])
    write_nodes_csv(folder / NODES_CSV, ch)
    write_channels_csv(folder / CHANNELS_CSV, rows, study_parameter)
