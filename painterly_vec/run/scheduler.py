"""Checking that a scheduler address names a Dask scheduler, in bounded time, before a
``distributed.Client`` is made for it.

A client connects, then waits without limit for the other end's first message and allocates
whatever size its first eight bytes claim: a silent listener hangs it, an HTTP server or any
other program makes it ask for exabytes. A Dask scheduler speaks first on every connection
(its handshake, a small message), so reading that, with a deadline and a size limit, tells a
scheduler from anything else without sending a byte.
"""

from __future__ import annotations

import socket
import ssl
import struct
import time
from typing import Any

from ..errors import OptionError, Setting

# How long a scheduler may take to be reached and to say what it is.
PROBE_SECONDS = 15.0
# A scheduler's handshake is a few hundred bytes; a first message claiming more is not one.
HANDSHAKE_MAX_BYTES = 1 << 16
_LENGTH = struct.Struct("Q")  # Dask's frame length: eight bytes, in the machine's order


def check_scheduler(address: str, seconds: float | None = None) -> None:
    """:class:`OptionError` (naming ``scheduler``) unless a Dask scheduler answers at
    ``address`` within ``seconds`` (default :data:`PROBE_SECONDS`)."""
    seconds = PROBE_SECONDS if seconds is None else seconds
    scheme, host, port = _parse(address)
    context = _tls_context(address) if scheme == "tls" else None
    deadline = time.monotonic() + seconds
    try:
        with _connect(host, port, context, deadline) as connection:
            handshake = _read_handshake(connection, deadline)
    except TimeoutError:
        problem = f"did not answer as a Dask scheduler within {seconds:g} s"
    except ssl.SSLError as error:
        problem = f"did not answer as a TLS Dask scheduler: {error.reason}"
    except OSError as error:
        problem = f"cannot be reached: {error.strerror or error}"
    else:
        if _is_handshake(handshake):
            return
        problem = "answered, but not as a Dask scheduler"
    raise _refusal(address, problem)


def _refusal(address: str, problem: str) -> OptionError:
    return OptionError(Setting("scheduler"), f" {address} {problem}")


def _parse(address: str) -> tuple[str, str, int]:
    from distributed.comm.addressing import parse_address, parse_host_port

    try:
        scheme, location = parse_address(address)
        if scheme not in ("tcp", "tls"):
            raise ValueError(f"its scheme {scheme!r} is not tcp:// or tls://")
        host, port = parse_host_port(location)
    except ValueError as error:
        raise _refusal(address, f"is not a scheduler address ({error}); give one as "
                                "tcp://HOST:PORT") from None
    return scheme, host, int(port)


def _tls_context(address: str) -> ssl.SSLContext:
    """The client's TLS settings from Dask's configuration, which a tls:// address needs."""
    from distributed import Security

    context = Security().get_connection_args("client").get("ssl_context")
    if not isinstance(context, ssl.SSLContext):
        raise _refusal(address, "needs Dask's TLS settings (distributed.comm.tls: ca-file, "
                                "client cert and key), and none are set")
    return context


def _remaining(deadline: float) -> float:
    left = deadline - time.monotonic()
    if left <= 0:
        raise TimeoutError
    return left


def _connect(host: str, port: int, context: ssl.SSLContext | None,
             deadline: float) -> socket.socket:
    connection = socket.create_connection((host, port), timeout=_remaining(deadline))
    if context is None:
        return connection
    try:
        connection.settimeout(_remaining(deadline))
        return context.wrap_socket(connection,
                                   server_hostname=host if context.check_hostname else None)
    except BaseException:
        connection.close()
        raise


def _read_exactly(connection: socket.socket, count: int, deadline: float) -> bytes | None:
    """``count`` bytes, or None when the other end closes first."""
    data = bytearray()
    while len(data) < count:
        connection.settimeout(_remaining(deadline))
        chunk = connection.recv(count - len(data))  # socket.timeout is TimeoutError
        if not chunk:
            return None
        data += chunk
    return bytes(data)


def _read_handshake(connection: socket.socket, deadline: float) -> bytes | None:
    """The first message's bytes, or None when the answer cannot be one (closed, too big)."""
    head = _read_exactly(connection, _LENGTH.size, deadline)
    if head is None:
        return None
    (length,) = _LENGTH.unpack(head)
    if length > HANDSHAKE_MAX_BYTES:
        return None
    return _read_exactly(connection, length, deadline)


def _is_handshake(data: bytes | None) -> bool:
    if data is None:
        return False
    from distributed.protocol import loads
    from distributed.protocol.utils import unpack_frames

    try:
        message: Any = loads(unpack_frames(data), deserialize=False)
    except Exception:  # whatever the bytes were, they were not Dask's
        return False
    return isinstance(message, dict) and "compression" in message
