"""Observed order of convergence and Richardson extrapolation from results on several meshes."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.optimize


def fitted_order(h: np.ndarray, errors: np.ndarray) -> float:
    """Slope of log |error| against log h by least squares (the observed order p).

    Args:
      h: (m,) mesh sizes (any unit), m >= 2. errors: (m,) errors against a known exact value.
    """
    slope, _ = np.polyfit(np.log(np.asarray(h, float)), np.log(np.abs(errors)), 1)
    return float(slope)


@dataclass(frozen=True)
class Richardson:
    """f(h) = f0 + c h^p through three results.

    Attributes:
      order: p (nan if the three results are not monotone). value: f0, the extrapolated
        result (nan with the order). coefficient: c.
    """

    order: float
    value: float
    coefficient: float


#: Orders searched for the three-point fit.
ORDER_RANGE = (0.05, 12.0)


def richardson(h: np.ndarray, values: np.ndarray) -> Richardson:
    """Three-point Richardson fit on the three finest meshes (smallest h).

    Solves (f1 - f2) / (f2 - f3) = (h1^p - h2^p) / (h2^p - h3^p) for p (h1 > h2 > h3), then
    c = (f2 - f3) / (h2^p - h3^p), f0 = f3 - c h3^p.

    Args:
      h: (m,) mesh sizes, m >= 3. values: (m,) results.
    """
    h = np.asarray(h, float)
    v = np.asarray(values, float)
    idx = np.argsort(h)[:3][::-1]
    (h1, h2, h3), (f1, f2, f3) = h[idx], v[idx]
    d12, d23 = f1 - f2, f2 - f3
    nan = Richardson(float("nan"), float("nan"), float("nan"))
    if d23 == 0.0 or d12 / d23 <= 0.0:
        return nan
    ratio = d12 / d23

    def gap(p):
        return (h1**p - h2**p) / (h2**p - h3**p) - ratio

    lo, hi = ORDER_RANGE
    if gap(lo) * gap(hi) > 0:
        return nan
    p = scipy.optimize.brentq(gap, lo, hi, xtol=1e-12)
    c = d23 / (h2**p - h3**p)
    return Richardson(float(p), float(f3 - c * h3**p), float(c))
