"""Work done on the other core: a function's bytes made in a forked child process.

cairo's drawing is a Python loop of short calls, so two threads draw no faster than one; two
processes do. A fork shares the parent's memory as it was (the painting needs no copying) and
starts in about a millisecond. The child sends its bytes back through a pipe and ends with
``os._exit``, running nothing of the parent's (no ``atexit``, no buffered output flushed).

A fork is made only where it is safe and pays: on Linux, with two or more cores free to this
process, from a process whose only Python thread is the main one (a server's or a scheduler's
threads could hold locks the child would then wait on forever). Elsewhere, and when the
child fails, the work is done here when its result is asked for: the bytes are the same either
way, and an error is the one the work raises here.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import warnings
from collections.abc import Callable


def can_fork() -> bool:
    """Whether :class:`Forked` would make its bytes in a child process here."""
    return (sys.platform == "linux" and threading.active_count() == 1
            and threading.current_thread() is threading.main_thread()
            and len(os.sched_getaffinity(0)) >= 2)


class Forked:
    """The bytes ``work()`` returns, made in a child process started at once (see the module's
    notes), or here by :meth:`result` where no child could make them."""

    def __init__(self, work: Callable[[], bytes]) -> None:
        self._work = work
        self._child: tuple[int, int] | None = None
        if can_fork():
            self._child = self._start(work)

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
        os.close(read)
        _, status = os.waitpid(pid, 0)
        return data if status == 0 else self._work()

    def cancel(self) -> None:
        """End the child, if any, unread (its parent's work failed)."""
        if self._child is not None:
            pid, read = self._child
            self._child = None
            os.kill(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            os.close(read)
