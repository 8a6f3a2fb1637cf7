"""A speed map's combinations of per-wheel, per-order responses (pure numpy).

Each wheel w and order h gives a complex response r_wh (one amplitude per output component)
split by the relative phase delta_w of its static and dynamic imbalance
(``excitation.imbalance``): r_wh = F_wh + e^{i delta_w} D_wh, F the part that does not
depend on delta (static imbalance, harmonics), D the dynamic imbalance at delta = 0 (zero for
orders other than 1). The amplitude of a quantity with components c is
a = sqrt(sum_c |r_c|^2) (a resultant; a single component: |r|), as in the FRF tables.

- ``worst``: sum over wheels and orders of a_wh: no relative phase of wheels or orders can
  give more (Minkowski), the issue's worst case.
- ``rss``: sqrt(sum a_wh^2): the expected amplitude (root mean square over independent,
  uniformly random phases of every wheel and order).
- ``coherent`` (wheels on one speed schedule only): the wheels at their configured angles
  (``excitation.imbalance.phases_deg``): what a run-up's order track measures.
- Over the unknown relative phase: ``worst_any_phase`` takes every wheel's delta at its
  worst (max_delta a(F + e^{i delta} D) = sqrt(|F|^2 + |D|^2 + 2 |<F, D>|), exact), and
  ``rss_phase_min`` / ``rss_phase_max`` the RSS as one common change of every wheel's delta
  runs over the circle (also exact: the RSS^2 is A + 2 Re(e^{i s} P) in the change s).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Output quantities whose amplitudes are also given as line-of-sight angles.
ARCSEC_PER_RAD = 180.0 / np.pi * 3600.0


@dataclass(frozen=True)
class SpeedMapTable:
    """One quantity over the map. Shapes: (n_speeds,) unless noted; amplitudes in the
    quantity's unit."""

    order_rss: np.ndarray  # (n_speeds x n_orders) RSS over wheels of each order
    order_coherent: np.ndarray | None  # (n_speeds x n_orders), one schedule only
    worst: np.ndarray
    rss: np.ndarray
    worst_any_phase: np.ndarray
    rss_phase_min: np.ndarray
    rss_phase_max: np.ndarray


def _inner(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """<a, b> = sum_c conj(a_c) b_c over the last axis."""
    return np.sum(np.conj(a) * b, axis=-1)


def _norm2(a: np.ndarray) -> np.ndarray:
    return np.sum(np.abs(a) ** 2, axis=-1)


def speed_map_table(static_part: np.ndarray, dynamic_part: np.ndarray, delta: np.ndarray,
                    *, coherent: bool) -> SpeedMapTable:
    """Combine per-wheel, per-order responses of one quantity.

    Args:
      static_part, dynamic_part: (n_speeds x n_wheels x n_orders x n_components) complex F
        and D (see the module docstring).
      delta: (n_wheels,) configured relative phases (rad).
      coherent: the wheels share one speed schedule (their configured angles then fix the
        coherent sum).
    """
    F = np.asarray(static_part, dtype=complex)
    D = np.asarray(dynamic_part, dtype=complex)
    turn = np.exp(1j * np.asarray(delta, dtype=float))[None, :, None, None]
    r = F + turn * D
    a2 = _norm2(r)  # (k, w, h)
    a = np.sqrt(a2)
    fd = _inner(F, D)
    worst_each = np.sqrt(_norm2(F) + _norm2(D) + 2 * np.abs(fd))
    base = np.sum(_norm2(F) + _norm2(D), axis=(1, 2))
    cross = np.abs(np.sum(np.exp(1j * np.asarray(delta, float))[None, :, None] * fd, axis=(1, 2)))
    order_coherent = np.sqrt(_norm2(np.sum(r, axis=1))) if coherent else None
    return SpeedMapTable(order_rss=np.sqrt(np.sum(a2, axis=1)), order_coherent=order_coherent,
                         worst=np.sum(a, axis=(1, 2)), rss=np.sqrt(np.sum(a2, axis=(1, 2))),
                         worst_any_phase=np.sum(worst_each, axis=(1, 2)),
                         rss_phase_min=np.sqrt(np.maximum(base - 2 * cross, 0.0)),
                         rss_phase_max=np.sqrt(base + 2 * cross))


def quantities(reports, names: tuple[str, ...]) -> dict[str, tuple[int, ...]]:
    """The quantities a speed map reports, {name: output columns}: the model's reports
    (``GeneratedModel.report_list()``: resultants such as ``accel_top`` of
    ``accel_top_x/y/z``, a payload's line of sight, and single outputs), in their order."""
    index = {n: i for i, n in enumerate(names)}
    return {r.name: tuple(index[c] for c in r.components) for r in reports}


def quantity_units(reports) -> dict[str, str]:
    """{quantity: unit} of the quantities of ``quantities(reports, ...)``."""
    return {r.name: r.unit for r in reports}


def peak_points(values: np.ndarray, count: int) -> list[int]:
    """Indices of the ``count`` largest interior local maxima of ``values`` (a quantity over
    map points in order), largest first: where a finer map can find more."""
    y = np.asarray(values, dtype=float)
    k = np.flatnonzero((y[1:-1] >= y[:-2]) & (y[1:-1] >= y[2:])) + 1
    return [int(i) for i in k[np.argsort(-y[k], kind="stable")][:count]]


def worst_point(values: np.ndarray) -> int:
    """Index of the largest value (the first, if several)."""
    return int(np.argmax(values))
