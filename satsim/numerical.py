"""Numerical library failures caught where they happen, as one-line ``NumericalFailure``s.

``@stage("linearisation")`` on a stage function turns what LAPACK, ARPACK, SuperLU or numpy
raise inside it (a matrix not positive definite, a singular factor, no convergence, non-finite
input) into ``satsim.errors.NumericalFailure`` naming the stage and the library's own first
line; an inner stage's failure passes through an outer one unchanged. ``finite`` checks an
array a stage produced. Set ``SATSIM_DEBUG=1`` to get the library's traceback instead.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np
import scipy.sparse.linalg

from satsim.errors import NumericalFailure

F = TypeVar("F", bound=Callable[..., Any])

#: What the numerical libraries raise when the numbers, not the code, are at fault.
LIBRARY_ERRORS: tuple[type[BaseException], ...] = (
    np.linalg.LinAlgError, scipy.sparse.linalg.ArpackError, FloatingPointError, OverflowError,
    ZeroDivisionError)
#: RuntimeError / ValueError messages of the same kind (SuperLU, scipy's finite checks).
_NUMERICAL_MESSAGES = ("singular", "infs or nans", "not finite", "non-finite", "converge",
                       "positive definite", "overflow")


def is_numerical(err: BaseException) -> bool:
    """Whether ``err`` is a numerical library's failure on the numbers it was given."""
    if isinstance(err, LIBRARY_ERRORS):
        return True
    text = str(err).lower()
    return isinstance(err, RuntimeError | ValueError) and any(m in text for m in _NUMERICAL_MESSAGES)


def first_line(err: BaseException) -> str:
    """The library's message, first sentence of its first line."""
    text = (str(err).strip().splitlines() or [type(err).__name__])[0]
    return text.split(". ")[0].rstrip(".")


def as_failure(err: Exception, name: str) -> NumericalFailure | None:
    """``err`` as the NumericalFailure of stage ``name``; None where it is not a numerical
    library's failure, or where SATSIM_DEBUG asks for the library's own error."""
    if isinstance(err, NumericalFailure):
        return err
    if os.environ.get("SATSIM_DEBUG") or not is_numerical(err):
        return None
    return NumericalFailure(name, first_line(err))


def stage(name: str) -> Callable[[F], F]:
    """Decorate a stage function: its numerical library failures become NumericalFailure."""
    def wrap(fn: F) -> F:
        @functools.wraps(fn)
        def inner(*args, **kwargs):
            try:  # numpy's overflow warnings are noise here: a failure is reported in one line
                with np.errstate(all="ignore"):
                    return fn(*args, **kwargs)
            except Exception as err:
                failure = as_failure(err, name)
                if failure is None:
                    raise
                if failure is err:
                    raise  # an inner stage's: its name stands
                raise failure from err
        return inner  # type: ignore[return-value]
    return wrap


def finite(name: str, what: str, *arrays) -> None:
    """Raise NumericalFailure if any of ``arrays`` (dense or scipy.sparse) holds inf or nan."""
    for a in arrays:
        data = a.data if scipy.sparse.issparse(a) else np.asarray(a)
        if not np.all(np.isfinite(data)):
            raise NumericalFailure(name, f"the {what} holds non-finite numbers (inf or nan)")
