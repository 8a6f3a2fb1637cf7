"""Thread counts follow the cores the process may use; BLAS runs one thread where asked."""

from __future__ import annotations

import os
import threading

import numpy as np  # noqa: F401  (loads the BLAS whose threads are counted)
import pytest
from threadpoolctl import threadpool_info, threadpool_limits

from satsim.simulation import krylov, threads


def _blas_threads() -> set[int]:
    return {i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"}


def test_cores_from_affinity_and_budget():
    previous = threads.core_budget()  # a pytest-xdist worker runs under its share (conftest)
    with threadpool_limits(limits=None):  # set_core_budget leaves BLAS at 1 for good
        try:
            threads.set_core_budget(None)
            assert threads.available_cores() == len(os.sched_getaffinity(0))
            assert threads.thread_count(0) == threads.available_cores()
            assert threads.thread_count(3) == 3
            threads.set_core_budget(1)
            assert threads.available_cores() == 1 and threads.thread_count(0) == 1
            threads.set_core_budget(None)
            assert threads.available_cores() == len(os.sched_getaffinity(0))
        finally:
            threads.set_core_budget(previous)


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="one core: BLAS has one thread")
def test_one_thread_blocks_nest_and_restore():
    with threadpool_limits(limits=2):
        with threads.one_thread():
            assert _blas_threads() == {1}
            seen = []
            t = threading.Thread(target=lambda: seen.append(_blas_threads()))
            t.start()
            t.join(5)
            assert seen == [{1}]  # worker threads see the main thread's limit
            with threads.one_thread():
                assert _blas_threads() == {1}
            assert _blas_threads() == {1}
        assert _blas_threads() == {2}
        # In another thread a block changes nothing (OpenBLAS would not take it from there).
        t = threading.Thread(target=lambda: threads.one_thread().__enter__())
        t.start()
        t.join(5)
        assert _blas_threads() == {2}


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="one core: BLAS has one thread")
def test_sparse_factorisation_runs_on_one_blas_thread(monkeypatch):
    seen = []
    real = krylov.scipy.sparse.linalg.splu

    def spy(*args, **kwargs):
        seen.append(_blas_threads())
        return real(*args, **kwargs)

    monkeypatch.setattr(krylov.scipy.sparse.linalg, "splu", spy)
    import scipy.sparse
    eye = scipy.sparse.identity(4, format="csr")
    with threadpool_limits(limits=2):
        krylov.factorise(eye, eye, eye, 1.0)
    assert seen == [{1}]
