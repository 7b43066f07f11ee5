"""Request bodies as the studio receives them: refused by their declared length, counted as
they come, given up when they stall, and spooled to a temporary file (in memory up to
:data:`SPOOL_MEMORY`), so that a slow sender holds a socket and a file, never a photo's
decoder: the decoder's slot is taken once a whole body is here.
"""

from __future__ import annotations

import asyncio
import contextlib
import tempfile
from collections.abc import AsyncIterator
from typing import IO

from starlette.requests import ClientDisconnect, Request

from ..errors import InputError

# A body must keep coming: within UPLOAD_GRACE seconds, then at MIN_UPLOAD_RATE bytes a second
# on average and never silent for UPLOAD_GRACE seconds, or it is refused (408).
UPLOAD_GRACE = 10.0
MIN_UPLOAD_RATE = 32 * 1024
SPOOL_MEMORY = 1 << 20  # a body's bytes held in memory; beyond, it goes to a temporary file


class TooLarge(InputError):
    """An upload larger than its budget."""


class TooSlow(InputError):
    """An upload whose body stalled or came too slowly."""


class Busy(InputError):
    """Every slot for this kind of work is taken: try again in a moment (503)."""


class NoRoom(InputError):
    """An upload that the temporary folder has no room for (507)."""


class Arriving:
    """The bytes of the bodies arriving at once, within ``most`` altogether: what the
    temporary files of many slow uploads may hold on disk."""

    def __init__(self, most: int) -> None:
        self.most = most
        self.bytes = 0

    def take(self, size: int) -> None:
        """Count ``size`` more bytes, or :class:`Busy` if they would pass the bound."""
        if self.bytes + size > self.most:
            raise Busy(f"the studio is receiving {self.bytes:,} bytes of other uploads now; "
                       "try again in a moment")
        self.bytes += size

    def give(self, size: int) -> None:
        self.bytes -= size


@contextlib.asynccontextmanager
async def received(request: Request, most: int, what: str, arriving: Arriving | None = None
                   ) -> AsyncIterator[IO[bytes]]:
    """The request's body in a temporary file (read from its start, gone after), refused by
    its declared length before any of it is read, counted as it comes (a body sent in chunks
    declares none) within ``most`` (and ``arriving``, while it arrives), and given up
    (:class:`TooSlow`) once it falls behind :data:`MIN_UPLOAD_RATE` after
    :data:`UPLOAD_GRACE` seconds or is silent for as long."""
    declared = request.headers.get("content-length", "")
    if declared.isdigit() and int(declared) > most:
        raise TooLarge(f"{what} is {int(declared):,} bytes, more than the limit of {most:,}")
    with tempfile.SpooledTemporaryFile(max_size=SPOOL_MEMORY,
                                       prefix="painterly-upload-") as spool:
        size = 0
        try:
            async for chunk in _paced(request, what):
                if size + len(chunk) > most:
                    raise TooLarge(f"{what} is more than the limit of {most:,} bytes")
                if arriving is not None:
                    arriving.take(len(chunk))
                size += len(chunk)
                try:
                    spool.write(chunk)
                except OSError as error:  # the temporary folder full, say
                    raise NoRoom(f"the studio has no room for {what} now "
                                 f"({error.strerror or error}); try again later") from None
        finally:
            if arriving is not None:
                arriving.give(size)
        spool.seek(0)
        yield spool


async def _paced(request: Request, what: str) -> AsyncIterator[bytes]:
    """The body's chunks as they come, while they keep the pace."""
    loop = asyncio.get_running_loop()
    started = loop.time()
    size = 0
    stream = request.stream().__aiter__()
    while True:
        # Behind the pace, or silent for the grace period: a fast start buys no pause.
        due = min(started + UPLOAD_GRACE + size / MIN_UPLOAD_RATE, loop.time() + UPLOAD_GRACE)
        try:
            chunk = await asyncio.wait_for(anext(stream), max(due - loop.time(), 0.0))
        except StopAsyncIteration:
            return
        except ClientDisconnect:  # nobody hears the answer; the server says nothing
            raise TooSlow(f"{what} was broken off by the page") from None
        except TimeoutError:
            raise TooSlow(f"{what} came too slowly ({size:,} bytes in "
                          f"{loop.time() - started:.0f} s); send it again") from None
        size += len(chunk)
        yield chunk


async def read_body(request: Request, most: int, what: str) -> bytes:
    """The request's body as bytes, received as :func:`received` receives it (for the small
    bodies, which stay in memory)."""
    async with received(request, most, what) as body:
        return body.read()
