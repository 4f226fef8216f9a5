"""Run many independent tasks on Dask: a local cluster (one process per core) or a real one.

`Executor` runs `mmpr-analyze atlas` and `mmpr-plan --scheduler`. Tasks are plain
picklable calls `fn(item)`; each returns through `imap_unordered` as it finishes, tagged with
its item's index, so callers sort or place results themselves (results never depend on which
worker ran them). Robustness is Dask's: a task whose worker dies (killed, out of memory) is
rescheduled on another worker (up to `distributed.scheduler.allowed-failures` deaths, then
it fails with `KilledWorker`); a task that raises is retried `retries` times.

Workers keep their module-level caches between tasks (the planner's built NLPs,
`planner.pipeline._problem`), so each worker builds a problem once per route signature. The
`Preload` worker plugin imports the modules that hold those caches when a worker starts, also
after a killed worker's nanny restarts it.
"""

from __future__ import annotations

import contextlib
import importlib
import logging
import os
import time
from dataclasses import dataclass
from typing import Any, Callable, Iterator, Sequence

from distributed import WorkerPlugin

STOP_GRACE = 10.0
"""Seconds `Executor.stop` waits for the worker processes to end."""
EXIT_STOPPED = 130

PRELOAD = ("planner", "kinematics")
"""Modules every worker imports at start (their import and first symbolic derivation)."""


@dataclass(frozen=True)
class Done:
    """One finished task: `index` of its item, `value` returned, or the `error` it raised."""

    index: int
    value: Any
    error: BaseException | None = None


class Preload(WorkerPlugin):
    """Dask worker plugin, run when a worker starts: import `modules`, and ignore SIGINT.

    A terminal sends ^C to the whole process group; a worker would die of it with a
    traceback (and its task be rescheduled). The client process handles ^C instead and shuts
    the cluster down."""

    name = "mmpr-preload"

    def __init__(self, modules: Sequence[str] = PRELOAD):
        self.modules = tuple(modules)

    def setup(self, worker) -> None:  # called by distributed on each (re)started worker
        import signal
        import threading

        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        for m in self.modules:
            importlib.import_module(m)


class Executor:
    """A Dask client for the duration of a `with` block.

    workers: processes of the local cluster (default: all cores); scheduler: address of an
    existing scheduler ("tcp://host:8786") instead, whose workers must have mmpr installed
    (connect_timeout s to reach it); retries: re-runs of a task that raised. The local cluster has one thread per worker (the
    planner is single-threaded); its dashboard, if bokeh is installed, takes a free port."""

    def __init__(self, workers: int | None = None, scheduler: str | None = None,
                 retries: int = 2, preload: Sequence[str] = PRELOAD, connect_timeout: float = 10.0):
        if scheduler is not None and workers is not None:
            raise ValueError("--workers: only for the local cluster; the cluster at --scheduler "
                             "has its own workers")
        if scheduler is not None:
            from planner.edge.addresses import scheduler_address
            scheduler_address(scheduler)  # ValueError: '', http://, inproc:// of no scheduler here, ...
        if workers is not None and workers < 1:
            raise ValueError(f"workers: must be >= 1, got {workers}")
        self.workers = workers
        self.scheduler = scheduler
        self.retries = retries
        self.preload = tuple(preload)
        self.connect_timeout = connect_timeout
        self.client = None
        self.cluster = None

    def __enter__(self) -> "Executor":
        try:
            self._start()
        except OSError as exc:  # unreachable scheduler: distributed raises OSError/TimeoutError
            self.close()
            where = f"--scheduler {self.scheduler}" if self.scheduler else "local cluster"
            raise OSError(f"{where}: cannot connect ({exc})") from None
        except BaseException:
            self.close()
            raise
        return self

    def _start(self) -> None:
        import signal
        import threading

        from distributed import Client, LocalCluster

        # SIGINT is ignored while the local cluster starts: the worker processes inherit
        # SIG_IGN (a blocked mask is not inherited by multiprocessing's spawn), so a ^C to the
        # process group cannot kill one while it imports; `Preload` keeps them ignoring it.
        # The price: a ^C in the second or two of the start is lost.
        block = self.scheduler is None and threading.current_thread() is threading.main_thread()
        if block:
            old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            if self.scheduler is None:
                self.cluster = LocalCluster(
                    n_workers=self.workers or os.cpu_count() or 1, threads_per_worker=1,
                    processes=True, dashboard_address=":0", silence_logs=logging.ERROR)
                self.client = Client(self.cluster)
            else:
                self.client = Client(self.scheduler, timeout=self.connect_timeout)
            if self.preload:
                self.client.register_plugin(Preload(self.preload))
        finally:
            if block:
                signal.signal(signal.SIGINT, old)

    def __exit__(self, kind, value, tb) -> None:
        if kind is KeyboardInterrupt:  # ^C: interrupt the running tasks, do not wait for them
            self.stop()
        else:
            self.close()

    def close(self) -> None:
        """Cancel what is left and shut the client (and the local cluster) down."""
        if self.client is not None:
            try:
                self.client.close(timeout=10)
            finally:
                self.client = None
        if self.cluster is not None:
            try:
                self.cluster.close(timeout=10)
            finally:
                self.cluster = None

    @property
    def n_workers(self) -> int:
        """Workers the scheduler knows of now."""
        return len(self._require().scheduler_info(n_workers=-1)["workers"])

    def worker_pids(self) -> dict[str, int]:
        """{worker address: process id} of the current workers."""
        return self._require().run(os.getpid)

    def _require(self):
        if self.client is None:
            raise RuntimeError("Executor: use it inside a `with` block")
        return self.client

    def imap_unordered(self, fn: Callable[[Any], Any], items: Sequence[Any],
                       key_prefix: str = "task") -> Iterator[Done]:
        """`fn(item)` for every item, run on the workers; yields a `Done` per item as it
        finishes (completion order). Leaving the loop early cancels the tasks not yet done."""
        from distributed import as_completed

        client = self._require()
        token = os.urandom(4).hex()  # keys unique per call: a re-run must not reuse results
        futures = {client.submit(fn, item, key=f"{key_prefix}-{token}-{i}", pure=False,
                                 retries=self.retries): i for i, item in enumerate(items)}
        try:
            for fut in as_completed(list(futures)):
                i = futures[fut]
                # Not `fut.status`: a result held by a worker that has just died is "lost"
                # until the scheduler recomputes it, and result() waits for that.
                try:
                    value = fut.result()
                except Exception as exc:  # the task's own error, after its retries
                    yield Done(i, None, exc)
                else:
                    yield Done(i, value)
                fut.release()
        finally:
            pending = [f for f in futures if f.status == "pending"]
            if pending and self.client is not None:
                self.client.cancel(pending)

    def stop(self, timeout: float = STOP_GRACE) -> None:
        """Stop now (^C): cancel every task, end the local cluster's worker processes at once
        (running tasks are not waited for: their results would be thrown away), wait until
        they are gone (at most `timeout` s), then close. The workers of a cluster at
        --scheduler are not ours to end: there the tasks are only cancelled."""
        import psutil

        client = self.client
        if client is None:
            return
        with _teardown_quiet():
            try:
                client.cancel(list(client.futures.values()), force=True)
                if self.cluster is None:
                    return
                # the workers and their nannies report their own end too, on the same stderr
                for nanny in (True, False):
                    client.run(_logs_off, nanny=nanny, on_error="ignore")
                procs = []
                for pid in self.worker_pids().values():
                    try:
                        procs.append(psutil.Process(pid))
                    except psutil.Error:
                        pass
                client.run(_exit_now, wait=False)
                psutil.wait_procs(procs, timeout=timeout)
            finally:
                self.close()


@contextlib.contextmanager
def _teardown_quiet():
    """No logging in this process while a stop lasts: distributed and tornado report the comms
    of the workers ended on purpose (`Executor.stop`) as errors with tracebacks, which the user
    of a ^C would read as a crash (their loggers' own levels, set by dask's config, would
    override a parent's: hence `logging.disable`)."""
    logging.disable(logging.CRITICAL)
    try:
        yield
    finally:
        logging.disable(logging.NOTSET)


def _logs_off(dask_worker=None, dask_scheduler=None) -> None:
    """On a worker or its nanny (`Client.run`): no more logging there; it is about to end."""
    logging.disable(logging.CRITICAL)

async def _exit_now(dask_worker=None) -> None:
    """On a worker (`Client.run`; a coroutine, so that the client need not wait): end the
    process at once, running tasks and all."""
    os._exit(EXIT_STOPPED)
