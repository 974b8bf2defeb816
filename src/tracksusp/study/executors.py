"""Run independent cases serially, on a local process pool, or on a Dask cluster.

Every executor maps one picklable function over a list of cases and yields ``(index, result)``
pairs **as they finish** (any order); the caller puts them back in case order, so the results do
not depend on the executor. Cases are sent in chunks (several cases per task) to keep the task
overhead small for fast cases.

Process pools (:func:`process_pool`): the workers ignore SIGINT, so a Ctrl-C reaches only the
parent, which keeps what has finished and then terminates the workers at once
(:func:`stop_pool`: a running case is abandoned, not waited for). On Linux every worker also
asks the kernel for SIGTERM when its parent dies (``PR_SET_PDEATHSIG``), so a killed parent
never leaves workers running. The function and the cases
must be picklable (module-level functions; no lambdas). Dask pickles with cloudpickle, so
lambdas work there.
"""

from __future__ import annotations

import math
import os
import signal
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

from tracksusp.errors import DesignError

__all__ = [
    "EXECUTORS",
    "available_workers",
    "chunked",
    "run_map",
    "resolve_executor",
    "process_pool",
    "stop_pool",
    "worker_init",
]

#: Executor names understood by :func:`run_map`.
EXECUTORS = ("serial", "process", "dask")


def available_workers() -> int:
    """Cores this process may use (``os.sched_getaffinity`` where available)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def chunked(items: Sequence, size: int) -> list[list]:
    """Split ``items`` into consecutive lists of at most ``size`` items."""
    size = max(1, int(size))
    return [list(items[i : i + size]) for i in range(0, len(items), size)]


def _chunk_size(n: int, workers: int, chunksize: int | None) -> int:
    if chunksize is not None:
        if isinstance(chunksize, bool) or not isinstance(chunksize, int) or chunksize < 1:
            raise DesignError("chunksize", chunksize, "a positive integer (cases per task)")
        return chunksize
    # about 4 tasks per worker (load balance) but at most 64 cases per task (progress, interrupt)
    return max(1, min(64, math.ceil(n / (4 * max(1, workers)))))


def _run_chunk(func: Callable, chunk: list) -> list[tuple[int, Any]]:
    return [(index, func(item)) for index, item in chunk]


def _die_with_parent(parent: int) -> None:  # pragma: no cover - runs in the workers
    """Ask Linux for SIGTERM when the parent process dies; exit now if it already has."""
    try:
        import ctypes  # standard library; only Linux has prctl

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)


def worker_init(
    parent: int, initializer: Callable | None = None, initargs=()
) -> None:  # pragma: no cover
    """Initializer of every tracksusp worker process: ignore SIGINT (the parent handles
    Ctrl-C), die with the parent, then run ``initializer(*initargs)``."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _die_with_parent(parent)
    if initializer is not None:
        initializer(*initargs)


def process_pool(
    workers: int, initializer: Callable | None = None, initargs=()
) -> ProcessPoolExecutor:
    """A process pool whose workers ignore SIGINT and die with this process
    (:func:`worker_init`)."""
    return ProcessPoolExecutor(
        max_workers=workers, initializer=worker_init, initargs=(os.getpid(), initializer, initargs)
    )


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """Stop ``pool`` now: cancel what has not started and terminate the workers (a running
    case is abandoned). ``ProcessPoolExecutor`` has no public way to do the second on Python
    3.11 (3.14 adds ``terminate_workers``): its worker table is read directly."""
    procs = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in procs:
        try:
            proc.terminate()
        except (OSError, AttributeError):
            pass
    for proc in procs:
        proc.join(timeout=2.0)


def resolve_executor(executor: str | None, workers: int | None, client: Any, n_cases: int):
    """Normalise the executor arguments to ``(name, workers, client)``.

    ``executor=None`` picks ``"dask"`` when a client/address is given, else ``"process"`` when
    ``workers`` is not 1 and there is more than one case, else ``"serial"``.
    """
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise DesignError("workers", workers, "a positive integer (worker processes)")
    if executor is None:
        if client is not None:
            executor = "dask"
        elif (workers is None or workers > 1) and n_cases > 1 and available_workers() > 1:
            executor = "process"
        else:
            executor = "serial"
    if executor not in EXECUTORS:
        raise DesignError("executor", executor, "one of " + ", ".join(map(repr, EXECUTORS)))
    if executor == "process":
        workers = min(workers or available_workers(), max(1, n_cases))
    if executor == "dask" and client is None:
        raise DesignError(
            "client", None, "a dask.distributed.Client or a scheduler address for executor='dask'"
        )
    return executor, workers, client


def _dask_client(client):
    if isinstance(client, str):
        try:
            from distributed import Client
        except ImportError:  # pragma: no cover - dask is an optional extra
            raise DesignError(
                "dask", client, "dask.distributed installed (pip install 'tracksusp[dask]')"
            ) from None
        return Client(client), True
    if not hasattr(client, "submit"):
        raise DesignError("client", client, "a dask.distributed.Client or a scheduler address")
    return client, False


def run_map(
    func: Callable,
    items: Sequence,
    *,
    executor: str | None = None,
    workers: int | None = None,
    client: Any = None,
    chunksize: int | None = None,
) -> Iterator[tuple[int, Any]]:
    """Apply ``func`` to every item; yield ``(position, result)`` as results arrive.

    Parameters
    ----------
    func : callable
        ``func(item) -> result``; picklable for ``"process"``.
    items : sequence
        The work items.
    executor : {"serial", "process", "dask"} or None
        See :func:`resolve_executor`.
    workers : int, optional
        Worker processes for ``"process"`` (default: every core).
    client : dask.distributed.Client or str, optional
        Dask client or scheduler address (``"tcp://host:8786"``) for ``"dask"``.
    chunksize : int, optional
        Items per task (default: about four tasks per worker, at most 64 items each).

    Yields
    ------
    (int, object)
        Position of the item in ``items`` and ``func(item)``, in completion order. Closing the
        generator early (or an exception in the caller, such as KeyboardInterrupt) cancels the
        work not yet started.
    """
    items = list(items)
    executor, workers, client = resolve_executor(executor, workers, client, len(items))
    indexed = list(enumerate(items))
    if executor == "serial" or not items:
        for index, item in indexed:
            yield index, func(item)
        return
    if executor == "process":
        chunks = chunked(indexed, _chunk_size(len(items), workers, chunksize))
        pool = process_pool(workers)
        finished = False
        try:
            pending = {pool.submit(_run_chunk, func, c) for c in chunks}
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    yield from fut.result()
            finished = True
        finally:
            if finished:
                pool.shutdown(wait=True)
            else:  # Ctrl-C, an error, or the caller closed the generator: stop at once
                stop_pool(pool)
        return
    # dask
    dclient, owned = _dask_client(client)
    try:
        from distributed import as_completed
    except ImportError:  # pragma: no cover
        raise DesignError("executor", "dask", "dask.distributed installed") from None
    try:
        n_workers = max(1, len(dclient.scheduler_info().get("workers", {})))
        chunks = chunked(indexed, _chunk_size(len(items), n_workers, chunksize))
        futures = [dclient.submit(_run_chunk, func, c, pure=False) for c in chunks]
        try:
            for fut in as_completed(futures):
                yield from fut.result()
        finally:
            for fut in futures:
                fut.cancel()
    finally:
        if owned:
            dclient.close()
