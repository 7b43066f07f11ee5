"""Requests from other sites are refused: a Host that is not the studio's, or an Origin that
is not the Host's own page.

A page of another site can make the browser send requests to 127.0.0.1, and through DNS
rebinding even read the answers: its own name then resolves to 127.0.0.1, so the browser
sends that name as the Host. So the Host must be a name the studio listens as (or an IP
address, which no rebinding can forge), with the studio's port, and the Origin, which browsers
send with every request a script makes but a same-origin GET, must be ``http://`` that Host.
"""

from __future__ import annotations

import ipaddress
from dataclasses import dataclass

from starlette.types import ASGIApp, Receive, Scope, Send

REFUSED = b"painterly-vec studio: a request from another site is refused\n"


@dataclass(frozen=True)
class HostRule:
    """The Host headers the studio answers: ``names`` (lower case) or any IP address, with
    ``port``."""

    names: frozenset[str]
    port: int

    def allows(self, host: str) -> bool:
        name, sep, port = host.rpartition(":")
        if not sep or port != str(self.port):
            return False
        name = name.lower()
        if name in self.names:
            return True
        try:
            ipaddress.ip_address(name.removeprefix("[").removesuffix("]"))
        except ValueError:
            return False
        return True


def host_rule(host: str, port: int) -> HostRule:
    """The rule for a studio listening on ``host``: its loopback names, ``host`` itself, and
    the machine's names when it listens on every address."""
    names = {"localhost", host.lower()}
    if host in ("0.0.0.0", "::"):
        import socket

        names |= {socket.gethostname().lower(), socket.getfqdn().lower()}
    return HostRule(frozenset(names), port)


class SameOrigin:
    """ASGI middleware: 403 for a request whose Host or Origin is not the studio's."""

    def __init__(self, app: ASGIApp, rule: HostRule) -> None:
        self.app, self.rule = app, rule

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket") and not self._allowed(scope):
            if scope["type"] == "websocket":
                await send({"type": "websocket.close", "code": 1008})
                return
            await send({"type": "http.response.start", "status": 403,
                        "headers": [(b"content-type", b"text/plain; charset=utf-8"),
                                    (b"content-length", str(len(REFUSED)).encode())]})
            await send({"type": "http.response.body", "body": REFUSED})
            return
        await self.app(scope, receive, send)

    def _allowed(self, scope: Scope) -> bool:
        headers: dict[bytes, list[bytes]] = {}
        for key, value in scope["headers"]:
            headers.setdefault(key.lower(), []).append(value)
        hosts, origins = headers.get(b"host", []), headers.get(b"origin", [])
        if len(hosts) != 1 or len(origins) > 1:
            return False
        host = hosts[0].decode("latin-1")
        if not self.rule.allows(host):
            return False
        return not origins or origins[0].decode("latin-1") == f"http://{host}"
