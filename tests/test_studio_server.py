"""The studio's server against clients that stall, abort, never read or ask too much at once,
with raw sockets: every resource a client controls is bounded, and nothing prints a
traceback."""

from __future__ import annotations

import contextlib
import json
import resource
import socket
import time
import urllib.error
import urllib.request
from concurrent.futures import ThreadPoolExecutor

import cv2
import numpy as np
import pytest
import skimage.data

from .limited import _limits
from .studio_harness import studio_server, wait_until

pytest.importorskip("uvicorn")


def address(url: str) -> tuple[str, int]:
    host, port = url.split("//")[1].rstrip("/").split(":")
    return host, int(port)


def request(url: str, data: bytes | None = None, timeout: float = 30) -> tuple[int, dict]:
    try:
        with urllib.request.urlopen(urllib.request.Request(url, data=data),
                                    timeout=timeout) as response:
            return response.status, json.loads(response.read() or b"{}")
    except urllib.error.HTTPError as error:
        return error.code, json.loads(error.read() or b"{}")


def raw(url: str, head: str, body: bytes = b"") -> socket.socket:
    """A connection that has sent ``head`` (and ``body``), left open."""
    host, port = address(url)
    sock = socket.create_connection((host, port), timeout=30)
    sock.sendall(head.encode() + body)
    return sock


def post_head(url: str, path: str, length: int) -> str:
    host, port = address(url)
    return (f"POST {path} HTTP/1.1\r\nHost: {host}:{port}\r\nContent-Length: {length}\r\n"
            "Content-Type: application/octet-stream\r\n\r\n")


def png(image: np.ndarray) -> bytes:
    return cv2.imencode(".png", image[..., ::-1])[1].tobytes()


def rss_mb(process) -> float:
    with open(f"/proc/{process.pid}/status") as status:
        line = next(line for line in status if line.startswith("VmRSS:"))
    return int(line.split()[1]) / 1024


def no_traceback(process) -> str:
    process.terminate()
    process.wait(timeout=10)
    rest = process.stderr.read()
    assert "Traceback" not in rest and "Error" not in rest.replace("Errno", ""), rest[-3000:]
    return rest


def unanswered(sock: socket.socket) -> bool:
    """Whether the server has said nothing yet on ``sock`` (nor closed it)."""
    sock.setblocking(False)
    try:
        sock.recv(1, socket.MSG_PEEK)  # an answer, or b"" when closed
    except BlockingIOError:
        return True
    finally:
        sock.setblocking(True)
    return False


@pytest.mark.slow
def test_stalled_uploads_hold_no_slot_and_a_real_upload_is_read_meanwhile():
    with studio_server() as (url, process):
        photo = png(skimage.data.chelsea()[::2, ::2])  # about 100 kB
        stalled = [raw(url, post_head(url, "/api/photo?name=slow.png", len(photo)),
                       photo[:2]) for _ in range(2)]  # a header and two bytes each
        code, answer = request(url + "api/photo?name=cat.png", photo)
        assert code == 200 and answer["width"] == 226, answer
        code, answer = request(url + "api/photo?name=cat.png", photo)  # and again
        assert code == 200, answer
        assert all(unanswered(sock) for sock in stalled)  # they still hold their sockets
        for sock in stalled:  # given up after the grace period, each with its own answer
            sock.settimeout(30)
            assert sock.recv(100).startswith(b"HTTP/1.1 408")
            sock.close()
        aborted = raw(url, post_head(url, "/api/photo?name=gone.png", len(photo)), photo[:50])
        aborted.close()  # the page went away in the middle of its upload
        time.sleep(0.5)
        assert request(url + "api/status")[0] == 200
        no_traceback(process)


def sender(url: str, head: str, body: bytes) -> socket.socket:
    """A connection that has sent ``head`` and as much of ``body`` as the server took."""
    host, port = address(url)
    sock = socket.create_connection((host, port), timeout=30)
    with contextlib.suppress(ConnectionError):  # refused (and closed) half way
        sock.sendall(head.encode() + body)
    return sock


def answer_to(sock: socket.socket) -> bytes:
    sock.settimeout(30)
    try:
        return sock.recv(4096)
    except ConnectionResetError:
        return b""
    finally:
        sock.close()


@pytest.mark.slow
def test_uploads_arriving_at_once_are_bounded_in_bytes_and_a_fast_start_buys_no_pause():
    # --max-pixels 10000: a photo's file may have 16,857,216 bytes, and the uploads arriving
    # at once 2 photos' worth. Three senders of 16 MB each that then stall pass that.
    with studio_server("--max-pixels", "10000") as (url, process):
        part = bytes(16_000_000)
        senders = [sender(url, post_head(url, f"/api/photo?name=big{n}.png",
                                         len(part) + 1000), part) for n in range(3)]
        answers = [answer_to(sock) for sock in senders]
        busy = [a for a in answers if a.startswith(b"HTTP/1.1 503")]
        assert busy and b"receiving" in busy[0] and b"try again in a moment" in busy[0], answers
        # The others sent 16 MB at once, then nothing: refused 10 s later, not after 500 s.
        assert all(a.startswith(b"HTTP/1.1 408") for a in answers if a not in busy), answers
        code, answer = request(url + "api/photo?name=cat.png", png(np.zeros((50, 50, 3),
                                                                          np.uint8)))
        assert code == 200, answer
        no_traceback(process)


def four_megabyte_files() -> None:
    _limits()
    resource.setrlimit(resource.RLIMIT_FSIZE, (4 << 20, 4 << 20))


def test_an_upload_the_temporary_folder_has_no_room_for_is_one_line():
    with studio_server(limits=four_megabyte_files) as (url, process):
        code, answer = request(url + "api/photo?name=big.png", bytes(6 << 20))
        assert code == 507 and answer["error"].startswith(
            "the studio has no room for input 'big.png' now (File too large)"), answer
        code, answer = request(url + "api/photo?name=cat.png", png(np.zeros((9, 9, 3),
                                                                          np.uint8)))
        assert code == 200, answer
        no_traceback(process)


def test_the_stream_bound_keeps_the_event_that_ends_it():
    from painterly_vec.studio.jobs import Job
    from painterly_vec.studio.server import STREAM_BYTES, Backlog

    job = Job("job", "page", None, None)  # type: ignore[arg-type]
    waiting = Backlog(job)
    big = {"type": "layer", "markup": "x" * (2 * STREAM_BYTES)}  # astronaut's third layer
    assert waiting.add(big)  # one event of any size may wait
    assert waiting.add({"type": "done", "painting": "p"})  # and its end, still unread
    assert not job.cancel.is_set()
    unread = Backlog(job)  # a page that reads nothing: past the bound, its painting cancelled
    assert unread.add(big) and not unread.add({"type": "layer", "markup": "x"})
    assert job.cancel.is_set()
    assert not unread.add({"type": "layer", "markup": ""})
    assert unread.add({"type": "cancelled"})  # which still ends its stream


@pytest.mark.slow
def test_unread_paint_streams_are_bounded_and_their_memory_returned():
    photo = cv2.resize(skimage.data.astronaut(), (2000, 2000), interpolation=cv2.INTER_CUBIC)
    with studio_server(limited=False) as (url, process):
        code, held = request(url + "api/photo?name=big.png", png(photo))
        assert code == 200, held
        settings = json.dumps({"photo": held["id"], "style": {}, "seed": 0}).encode()
        before = rss_mb(process)
        streams = []
        for n in range(24):
            body = json.dumps({**json.loads(settings), "session": f"s{n}"}).encode()
            sock = raw(url, post_head(url, "/api/paint", len(body)), body)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            streams.append(sock)  # and never read
        wait_until(lambda: len(request(url + "api/status")[1]["recent"]) >= 24
                   and request(url + "api/status")[1]["running"] == 0, timeout=240, step=1)
        peak = rss_mb(process)
        for sock in streams:
            sock.close()
        time.sleep(1)
        after = rss_mb(process)
        assert peak - before < 400, (before, peak, after)
        assert after - before < 400, (before, peak, after)
        no_traceback(process)


def four_gigabytes() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))


@pytest.mark.slow
def test_plot_estimates_at_once_are_bounded_and_never_a_500():
    with studio_server(limits=four_gigabytes) as (url, process):
        code, held = request(url + "api/example/astronaut", b"")
        assert code == 200
        settings = json.dumps({"photo": held["id"], "style": {}, "seed": 0}).encode()
        with urllib.request.urlopen(urllib.request.Request(url + "api/paint", data=settings),
                                    timeout=60) as response:
            events = [json.loads(line) for line in response.read().splitlines()]
        painting = events[-1]["painting"]
        query = "?pens=stabilo-point-88:4&size=200mm&fill_pen=0.8mm&plot_order=on"
        with ThreadPoolExecutor(4) as pool:
            answers = list(pool.map(lambda _: request(f"{url}api/plot/{painting}{query}",
                                                      timeout=120), range(4)))
        codes = sorted(code for code, _ in answers)
        assert set(codes) == {200, 503}, answers  # two made at once, the others told to wait
        assert all("try again" in answer["error"] for code, answer in answers if code == 503)
        no_traceback(process)


def test_an_empty_host_is_refused_in_one_line(capsys):
    from painterly_vec.cli import main

    assert main(["studio", "--host", "", "--no-browser", "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--host '' names no address" in err and "0.0.0.0" in err
