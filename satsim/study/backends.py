"""Where cases run: this process, a local process pool, or a Dask distributed cluster.

Every backend runs the same pure function (``evaluate_chunk``) on the same inputs and returns
the outcomes in case-index order, so a results table does not depend on the backend.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any

from satsim.errors import SatsimError
from satsim.simulation.threads import available_cores, set_core_budget
from satsim.study.evaluate import Evaluator, Outcome, evaluate_chunk
from satsim.study.spec import Backend, Execution

Items = list[tuple[int, dict[str, Any]]]
Progress = Callable[[int], None] | None

#: Chunks per worker when the study file gives no chunk_size: enough to balance uneven cases.
CHUNKS_PER_WORKER = 4
MAX_AUTO_CHUNK = 256
#: How long to wait for a Dask scheduler to answer before giving up.
CONNECT_TIMEOUT = "10s"


class ClusterError(SatsimError):
    """The Dask cluster could not be started or reached."""

    exit_code = 1


def chunks(items: Items, size: int) -> list[Items]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def auto_chunk_size(n_items: int, workers: int, chunk_size: int | None) -> int:
    if chunk_size is not None:
        return chunk_size
    return max(1, min(MAX_AUTO_CHUNK, math.ceil(n_items / (CHUNKS_PER_WORKER * workers))))


def _collect(done: Iterator, progress: Progress) -> list[Outcome]:
    """Outcomes of finished futures (chunks), reported as they come, in case-index order."""
    out: list[Outcome] = []
    for fut in done:
        res = fut.result()
        out.extend(res)
        if progress:
            progress(len(res))
    return sorted(out, key=lambda o: o.index)


class LocalBackend:
    """A process pool on this machine (``workers`` processes, default one per available core,
    each given its share of the cores: ``set_core_budget``); with one worker the cases run in
    this process."""

    def __init__(self, workers: int | None = None, chunk_size: int | None = None):
        self.workers = workers or available_cores()
        self.chunk_size = chunk_size
        self._pool: ProcessPoolExecutor | None = None

    @property
    def description(self) -> dict[str, Any]:
        return {"backend": "local", "workers": self.workers}

    def run(self, ev: Evaluator, items: Items, progress: Progress = None) -> list[Outcome]:
        if self.workers == 1:  # in this process: no chunks needed, progress per case
            out = []
            for item in items:
                out.extend(evaluate_chunk(ev, [item]))
                if progress:
                    progress(1)
            return out
        size = auto_chunk_size(len(items), self.workers, self.chunk_size)
        if self._pool is None:
            # spawn: workers start clean (no copied threads or MuJoCo state from this process)
            share = max(1, available_cores() // self.workers)
            self._pool = ProcessPoolExecutor(max_workers=self.workers,
                                             mp_context=multiprocessing.get_context("spawn"),
                                             initializer=set_core_budget, initargs=(share,))
        futures = [self._pool.submit(evaluate_chunk, ev, c) for c in chunks(items, size)]
        return _collect(as_completed(futures), progress)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None


class DaskBackend:
    """A Dask distributed cluster at ``address`` (tcp://host:8786), or, without an address,
    a LocalCluster of ``workers`` single-threaded worker processes started here."""

    def __init__(self, address: str | None = None, workers: int | None = None,
                 chunk_size: int | None = None):
        from distributed import Client, LocalCluster

        self.address = address
        self.chunk_size = chunk_size
        self._cluster = None
        if address is None:
            self._cluster = LocalCluster(n_workers=workers or available_cores(),
                                         threads_per_worker=1, processes=True,
                                         host="127.0.0.1", dashboard_address=None)
            self.client = Client(self._cluster)
        else:
            self.client = Client(address, timeout=CONNECT_TIMEOUT)

    @property
    def workers(self) -> int:
        return max(1, sum(self.client.nthreads().values()))

    @property
    def description(self) -> dict[str, Any]:
        return {"backend": "dask", "address": self.address or "LocalCluster",
                "workers": self.workers}

    def run(self, ev: Evaluator, items: Items, progress: Progress = None) -> list[Outcome]:
        from distributed import as_completed as dask_completed

        size = auto_chunk_size(len(items), self.workers, self.chunk_size)
        parts = chunks(items, size)
        shared = self.client.scatter(ev, broadcast=True, hash=False)
        futures = self.client.map(evaluate_chunk, [shared] * len(parts), parts, pure=False)
        return _collect(dask_completed(futures), progress)

    def close(self) -> None:
        self.client.close()
        if self._cluster is not None:
            self._cluster.close()


@contextlib.contextmanager
def open_backend(execution: Execution) -> Iterator[LocalBackend | DaskBackend]:
    """The backend the study's ``execution`` section names; closed on exit."""
    if execution.backend is Backend.DASK:
        try:
            backend: LocalBackend | DaskBackend = DaskBackend(
                execution.address, execution.workers, execution.chunk_size)
        except (OSError, TimeoutError) as err:
            where = execution.address or "a LocalCluster"
            raise ClusterError(f"execution.address: cannot start or reach {where}: {err}") \
                from None
    else:
        backend = LocalBackend(execution.workers, execution.chunk_size)
    try:
        yield backend
    finally:
        backend.close()
