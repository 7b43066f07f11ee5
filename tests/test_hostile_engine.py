"""Hostile engines: scheduler addresses that name something else, a scheduler that goes away,
a client killed hard. Each ends in one line, in bounded time, with nothing left running."""

from __future__ import annotations

import contextlib
import http.server
import os
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
import skimage.io

from .conftest import small_photo
from .limited import _limits, within

pytest.importorskip("distributed")

PROBE_SECONDS = 1.0  # the check's deadline in these tests (15 s by default)


@contextlib.contextmanager
def serving(answer: Callable[[socket.socket], None]) -> Iterator[str]:
    """A TCP server on 127.0.0.1 calling ``answer`` on each connection; yields its address."""
    listener = socket.create_server(("127.0.0.1", 0))
    held: list[socket.socket] = []

    def accept() -> None:
        with contextlib.suppress(OSError):
            while True:
                connection, _ = listener.accept()
                held.append(connection)  # open until the test ends
                answer(connection)

    threading.Thread(target=accept, daemon=True).start()
    try:
        yield f"tcp://127.0.0.1:{listener.getsockname()[1]}"
    finally:
        listener.close()
        for connection in held:
            connection.close()


def silent(connection: socket.socket) -> None:
    pass


def random_bytes(connection: socket.socket) -> None:
    connection.sendall(os.urandom(4096))


def small_garbage(connection: socket.socket) -> None:
    """A first message of a plausible length whose bytes are not Dask's."""
    connection.sendall((40).to_bytes(8, sys.byteorder) + os.urandom(40))


@contextlib.contextmanager
def http_server() -> Iterator[str]:
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             http.server.SimpleHTTPRequestHandler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        yield f"tcp://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="module")
def photo(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("photo") / "coffee.png"
    skimage.io.imsave(path, small_photo("coffee", 32), check_contrast=False)
    return path


def start_batch(photo: Path, out: Path, scheduler: str) -> subprocess.Popen:
    """The batch command in a child whose check waits :data:`PROBE_SECONDS`; a child, so
    that what prints at its exit (a client's ``__del__``) is seen too."""
    script = ("import sys, painterly_vec.run.scheduler as s; from painterly_vec.cli import main; "
              f"s.PROBE_SECONDS = {PROBE_SECONDS}; sys.exit(main(['batch', {str(photo)!r}, "
              f"'-o', {str(out)!r}, '-q', '--scheduler', {scheduler!r}]))")
    env = os.environ | {"PYTHONPATH": str(Path(__file__).parents[1])}
    return subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True,
                            env=env)


def test_scheduler_addresses_that_are_not_schedulers_are_one_line(photo, tmp_path):
    with contextlib.ExitStack() as stack:
        addresses = {
            "silent": stack.enter_context(serving(silent)),
            "http": stack.enter_context(http_server()),
            "random": stack.enter_context(serving(random_bytes)),
            "garbage": stack.enter_context(serving(small_garbage)),
        }
        addresses |= {"tls": addresses["silent"].replace("tcp://", "tls://"),
                      "foo": "foo", "scheme": "http://127.0.0.1:1/"}
        errors = {}
        with within(30):  # all seven, side by side
            children = {name: start_batch(photo, tmp_path / name, address)
                        for name, address in addresses.items()}
            for name, child in children.items():
                try:
                    errors[name] = child.communicate(timeout=60)[1]
                finally:
                    child.kill()
                assert child.returncode == 2, (name, errors[name])
    expected = {"silent": "did not answer as a Dask scheduler within 1 s",
                "http": "did not answer as a Dask scheduler within 1 s",
                "random": "answered, but not as a Dask scheduler",
                "garbage": "answered, but not as a Dask scheduler",
                "tls": "needs Dask's TLS settings",
                "foo": "is not a scheduler address (missing port number",
                "scheme": "its scheme 'http' is not tcp:// or tls://"}
    for name, words in expected.items():
        err = errors[name]
        assert err.count("\n") == 1 and "Traceback" not in err, (name, err)
        assert err.startswith(f"painterly-vec: error: --scheduler {addresses[name]} "), err
        assert words in err, (name, err)


def test_a_scheduler_address_is_checked_before_a_client_is_made():
    from painterly_vec.errors import OptionError
    from painterly_vec.run.engine import Engine
    from painterly_vec.run.scheduler import check_scheduler

    with serving(silent) as address:
        with within(3), pytest.raises(OptionError, match="within 0.5 s") as caught:
            check_scheduler(address, seconds=0.5)
        assert caught.value.options == ("scheduler",)
    with serving(random_bytes) as address, pytest.raises(OptionError, match="answered, but"):
        Engine(scheduler=address)


@pytest.fixture(scope="module")
def photos(tmp_path_factory) -> Path:
    """Twelve small photos: enough work that a batch is still running after its first."""
    folder = tmp_path_factory.mktemp("photos")
    for n in range(12):
        photo = small_photo(("astronaut", "chelsea", "coffee", "rocket")[n % 4], 128)
        skimage.io.imsave(folder / f"{n:02d}.png", photo[:, ::-1] // (1 + n // 4),
                          check_contrast=False)
    return folder


def batch_command(*argv: str) -> list[str]:
    script = f"import sys; from painterly_vec.cli import main; sys.exit(main({list(argv)!r}))"
    return [sys.executable, "-c", script]


def wait_for_svg(folder: Path, child: subprocess.Popen, seconds: float = 60) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline and child.poll() is None:
        if folder.is_dir() and any(p.suffix == ".svg" for p in folder.iterdir()):
            return
        time.sleep(0.02)
    raise AssertionError("the batch wrote no SVG")


def test_a_scheduler_closed_mid_batch_is_one_line_and_a_summary(photos, tmp_path):
    import dask
    import distributed

    out = tmp_path / "out"
    env = os.environ | {"PYTHONPATH": str(Path(__file__).parents[1])}
    # Closing a cluster whose scheduler is gone waits out the connect timeout (30 s).
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}), \
            distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                     protocol="tcp", host="127.0.0.1",
                                     dashboard_address="127.0.0.1:0") as cluster:
        address = cluster.scheduler_address
        child = subprocess.Popen(batch_command("batch", str(photos), "-o", str(out),
                                               "--scheduler", address),
                                 stderr=subprocess.PIPE, text=True, env=env)
        try:
            wait_for_svg(out, child)
            cluster.sync(cluster.scheduler.close)
            err = child.communicate(timeout=60)[1]
        finally:
            child.kill()
    assert child.returncode == 1, err
    assert "Traceback" not in err and err.count("\n") == 2, err
    lost, summary = err.splitlines()
    painted = sorted(out.iterdir())
    assert 0 < len(painted) < 12
    assert lost.startswith(f"painterly-vec: error: the Dask scheduler {address} went away")
    assert f"; {12 - len(painted)} images not painted" in lost
    assert f"batch: {len(painted)} painted, 0 skipped (outputs exist), 0 failed" in summary
    for path in painted:
        assert path.read_bytes().rstrip().endswith(b"</svg>")


def test_an_executor_that_cancels_its_tasks_is_reported_as_lost():
    from concurrent.futures import ThreadPoolExecutor

    from painterly_vec.run.engine import Engine, EngineLost

    with ThreadPoolExecutor(1) as pool:
        def shut(value: int) -> int:  # the caller's pool shut down while tasks wait
            time.sleep(0.1)  # the next task is submitted by then
            pool.shutdown(wait=False, cancel_futures=True)
            return value

        outcomes = []
        with pytest.raises(EngineLost, match="executor cancelled its tasks"):
            outcomes.extend(Engine(executor=pool).run(shut, [(n, (n,)) for n in range(4)]))
    assert [o.result for o in outcomes] == [0]


def child_processes(pid: int) -> list[int]:
    """The processes ``pid`` started (Linux's /proc lists each thread's children)."""
    found: list[int] = []
    with contextlib.suppress(FileNotFoundError):
        for thread in os.listdir(f"/proc/{pid}/task"):
            with contextlib.suppress(FileNotFoundError):
                text = Path(f"/proc/{pid}/task/{thread}/children").read_text()
                found += [int(child) for child in text.split()]
    return found


def descendants(pid: int) -> list[int]:
    found, todo = [], [pid]
    while todo:
        children = child_processes(todo.pop())
        found += children
        todo += children
    return found


def running(pid: int) -> bool:
    """Whether ``pid`` is a process that is not a zombie (one nobody reaped has ended)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rpartition(")")[2].split()[0]
    except (FileNotFoundError, IndexError):
        return False
    return state != "Z"


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="lists processes in /proc")
def test_a_client_killed_hard_leaves_no_process_behind(photos, tmp_path):
    """Nor its temporary folder (the fork server's socket's, pymp-...), which it left."""
    # Short: a socket's path in it must fit a socket's address, or the pool is not forked.
    temporary = Path(tempfile.mkdtemp(prefix="pv-"))
    env = os.environ | {"PYTHONPATH": str(Path(__file__).parents[1]), "TMPDIR": str(temporary)}
    errors = tmp_path / "stderr.txt"
    with errors.open("wb") as stderr:
        client = subprocess.Popen(batch_command("batch", str(photos), "-o",
                                                str(tmp_path / "out"), "--workers", "2", "-q"),
                                  stderr=stderr, env=env, preexec_fn=_limits)
    try:
        # Its fork server, resource tracker and two workers (the fork server's children).
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and client.poll() is None:
            started = descendants(client.pid)
            if sum(len(child_processes(p)) for p in started) >= 2:
                break
            time.sleep(0.02)
        else:
            raise AssertionError(f"the batch started no workers (exit {client.poll()}): "
                                 f"{errors.read_text(errors='replace')[-2000:]}")
        # Again, now that the workers are there: they may have come after the last snapshot.
        started = descendants(client.pid)
        assert len(started) >= 4, started
        assert any(temporary.iterdir())  # the fork server's folder is made there
        os.kill(client.pid, signal.SIGKILL)
        client.wait(timeout=10)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(running(p) for p in started):
            time.sleep(0.05)
        left = {p: Path(f"/proc/{p}/cmdline").read_bytes()[:100] for p in started
                if running(p)}
        while time.monotonic() < deadline and any(temporary.iterdir()):
            time.sleep(0.05)
    finally:
        client.kill()
        for pid in descendants(client.pid):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
    for pid in left:
        with contextlib.suppress(ProcessLookupError):
            os.kill(pid, signal.SIGKILL)
    assert not left, left
    assert not list(temporary.iterdir())
    temporary.rmdir()


def test_a_batch_on_workers_runs_from_a_temporary_folder_of_a_long_path(photos, tmp_path):
    """The fork server's socket would not fit a socket's address there: fresh interpreters."""
    temporary = tmp_path / ("t" * 100)
    temporary.mkdir()
    env = os.environ | {"PYTHONPATH": str(Path(__file__).parents[1]), "TMPDIR": str(temporary)}
    done = subprocess.run(batch_command("batch", str(photos), "-o", str(tmp_path / "out"),
                                        "--workers", "2", "-q"),
                          capture_output=True, text=True, env=env, preexec_fn=_limits,
                          timeout=300, check=False)
    assert done.returncode == 0, done.stderr
    assert len(list((tmp_path / "out").glob("*.svg"))) == 12
