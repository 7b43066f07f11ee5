"""Work done on the other core: a function's bytes made in a forked child process.

cairo's drawing is a Python loop of short calls, so two threads draw no faster than one; two
processes do. A fork shares the parent's memory as it was (the painting needs no copying) and
starts in about a millisecond. The child sends its bytes back through a pipe and ends with
``os._exit``, running nothing of the parent's (no ``atexit``, no buffered output flushed).
A :class:`Fed` child is started before its input exists and is sent it piece by piece (a
painting's layers as they are painted), so that it works while this process goes on.

A fork is made only where it is safe and pays: on Linux, with two or more cores free to this
process, from a process whose only Python thread is the main one (a server's or a scheduler's
threads could hold locks the child would then wait on forever). Elsewhere, and when the
child fails, the work is done here when its result is asked for: the bytes are the same either
way, and an error is the one the work raises here.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import queue
import signal
import sys
import threading
import warnings
import weakref
from collections.abc import Callable, Iterator
from typing import Any, Generic, TypeVar

Item = TypeVar("Item")


def can_fork() -> bool:
    """Whether :class:`Forked` would make its bytes in a child process here."""
    return (sys.platform == "linux" and threading.active_count() == 1
            and threading.current_thread() is threading.main_thread()
            and len(os.sched_getaffinity(0)) >= 2)


class Forked:
    """The bytes ``work()`` returns, made in a child process started at once (see the module's
    notes), or here by :meth:`result` where no child could make them (by ``here()``, when
    given: what the child's work is, made in this process)."""

    def __init__(self, work: Callable[[], bytes],
                 here: Callable[[], bytes] | None = None) -> None:
        self._work = here or work
        self._child: tuple[int, int] | None = None
        if can_fork():
            self._child = self._start(work)
            # Dropped unread (its caller failed), the child is ended with it.
            self._ended = weakref.finalize(self, _end, *self._child)

    @staticmethod
    def _start(work: Callable[[], bytes]) -> tuple[int, int]:
        read, write = os.pipe()
        with warnings.catch_warnings():
            # Python 3.12 warns of native threads (OpenCV's and BLAS's idle pools): the child
            # uses neither, and glibc's allocator is reset for it at the fork.
            warnings.simplefilter("ignore", DeprecationWarning)
            pid = os.fork()
        if pid == 0:  # the child: make the bytes, send them, end without a trace
            status = 1
            try:
                os.close(read)
                data = work()
                with os.fdopen(write, "wb") as pipe:
                    pipe.write(data)
                status = 0
            finally:
                os._exit(status)
        os.close(write)
        return pid, read

    def result(self) -> bytes:
        """The bytes, from the child when it made them, otherwise made here."""
        if self._child is None:
            return self._work()
        pid, read = self._child
        try:
            with os.fdopen(read, "rb", closefd=False) as pipe:
                data = pipe.read()
        except BaseException:  # interrupted while waiting: the child goes too
            self.cancel()
            raise
        self._child = None
        self._ended.detach()
        os.close(read)
        _, status = os.waitpid(pid, 0)
        return data if status == 0 else self._work()

    def cancel(self) -> None:
        """End the child, if any, unread (its parent's work failed)."""
        if self._child is not None:
            self._child = None
            self._ended()


def _end(pid: int, read: int) -> None:
    os.kill(pid, signal.SIGKILL)
    os.waitpid(pid, 0)
    os.close(read)


_END = object()


class _Failed:
    def __init__(self, error: Exception) -> None:
        self.error = error


class Fed(Generic[Item]):
    """The bytes ``work(items)`` returns for the items given to :meth:`send` one at a time.

    A forked child is started at once and takes each item as it is sent (through a pipe,
    pickled), while this process goes on; where no child can be made, or the child fails,
    ``work`` runs here on the items when :meth:`result` is asked for. The items are held here
    too (by reference: nothing is copied), and must be sent in the order ``work`` takes them.
    """

    def __init__(self, work: Callable[[Iterator[Item]], bytes]) -> None:
        self._sent: list[Item] = []
        self._feed: Any = None
        sent = self._sent
        here = lambda: work(iter(sent))  # noqa: E731 (made here: the items kept)
        if not can_fork():
            self._forked = Forked(here)
            return
        read, write = os.pipe()

        def in_child() -> bytes:
            os.close(write)
            return work(_received(read))

        self._forked = Forked(in_child, here)
        os.close(read)
        self._feed = os.fdopen(write, "wb")

    def send(self, item: Item) -> None:
        """Give the work its next item (the child takes it while this process goes on)."""
        self._sent.append(item)
        if self._feed is not None:
            try:
                pickle.dump(item, self._feed, protocol=pickle.HIGHEST_PROTOCOL)
                self._feed.flush()
            except BrokenPipeError:  # the child ended early: the work is made here instead
                self._close_feed()

    def result(self) -> bytes:
        """The bytes of the work on every item sent."""
        self._close_feed()
        return self._forked.result()

    def cancel(self) -> None:
        """End the child, if any, unread."""
        self._close_feed()
        self._forked.cancel()

    def _close_feed(self) -> None:
        if self._feed is not None:
            feed, self._feed = self._feed, None
            with contextlib.suppress(BrokenPipeError):  # the child ended early
                feed.close()


def _received(read: int) -> Iterator[Any]:
    """The items a parent sends, read in a thread of the child's own: the parent never waits
    for the child to take an item while the child works on the one before."""
    items: queue.SimpleQueue[Any] = queue.SimpleQueue()

    def take() -> None:
        with os.fdopen(read, "rb") as pipe:
            while True:
                try:
                    items.put(pickle.load(pipe))
                except EOFError:  # the parent sent its last item
                    items.put(_END)
                    return
                except Exception as error:  # noqa: BLE001 (raised again in the work)
                    items.put(_Failed(error))
                    return

    threading.Thread(target=take, daemon=True).start()
    while (item := items.get()) is not _END:
        if isinstance(item, _Failed):  # the child fails: its work is made again here
            raise item.error
        yield item
