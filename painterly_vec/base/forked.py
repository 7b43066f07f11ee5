"""Work done on the other core: a function's bytes made in a forked child process.

cairo's drawing is a Python loop of short calls, so two threads draw no faster than one; two
processes do. A fork shares the parent's memory as it was (the painting needs no copying) and
starts in about a millisecond. The child sends its bytes back through a pipe and ends with
``os._exit``, running nothing of the parent's (no ``atexit``, no buffered output flushed),
and it dies with its parent (:func:`die_with_parent`): a parent killed hard leaves no child
drawing on.
A :class:`Fed` child is started before its input exists and is sent it piece by piece (a
painting's layers as they are painted), so that it works while this process goes on; every
child closes the other feeds it inherits, so that each child sees its own feed end.

A fork is made only where it is safe and pays: on Linux, with two or more cores free to this
process, from a process whose only Python thread is the main one (a server's or a scheduler's
threads could hold locks the child would then wait on forever). Elsewhere, when the fork
fails (no process or memory left) and when the child fails, the work is done here when its
result is asked for: the bytes are the same either way, and an error is the one the work
raises here. A child whose result is never asked for is ended with the object that holds it.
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


def die_with_parent(parent: int) -> None:
    """In a child forked by process ``parent``: be killed when it ends, however it ends.

    Linux's parent-death signal (``prctl(PR_SET_PDEATHSIG)``); a parent that ended before the
    signal was set has left this child to another parent already, so then the child ends at
    once. Elsewhere nothing is set: a child ends when the pipe it writes to has no reader.
    """
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):  # no prctl here
        return
    if os.getppid() != parent:  # the parent ended before the signal was set
        os._exit(1)


# The write ends of the feeds open in this process: a child forked later closes its copies, or
# a feed's own child would wait for an end that a sibling holds open.
_OPEN_FEEDS: set[int] = set()


class Forked:
    """The bytes ``work()`` returns, made in a child process started at once (see the module's
    notes), or here by :meth:`result` where no child could make them: by ``made_here()`` when
    given (the same work, as this process holds it), else by ``work()``."""

    def __init__(self, work: Callable[[], bytes],
                 made_here: Callable[[], bytes] | None = None) -> None:
        self._work = made_here or work
        self._child = _start(work) if can_fork() else None
        if self._child is not None:
            # Dropped unread (its caller failed), the child is ended with it.
            self._ended = weakref.finalize(self, _end, *self._child, os.getpid())

    @property
    def forked(self) -> bool:
        """Whether a child is making the bytes (False: :meth:`result` makes them here)."""
        return self._child is not None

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


def _start(work: Callable[[], bytes]) -> tuple[int, int] | None:
    """A child making ``work()``'s bytes: its pid and the pipe to read them from (None if no
    child could be made)."""
    try:
        read, write = os.pipe()
    except OSError:
        return None
    parent = os.getpid()
    try:
        with warnings.catch_warnings():
            # Python 3.12 warns of native threads (OpenCV's and BLAS's idle pools): the child
            # uses neither, and glibc's allocator is reset for it at the fork.
            warnings.simplefilter("ignore", DeprecationWarning)
            pid = os.fork()
    except OSError:  # no process or memory left for one: the work is made here
        os.close(read)
        os.close(write)
        return None
    if pid == 0:  # the child: make the bytes, send them, end without a trace
        status = 1
        try:
            die_with_parent(parent)
            for feed in _OPEN_FEEDS:
                with contextlib.suppress(OSError):
                    os.close(feed)
            os.close(read)
            data = work()
            with os.fdopen(write, "wb") as pipe:
                pipe.write(data)
            status = 0
        finally:
            os._exit(status)
    os.close(write)
    return pid, read


def _end(pid: int, read: int, owner: int) -> None:
    if os.getpid() == owner:  # not in a child that inherited the object
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        os.close(read)


class _End:
    """Sent after the last item: a feed that ends without it was cut short."""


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
        self.sent: list[Item] = []
        self._work = work
        self._forked: Forked | None = None
        self._feed = -1  # the pipe's write end while the child takes items; a plain fd, so
        # that no file object of it is left to close a reused number in a later child
        if can_fork():
            self._start()

    def _start(self) -> None:
        try:
            read, write = os.pipe()
        except OSError:
            return
        work, sent = self._work, self.sent

        def in_child() -> bytes:
            os.close(write)
            return work(_received(read))

        forked = Forked(in_child, lambda: work(iter(sent)))
        os.close(read)
        if not forked.forked:  # the fork failed: the work is made here
            os.close(write)
            return
        self._forked, self._feed = forked, write
        _OPEN_FEEDS.add(write)
        # Dropped unread, the child is ended and its feed closed.
        self._dropped = weakref.finalize(self, _drop, forked, write, os.getpid())

    def send(self, item: Item) -> None:
        """Give the work its next item (the child takes it while this process goes on)."""
        self.sent.append(item)
        self._put(item)

    def result(self) -> bytes:
        """The bytes of the work on every item sent."""
        if self._forked is None:
            return self._work(iter(self.sent))
        self._put(_End())
        self._close_feed()
        return self._forked.result()

    def cancel(self) -> None:
        """End the child, if any, unread."""
        if self._feed >= 0:
            self._feed = -1
            self._dropped()
        elif self._forked is not None:
            self._forked.cancel()

    def _put(self, item: object) -> None:
        if self._feed < 0:
            return
        data = memoryview(pickle.dumps(item, protocol=pickle.HIGHEST_PROTOCOL))
        try:
            while data:
                data = data[os.write(self._feed, data):]
        except BrokenPipeError:  # the child ended early: the work is made here instead
            self._close_feed()

    def _close_feed(self) -> None:
        if self._feed >= 0:
            self._dropped.detach()
            _close(self._feed)
            self._feed = -1


def _close(feed: int) -> None:
    _OPEN_FEEDS.discard(feed)
    os.close(feed)


def _drop(forked: Forked, feed: int, owner: int) -> None:
    """End a fed child unread and close its feed; not in a child that inherited them."""
    if os.getpid() == owner:
        forked.cancel()
        _close(feed)


def _received(read: int) -> Iterator[Any]:
    """The items a parent sends, read in a thread of the child's own: the parent never waits
    for the child to take an item while the child works on the one before."""
    items: queue.SimpleQueue[Any] = queue.SimpleQueue()

    def take() -> None:
        with os.fdopen(read, "rb") as pipe:
            while True:
                try:
                    item = pickle.load(pipe)
                except EOFError:
                    items.put(_Failed(EOFError("the feed ended before its last item")))
                    return
                except Exception as error:  # noqa: BLE001 (raised again in the work)
                    items.put(_Failed(error))
                    return
                items.put(item)
                if isinstance(item, _End):
                    return

    threading.Thread(target=take, daemon=True).start()
    while not isinstance(item := items.get(), _End):
        if isinstance(item, _Failed):  # the child fails: its work is made again here
            raise item.error
        yield item
