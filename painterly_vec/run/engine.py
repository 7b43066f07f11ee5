"""Where tasks run: in this process, on local worker processes, or on a Dask cluster.

Every engine is used as a :class:`concurrent.futures.Executor`; a ``distributed.Client`` is
reached through its own executor. Results never depend on the engine: each task is a pure
function of its arguments (random choices are keyed by seed and stroke identity), so one
process, two local workers and a cluster give the same bytes.

:func:`run_tasks` keeps a bounded number of tasks in flight, so that the caller holds only a
few inputs and results at once, and yields each outcome as it finishes. On a local pool it
owns, a task whose worker process died is tried again on a new pool, a few times.
"""

from __future__ import annotations

import multiprocessing
import multiprocessing.util
import os
import select
import shutil
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Hashable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

from ..base.forked import die_with_parent
from ..errors import OptionError, PainterlyError, Setting

# Tries of a task whose worker process died before it is reported as failed.
ATTEMPTS = 3
DASK_INSTALL = 'pip install "painterly-vec[dask]"'
# What every painting task imports, loaded once by the local fork server.
PRELOAD = ("numpy", "cv2", "painterly_vec.algorithm.painter", "painterly_vec.export.outputs",
           "painterly_vec.strokes.svg")


def peak_memory_mb() -> float:
    """The most memory this process has held (its peak resident set), in megabytes."""
    import resource

    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return peak / (1024 * 1024) if sys.platform == "darwin" else peak / 1024


# Local worker processes: far past any machine's cores, inside what a process pool can count.
MAX_WORKERS = 4096


def default_workers() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


class WorkerDied(RuntimeError):
    """A task's worker process ended before the task did, on every try."""


class EngineLost(PainterlyError):
    """The engine stopped taking tasks: a Dask scheduler went away, or an executor of the
    caller's was shut down. Outcomes yielded before it stand."""


@dataclass
class Outcome:
    """What became of one task: its result, or the exception it raised."""

    key: Hashable
    result: Any = None
    error: BaseException | None = None


def _executor_workers(executor: Any) -> int | None:
    """How many tasks an executor the caller brings runs at once, where it says: a Dask
    client's threads, a pool's processes or threads."""
    if executor is None:
        return None
    if hasattr(executor, "scheduler_info"):  # a distributed.Client
        workers = executor.scheduler_info().get("workers", {})
        return max(1, sum(w.get("nthreads", 1) for w in workers.values()))
    count = getattr(executor, "_max_workers", None)  # concurrent.futures' pools
    return count if isinstance(count, int) and count > 0 else None


def _end_with_client(client: int, folder: str | None) -> None:
    """End this worker when the client that made its pool ends, however it ends. Its fork
    server outlives a client killed hard (every worker holds the pipe the server watches),
    and a worker blocks writing a result nobody reads, so the worker watches the client.
    ``folder`` is the client's temporary folder, which holds the fork server's socket: a
    client killed hard cannot remove it, so its worker does."""
    if os.name != "posix":  # Windows: os.kill(pid, 0) would end the client
        return
    threading.Thread(target=_watch_client, args=(client, folder), daemon=True,
                     name="painterly-vec-client-watch").start()


def _watch_client(client: int, folder: str | None) -> None:
    try:
        handle: int | None = os.pidfd_open(client)  # Linux: readable once the client ends
    except ProcessLookupError:
        handle = None
    except (AttributeError, OSError):  # no pidfd here: ask every half second
        handle = None
        while _running(client):
            time.sleep(0.5)
    if handle is not None:
        select.select([handle], [], [])
    if folder is not None:  # the client is gone: nothing of its own uses the folder now
        shutil.rmtree(folder, ignore_errors=True)
    os._exit(1)


def _running(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        return True
    return True


def _quiet_worker(client: int, folder: str | None = None) -> None:
    """Local workers leave Ctrl-C to the parent, which stops them, end with the client, and
    use one thread each: the pool already puts every core to work."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    die_with_parent(os.getppid())  # its fork server
    _end_with_client(client, folder)
    import cv2

    cv2.setNumThreads(1)


# The fork server listens on a socket at TMPDIR/pymp-XXXXXXXX/listener-XXXXXXXX (about 32
# bytes after the folder); Linux takes 107 bytes of path, and a longer one ends the run with
# "AF_UNIX path too long".
SOCKET_NAME, SOCKET_PATH = 40, 107


def _start_method() -> multiprocessing.context.BaseContext:
    """Workers forked from a server process that has loaded the painting modules once: they
    start at once, and no lock held by a thread of the caller is copied into them (as "fork"
    would). Where there is no fork server (Windows), or its socket's path in the temporary
    folder would be longer than a socket's address holds, each worker is a fresh interpreter."""
    if ("forkserver" not in multiprocessing.get_all_start_methods()
            or len(os.fsencode(tempfile.gettempdir())) + SOCKET_NAME > SOCKET_PATH):
        return multiprocessing.get_context("spawn")
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(list(PRELOAD))
    return context


class Engine:
    """An executor for :func:`run_tasks`, made from a worker count or a Dask scheduler address,
    or one the caller brings (a ``concurrent.futures.Executor`` or a ``distributed.Client``).

    ``workers=1`` runs every task in this process. Use as a context manager: pools and clients
    the engine made are shut down at its end (at once, with their workers, after Ctrl-C).
    """

    def __init__(self, *, workers: int | None = None, scheduler: str | None = None,
                 executor: Any = None) -> None:
        self.check(workers=workers, scheduler=scheduler, executor=executor)
        self._client: Any = None
        self._own = executor is None
        given_workers = _executor_workers(executor)
        self.scheduler_address: str | None = scheduler or getattr(
            getattr(executor, "scheduler", None), "address", None)
        if executor is not None and hasattr(executor, "get_executor"):  # a distributed.Client
            executor = executor.get_executor(pure=False)
        self.executor: Executor | None = executor
        self.workers = workers or given_workers or default_workers()
        if scheduler is not None:
            self._connect(scheduler)
        elif self.executor is None and self.workers > 1:
            self.executor = self._local_pool()

    @staticmethod
    def check(*, workers: int | None = None, scheduler: str | None = None,
              executor: Any = None) -> None:
        """:class:`OptionError` unless the arguments name one engine; checks no connection."""
        if workers is not None and not 1 <= workers <= MAX_WORKERS:
            raise OptionError(Setting("workers", str(workers)),
                              f" must be from 1 to {MAX_WORKERS:,}")
        if sum(x is not None for x in (workers, scheduler, executor)) > 1:
            raise OptionError("give one of a number of workers, a scheduler address or an "
                              "executor")

    def _connect(self, address: str) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise OptionError(f"a scheduler needs Dask's distributed: {DASK_INSTALL}") from None
        from .scheduler import PROBE_SECONDS, check_scheduler

        # A Client made for something else hangs or reads its bytes as a frame's length.
        check_scheduler(address)
        try:
            self._client = Client(address, timeout=PROBE_SECONDS, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as error:
            raise OptionError(f"cannot reach the Dask scheduler {address!r}: {error}") from None
        self.workers = _executor_workers(self._client) or 1
        self.executor = self._client.get_executor(pure=False)

    def _local_pool(self) -> ProcessPoolExecutor:
        context = _start_method()
        # The folder the fork server's socket is made in (pymp-...), this process's own.
        folder = (multiprocessing.util.get_temp_dir()
                  if context.get_start_method() == "forkserver" else None)
        return ProcessPoolExecutor(self.workers, mp_context=context,
                                   initializer=_quiet_worker, initargs=(os.getpid(), folder))

    @property
    def owns_pool(self) -> bool:
        return self._own and self._client is None and self.executor is not None

    def lost(self) -> EngineLost:
        """What to raise when the engine cancelled tasks it was given."""
        if self.scheduler_address is not None:
            return EngineLost(f"the Dask scheduler {self.scheduler_address} went away "
                              "(stopped, or the connection to it was lost)")
        return EngineLost("the executor cancelled its tasks (it was shut down)")

    def submit(self, function: Callable[..., Any], *args: Any) -> Future:
        if self.executor is None:
            raise RuntimeError("the engine runs tasks in this process or was closed")
        return self.executor.submit(function, *args)

    def renew(self) -> None:
        """A new local pool in place of one whose worker died."""
        if not self.owns_pool or self.executor is None:
            raise RuntimeError("only a pool the engine made can be renewed")
        self.executor.shutdown(wait=False, cancel_futures=True)
        self.executor = self._local_pool()

    def stop(self) -> None:
        """End the work now: pending tasks are dropped, local workers ended."""
        if self.executor is not None and self._own:
            # A local pool's processes (a private attribute: there is no public way to end
            # them before Python 3.14), taken before shutdown forgets them.
            processes = list((getattr(self.executor, "_processes", None) or {}).values())
            # Tasks still queued for the workers: once they are ended nobody reads the queue,
            # and its feeding thread, joined at exit, would wait on a full pipe for ever (a
            # Ctrl-C'd batch was seen to hang so).
            queued = getattr(self.executor, "_call_queue", None)
            if queued is not None:
                queued.cancel_join_thread()
            self.executor.shutdown(wait=False, cancel_futures=True)
            for process in processes:
                process.terminate()
        self.close()

    def close(self) -> None:
        if self._own and self.executor is not None:
            self.executor.shutdown(wait=True)
        if self._client is not None:
            self._client.close()
            self._client = None
        self.executor = None

    def __enter__(self) -> Engine:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is not None and issubclass(kind, BaseException) and not issubclass(kind,
                                                                                   Exception):
            self.stop()  # Ctrl-C, SIGTERM: do not wait for tasks in flight
        else:
            self.close()

    def run(self, function: Callable[..., Any], tasks: Iterable[tuple[Hashable, tuple]], *,
            window: int | None = None) -> Iterator[Outcome]:
        """:func:`run_tasks` on this engine."""
        return run_tasks(self, function, tasks, window=window)


def run_tasks(engine: Engine, function: Callable[..., Any],
              tasks: Iterable[tuple[Hashable, tuple]], *,
              window: int | None = None) -> Iterator[Outcome]:
    """``function(*args)`` for each ``(key, args)`` of ``tasks``, outcomes as they finish.

    At most ``window`` tasks (default: twice the workers) are in flight, and ``tasks`` is read
    only as fast as they finish. A task's exception is its outcome's ``error``; when its worker
    process died :data:`ATTEMPTS` times, that error is :class:`WorkerDied`. An engine that
    cancels the tasks (a Dask scheduler gone) raises :class:`EngineLost`.
    """
    if engine.executor is None:
        for key, args in tasks:
            try:
                yield Outcome(key, function(*args))
            except Exception as error:  # the caller reports it and goes on
                yield Outcome(key, error=error)
        return
    run = _Flight(engine, function, tasks, window or 2 * engine.workers)
    while True:
        yield from run.fill()
        if not run.running:
            return
        done, _ = wait(run.running, return_when=FIRST_COMPLETED)
        yield from run.collect(done)


_Task = tuple[Hashable, tuple, int]  # key, arguments, attempt (from 1)


class _Flight:
    """The tasks of one :func:`run_tasks` in flight on a pool: a window of them submitted,
    those of a broken local pool tried again on a new one."""

    def __init__(self, engine: Engine, function: Callable[..., Any],
                 tasks: Iterable[tuple[Hashable, tuple]], window: int) -> None:
        self.engine, self.function, self.window = engine, function, window
        self.pending = iter(tasks)
        self.exhausted = False
        self.running: dict[Future, _Task] = {}
        self.retry: list[_Task] = []

    def fill(self) -> Iterator[Outcome]:
        """Submit tasks up to the window, retries first; yields the tasks a pool refused."""
        while len(self.running) < self.window:
            if self.retry:
                task = self.retry.pop(0)
            else:
                item = None if self.exhausted else next(self.pending, None)
                if item is None:
                    self.exhausted = True
                    return
                task = (item[0], item[1], 1)
            refused = self._submit(task)
            if refused is not None:
                yield refused

    def _submit(self, task: _Task) -> Outcome | None:
        key, args, _ = task
        try:
            self.running[self.engine.submit(self.function, *args)] = task
        except BrokenProcessPool:  # a pool of the caller's whose worker died: it takes no more
            return Outcome(key, error=WorkerDied("a worker process of the executor died, and "
                                                 "its pool takes no more tasks"))
        except RuntimeError:  # shut down (a caller's pool, a client whose scheduler is gone)
            raise self.engine.lost() from None
        return None

    def collect(self, done: Iterable[Future]) -> Iterator[Outcome]:
        """The outcomes of finished tasks; then EngineLost if the engine cancelled one, or a
        new pool if a worker of ours died."""
        broken = lost = False
        for future in done:
            key, args, attempt = self.running.pop(future)
            if future.cancelled():  # only the engine cancels a task in flight here
                lost = True
                continue
            failure = future.exception()
            if isinstance(failure, BrokenProcessPool) and self.engine.owns_pool:
                broken = True
                if attempt < ATTEMPTS:
                    self.retry.append((key, args, attempt + 1))
                    continue
                failure = WorkerDied(f"its worker process died {ATTEMPTS} times")
            elif isinstance(failure, BrokenProcessPool):
                failure = WorkerDied("a worker process of the executor died while painting it")
            if failure is None:
                yield Outcome(key, future.result())
            else:
                yield Outcome(key, error=failure)
        if lost:  # after the outcomes that finished with it
            raise self.engine.lost()
        if broken:
            self._renew()

    def _renew(self) -> None:
        # Every task of a broken pool fails; those still in flight are tried again.
        for future, task in self.running.items():
            future.cancel()
            self.retry.append(task)
        self.running.clear()
        self.engine.renew()
