"""One ``executor`` argument for every sweep: serial, local processes, or a Dask cluster.

``executor`` may be

* ``"serial"`` (default) — in this process;
* ``"processes"`` — a local :class:`concurrent.futures.ProcessPoolExecutor` (``workers``
  processes, default the number of CPUs; started with "spawn", so a script that uses it needs
  the usual ``if __name__ == "__main__":`` guard);
* ``"dask"`` — a new ``dask.distributed`` LocalCluster for the duration of the sweep;
* a scheduler address such as ``"tcp://10.0.0.5:8786"`` — an existing Dask cluster;
* a ``dask.distributed.Client``.

Tasks are submitted in order and their results gathered in that order, so every executor gives
identical results (the computations are deterministic and do not depend on the chunking). A
sweep opens its executor once (:func:`session`) and runs all its chunks on it — also the
sequential chunks of a continuation chain.

When they pay off (``make bench``, ``benchmarks/bench_engine.py``): the fast linear engine
solves ~10⁵–10⁶ points per second on one core and runs large batches on all cores, so a
pool of processes — whose start-up alone (spawn, import, loading the compiled kernels) costs
seconds — is slower than serial for it; processes and Dask pay off for the numerical solver
(tens of milliseconds per point and more) and for large independent studies. A continuation
chain (backlash, eq. 39) is sequential by nature: it gains nothing from an executor.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import threading
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from typing import Any
from urllib.parse import urlsplit

from ..errors import InputError
from ._parent_watch import exit_with_parent

__all__ = ["Session", "describe", "map_tasks", "session"]


def _is_client(obj: object) -> bool:
    return type(obj).__name__ == "Client" and hasattr(obj, "submit") and hasattr(obj, "gather")


def describe(executor: object) -> str:
    """A short name of *executor* for provenance."""
    if isinstance(executor, str):
        return executor
    if _is_client(executor):
        info: Any = getattr(executor, "scheduler_info", dict)()
        return f"dask client {info.get('address', '')}"
    return type(executor).__name__


_SCHEMES = ("tcp", "tls", "ws", "wss", "ucx")


def _check_address(address: str) -> None:
    """Refuse a malformed Dask scheduler address (scheme, host and port are all needed)."""
    fix = "give it as 'tcp://host:port', e.g. 'tcp://10.0.0.5:8786'"
    try:
        parts = urlsplit(address)
        port = parts.port
    except ValueError as exc:
        raise InputError(
            f"executor {address!r} is not a valid Dask scheduler address ({exc}); {fix}"
        ) from exc
    if parts.scheme not in _SCHEMES:
        raise InputError(
            f"executor {address!r} has the scheme {parts.scheme!r}; a Dask scheduler address "
            f"uses one of {', '.join(_SCHEMES)}; {fix}"
        )
    if not parts.hostname or port is None or parts.path not in ("", "/"):
        raise InputError(f"executor {address!r} lacks a host or a port; {fix}")


def check_executor(executor: object) -> None:
    """Refuse an executor spec geardyn does not know (with the allowed forms)."""
    if isinstance(executor, str):
        if executor in ("serial", "processes", "dask"):
            return
        if "://" in executor:
            _check_address(executor)
            return
    elif _is_client(executor):
        return
    raise InputError(
        f"executor must be 'serial', 'processes', 'dask', a Dask scheduler address "
        f"('tcp://host:8786') or a dask.distributed.Client (got {executor!r})"
    )


@contextmanager
def _workers_ignore_interrupt() -> Iterator[None]:
    """Start worker processes with SIGINT ignored (the disposition is inherited).

    Ctrl-C reaches the whole process group: the workers would each print a traceback while
    this process is already shutting them down. Only this process reacts to it.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@contextmanager
def _dask_client(executor: object, workers: int | None, timeout: float) -> Iterator[Any]:
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:  # pragma: no cover - dask is a declared dependency of [dask]
        raise InputError(
            "the Dask executor needs dask.distributed: pip install 'geardyn[dask]'"
        ) from exc
    if _is_client(executor):
        yield executor
        return
    if executor == "dask":
        n = workers or max(1, (os.cpu_count() or 2))
        with _workers_ignore_interrupt():
            cluster = LocalCluster(  # type: ignore[no-untyped-call]
                n_workers=n,
                threads_per_worker=1,
                processes=True,
                dashboard_address=None,
                silence_logs=logging.CRITICAL,
            )
        with cluster, Client(cluster) as client:  # type: ignore[no-untyped-call]
            yield client
        return
    address = str(executor)
    try:
        client = Client(address, timeout=timeout)  # type: ignore[no-untyped-call]
    except (OSError, TimeoutError, ValueError) as exc:
        raise InputError(
            f"the Dask scheduler at {address} cannot be reached ({type(exc).__name__}: {exc}); "
            "check the address and that `dask scheduler` is running, or use "
            "executor='processes'"
        ) from exc
    try:
        yield client
    finally:
        client.close()  # type: ignore[no-untyped-call]


class Session:
    """An open executor: :meth:`map` runs tasks on it, as often as needed (one pool or Dask
    client for a whole sweep, never one per chunk)."""

    def __init__(self, kind: str, pool: Any = None, client: Any = None) -> None:
        self.kind = kind
        self._pool = pool
        self._client = client

    def map(
        self,
        fn: Callable[[Any], Any],
        tasks: Sequence[Any],
        on_result: Callable[[int, Any], None] | None = None,
    ) -> list[Any]:
        """Apply *fn* to every task; results in task order, *on_result(i, r)* as they come."""
        results: list[Any] = []
        if self.kind == "serial" or len(tasks) == 0:
            for i, task in enumerate(tasks):
                r = fn(task)
                results.append(r)
                if on_result:
                    on_result(i, r)
            return results
        if self.kind == "processes":
            futures = [self._pool.submit(fn, task) for task in tasks]
        else:
            futures = self._client.map(fn, list(tasks), pure=False)
        for i, fut in enumerate(futures):
            r = fut.result()
            results.append(r)
            if on_result:
                on_result(i, r)
        return results


@contextmanager
def session(
    executor: object = "serial", workers: int | None = None, timeout: float = 10.0
) -> Iterator[Session]:
    """Open *executor* once (a process pool, a Dask LocalCluster or client) for many maps."""
    check_executor(executor)
    if executor == "serial":
        yield Session("serial")
        return
    if executor == "processes":
        n = workers or max(1, os.cpu_count() or 1)
        # "spawn": the parent may run numba's OpenMP threads, which fork() would corrupt
        ctx = multiprocessing.get_context("spawn")
        init, initargs = exit_with_parent()  # workers end when this process is killed
        with ProcessPoolExecutor(
            max_workers=n, mp_context=ctx, initializer=init, initargs=initargs
        ) as pool:
            yield Session("processes", pool=pool)
        return
    with _dask_client(executor, workers, timeout) as client:
        yield Session("dask", client=client)


def map_tasks(
    fn: Callable[[Any], Any],
    tasks: Sequence[Any],
    *,
    executor: object = "serial",
    workers: int | None = None,
    on_result: Callable[[int, Any], None] | None = None,
    timeout: float = 10.0,
) -> list[Any]:
    """Apply *fn* to every task with *executor*; results in task order.

    *on_result(i, result)* is called as each result arrives (in order), e.g. to write a
    checkpoint or advance a progress bar. Opens the executor for this call only: to run
    several batches on one pool, use :func:`session`.
    """
    check_executor(executor)
    if executor == "serial" or len(tasks) == 0:
        return Session("serial").map(fn, tasks, on_result)
    with session(executor, workers, timeout) as s:
        return s.map(fn, tasks, on_result)
