"""satsim.numerical: library failures inside a stage become one-line NumericalFailures naming
the stage (the inner one where stages nest); other errors pass through unchanged."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from satsim import numerical
from satsim.errors import NumericalFailure


@numerical.stage("inner solve")
def _inner():
    scipy.linalg.cholesky(np.array([[1.0, 2.0], [2.0, 1.0]]))  # not positive definite


@numerical.stage("outer stage")
def _outer():
    _inner()


@numerical.stage("a stage")
def _bug():
    raise KeyError("a programming error, not a numerical one")


def test_a_library_failure_names_the_innermost_stage_in_one_line():
    with pytest.raises(NumericalFailure) as err:
        _outer()
    text = str(err.value)
    assert text.startswith("inner solve failed: ") and "positive definite" in text
    assert "\n" not in text and err.value.exit_code == 3


def test_other_errors_pass_through():
    with pytest.raises(KeyError):
        _bug()


def test_debug_gives_the_library_error_back(monkeypatch):
    monkeypatch.setenv("SATSIM_DEBUG", "1")
    with pytest.raises(np.linalg.LinAlgError):
        _outer()


def test_non_finite_arrays_are_named():
    numerical.finite("linearisation", "stiffness", np.ones(3))
    with pytest.raises(NumericalFailure, match="linearisation failed: the stiffness holds"):
        numerical.finite("linearisation", "stiffness", np.array([1.0, np.nan]))
