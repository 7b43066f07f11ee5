"""The studio: a local web app to tune a painting by eye, watch it paint and take it away.

``pip install "painterly-vec[studio]"`` brings its web stack (Starlette, served by uvicorn);
:func:`serve` runs it until interrupted.
"""

from __future__ import annotations

import errno
import ipaddress
import socket
import threading
import webbrowser
from collections.abc import Callable

from ..base.limits import DEFAULT_MAX_PIXELS
from ..errors import InputError
from ..export.pipeline import Photo

__all__ = ["is_loopback", "serve"]


def is_loopback(host: str) -> bool:
    """Whether a host is a name or address only this machine reaches.

    Parameters
    ----------
    host : str
        A name or an IPv4 or IPv6 address, as ``--host`` takes it.

    Returns
    -------
    bool
        True for ``localhost`` and the loopback addresses (127.0.0.0/8, ::1).

    Examples
    --------
    >>> is_loopback("127.0.0.1"), is_loopback("::1"), is_loopback("0.0.0.0")
    (True, True, False)
    """
    if host.lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def listen(host: str, port: int) -> socket.socket:
    """A listening socket on ``host`` and ``port`` (0: a free port);
    :class:`~painterly_vec.InputError` if it cannot be had."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(64)
    except OSError as error:
        sock.close()
        reason = error.strerror or str(error)
        if isinstance(error, socket.gaierror) or error.errno == errno.EADDRNOTAVAIL:
            raise InputError(f"cannot listen on {host!r}: {reason}") from None
        if error.errno == errno.EADDRINUSE:
            raise InputError(f"port {port} on {host} is in use; give another with --port"
                             ) from None
        raise InputError(f"port {port} on {host} cannot be opened: {reason}") from None
    return sock


def serve(*, host: str = "127.0.0.1", port: int = 8765, photo: Photo | None = None,
          open_browser: bool = True, max_pixels: int = DEFAULT_MAX_PIXELS,
          announce: Callable[[str], None] = print) -> None:
    """Serve the studio until interrupted.

    Parameters
    ----------
    host : str
        The address to listen on (loopback by default: only this machine reaches it).
    port : int
        The port (0: a free one).
    photo : Photo, optional
        The photo shown first.
    open_browser : bool
        Open the default browser at the studio's address.
    max_pixels : int
        Bounds uploads as ``paint`` bounds its input.
    announce : callable
        Given the studio's address once it listens.

    Returns
    -------
    None
        When interrupted (Ctrl-C), after the paintings under way are cancelled.

    Examples
    --------
    >>> serve(port=0, open_browser=False)  # doctest: +SKIP
    http://127.0.0.1:40123/
    """
    import uvicorn

    from .jobs import Studio
    from .safety import host_rule
    from .server import create_app

    sock = listen(host, port)
    port = sock.getsockname()[1]
    app = create_app(Studio(max_pixels), host_rule(host, port), photo)
    shown = "127.0.0.1" if host in ("0.0.0.0", "::") else host
    url = f"http://{f'[{shown}]' if ':' in shown else shown}:{port}/"
    config = uvicorn.Config(app, log_level="warning", access_log=False, lifespan="on",
                            timeout_graceful_shutdown=2)

    class Server(uvicorn.Server):
        async def startup(self, sockets: list[socket.socket] | None = None) -> None:
            await super().startup(sockets=sockets)
            if not self.should_exit:  # serving: now the address works
                announce(url)
                if open_browser:
                    threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()

    Server(config).run(sockets=[sock])
