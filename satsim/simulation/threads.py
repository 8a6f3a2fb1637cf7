"""Thread counts from the cores this process may use; one-thread BLAS/OpenMP sections.

``os.cpu_count()`` counts the machine's cores, not those the process may run on (a container,
``taskset``, a pool worker given its share): thread counts come from
``os.sched_getaffinity(0)``, capped by ``set_core_budget`` (what a pool worker gets). Sparse
factorisations, small dense solves and the fits already run on several threads or processes
at once, and OpenBLAS threads of two such processes spin against each other (a SuperLU
factorisation took 2.7 s instead of 0.2 s beside a BLAS-heavy process): they run with one
BLAS/OpenMP thread (``one_thread``).
"""

from __future__ import annotations

import contextlib
import functools
import os
import sys
import threading
from collections.abc import Callable, Iterator
from typing import ParamSpec, TypeVar

from threadpoolctl import ThreadpoolController

P = ParamSpec("P")
R = TypeVar("R")

_budget: int | None = None


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity), at most the budget if one is set."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # no affinity call on this platform
        cores = os.cpu_count() or 1
    return max(1, min(cores, _budget) if _budget else cores)


def thread_count(requested: int = 0) -> int:
    """``requested`` threads, or all available cores for 0 (``analysis.threads: 0``)."""
    return requested if requested > 0 else available_cores()


def core_budget() -> int | None:
    """The cap ``set_core_budget`` put on ``available_cores`` (None: no cap)."""
    return _budget


def set_core_budget(cores: int | None) -> None:
    """Cap ``available_cores`` for this process (a pool worker: its share of the cores), and
    keep BLAS/OpenMP at one thread for good; None lifts the cap."""
    global _budget
    _budget = cores
    if cores is not None:
        _controller().limit(limits=1)


_found: tuple[int, ThreadpoolController | None] = (-1, None)


def _controller() -> ThreadpoolController:
    """The loaded BLAS/OpenMP libraries (finding them costs ~1 ms; a limit through the
    controller ~25 us), found again only when modules were imported since (scipy brings its
    own OpenBLAS beside numpy's: a controller found before it was loaded would miss it)."""
    global _found
    if _found[0] != len(sys.modules) or _found[1] is None:
        _found = (len(sys.modules), ThreadpoolController())
    return _found[1]


@contextlib.contextmanager
def one_thread() -> Iterator[None]:
    """BLAS and OpenMP at one thread inside the block (the previous counts come back after).

    The counts are process-wide and OpenBLAS takes them from the main thread only (measured:
    set from another thread, they do not change), so the limit is set and restored there;
    in other threads the block leaves it to the main thread (whose limit those threads see).
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    with _controller().limit(limits=1):
        yield


def single_threaded(fn: Callable[P, R]) -> Callable[P, R]:
    """``fn`` run inside ``one_thread``."""
    @functools.wraps(fn)
    def wrapper(*args: P.args, **kwargs: P.kwargs) -> R:
        with one_thread():
            return fn(*args, **kwargs)
    return wrapper
