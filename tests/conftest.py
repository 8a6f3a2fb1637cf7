"""Shared helpers for the tests."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from satsim.simulation.threads import available_cores, set_core_budget

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


@pytest.fixture
def scenario_dir() -> Path:
    return SCENARIOS


def pytest_configure(config):
    """Under pytest-xdist (``-n N``) each worker gets its share of the cores, so N workers'
    MuJoCo rollouts and BLAS do not oversubscribe the machine (one-thread BLAS in workers)."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    if workers > 1:
        import scipy.sparse.linalg  # noqa: F401  (scipy's own OpenBLAS, limited with numpy's)

        set_core_budget(max(1, available_cores() // workers))
