"""The PNG's render in two bands of rows, the bottom one drawn in a forked child process."""

from __future__ import annotations

import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.algorithm.settings import PaintSettings
from painterly_vec.base.forked import Fed, Forked, can_fork
from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.export.pipeline import Photo, paint_photo
from painterly_vec.strokes.core import CoreCanvas
from painterly_vec.strokes.raster import band_rows, render_rows

from .conftest import small_photo


@pytest.fixture(scope="module")
def painting() -> pv.Painting:
    return pv.paint(small_photo("astronaut", 160), "impressionist", seed=0)


def whole_canvas(painting: pv.Painting, scale: float) -> np.ndarray:
    canvas = CoreCanvas(painting.width, painting.height, scale=scale,
                        background=painting.canvas)
    for layer in painting.layers:
        canvas.draw_layer(layer)
    return canvas.to_rgb()


@pytest.mark.parametrize("scale", [1.0, 0.37, 2.5])
def test_the_bands_are_the_bytes_of_the_whole_render(painting, scale):
    whole = whole_canvas(painting, scale)
    bands = painting.render(scale=scale)
    assert bands.shape == whole.shape and np.array_equal(bands, whole)


def test_a_band_draws_only_the_strokes_that_reach_it_and_the_same_pixels(painting):
    height = round(painting.height * 2.0)
    for rows in band_rows(height):
        canvas = CoreCanvas(painting.width, painting.height, scale=2.0, rows=rows,
                            background=painting.canvas)
        for layer in painting.layers:
            canvas.draw_layer(layer)  # every stroke, culled by the core alone
        assert np.array_equal(render_rows(painting, rows, scale=2.0), canvas.to_rgb())


@pytest.mark.parametrize("height", [1, 2, 3, 17])
def test_thin_images_split_into_bands_that_cover_every_row(height):
    (top_start, split), (split_again, stop) = band_rows(height)
    assert top_start == 0 and split == split_again and stop == height
    flat = pv.paint(np.full((2 * height, 10, 3), 120, np.uint8), "impressionist", seed=0)
    assert flat.render(scale=0.5).shape == (height, 5, 3)


def test_a_forked_child_makes_the_bytes_in_another_process():
    if not can_fork():
        pytest.skip("this process cannot fork here (one core, or other threads)")
    parent = os.getpid()
    assert Forked(lambda: str(os.getpid()).encode()).result() != str(parent).encode()


def test_a_failed_child_is_made_up_here_and_its_error_raised_here():
    calls = []

    def work() -> bytes:
        calls.append(os.getpid())
        if os.getpid() != parent:
            os._exit(3)  # the child dies without its bytes
        return b"made here"

    parent = os.getpid()
    assert Forked(work).result() == b"made here" and calls[-1] == parent

    def failing() -> bytes:
        raise ValueError("no such page")

    with pytest.raises(ValueError, match="no such page"):
        Forked(failing).result()


def test_no_fork_beside_other_threads_and_a_cancelled_child_ends():
    stop = threading.Event()
    thread = threading.Thread(target=stop.wait)
    thread.start()
    try:
        assert not can_fork()
        assert Forked(lambda: str(os.getpid()).encode()).result() == str(os.getpid()).encode()
    finally:
        stop.set()
        thread.join()
    forked = Forked(lambda: b"x" * (1 << 22))  # more than a pipe holds: the child waits
    forked.cancel()
    assert forked.result() == b"x" * (1 << 22)  # asked again: made here


def test_the_png_is_the_same_bytes_on_one_core_and_two(tmp_path):
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("one core: nothing to compare")
    pngs = []
    for cores in ("0", "0,1"):
        target = tmp_path / f"{cores}.png"
        subprocess.run(["taskset", "-c", cores, sys.executable, "-m", "painterly_vec", "paint",
                        "--example", "astronaut", "-o", str(tmp_path / "a.svg"), "--png",
                        str(target), "-q"], check=True)
        pngs.append(target.read_bytes())
    assert pngs[0] == pngs[1]


@pytest.fixture
def children(monkeypatch) -> list[int]:
    """The pids of the children this test's code forks (other tests' children, in the same
    worker process, are not this test's to count)."""
    forked: list[int] = []
    fork = os.fork

    def recorded() -> int:
        pid = fork()
        if pid:
            forked.append(pid)
        return pid

    monkeypatch.setattr(os, "fork", recorded)
    return forked


def gone(pid: int) -> bool:
    """Whether ``pid`` is no child of this process any more: ended and reaped."""
    try:
        os.waitpid(pid, os.WNOHANG)
    except ChildProcessError:
        return True
    return False


def test_an_error_before_the_png_leaves_no_child(painting, monkeypatch, children):
    export = Export.prepare(OutputOptions.parse(), painting.width, painting.height)

    def broken(*args, **kwargs):
        raise OSError("disk gone")

    monkeypatch.setattr(Export, "svg_text", broken)
    forks = can_fork()
    with pytest.raises(OSError, match="disk gone"):
        export.encode(painting, ("svg", "png"))
    assert len(children) == forks
    assert all(gone(pid) for pid in children)  # no child left, finished or not


def test_an_interrupted_wait_ends_the_child(children):
    if not can_fork():
        pytest.skip("this process cannot fork here (one core, or other threads)")
    import time

    from .limited import within

    forked = Forked(lambda: (time.sleep(30), b"late")[1])
    with pytest.raises(AssertionError, match="longer than"), within(0.3):
        forked.result()
    assert len(children) == 1 and gone(children[0])  # killed and reaped


def joined(items) -> bytes:
    return b"|".join(bytes(item) for item in items) + b" from " + str(os.getpid()).encode()


def test_a_fed_child_takes_the_items_in_their_order_as_they_come(children):
    parent, forks = str(os.getpid()).encode(), can_fork()
    fed = Fed(joined)
    for item in (b"a", b"bc", bytearray(b"d")):
        fed.send(item)
    made = fed.result()
    assert made.startswith(b"a|bc|d from ")
    assert made.endswith(parent) != forks and len(children) == forks
    assert all(gone(pid) for pid in children)


def test_the_parent_does_not_wait_on_a_busy_fed_child():
    if not can_fork():
        pytest.skip("this process cannot fork here (one core, or other threads)")
    import time

    from .limited import within

    def slow(items) -> bytes:
        sizes = []
        for item in items:
            time.sleep(1.5)  # busy with each item in turn
            sizes.append(len(item))
        return repr(sizes).encode()

    fed = Fed(slow)
    with within(1.0):  # two items of 4 MiB, more than a pipe holds, sent at once
        for _ in range(2):
            fed.send(b"x" * (4 << 20))
    assert fed.result() == repr([4 << 20] * 2).encode()


def test_two_fed_children_each_see_their_own_feed_end():
    from .limited import within

    first, second = Fed(joined), Fed(joined)  # the second's child inherits the first's feed
    first.send(b"one")
    second.send(b"two")
    with within(30):
        assert first.result().startswith(b"one from ")
        assert second.result().startswith(b"two from ")


def test_a_fed_child_that_dies_is_made_up_here(children):
    parent = os.getpid()

    def dies(items) -> bytes:
        if os.getpid() != parent:
            os._exit(3)
        return joined(items)

    fed = Fed(dies)
    for item in (b"a", b"b" * (1 << 20), b"c"):  # sent while the child is dying or gone
        fed.send(item)
    assert fed.result() == b"a|" + b"b" * (1 << 20) + b"|c from " + str(parent).encode()
    assert all(gone(pid) for pid in children)


def test_a_fed_child_dropped_unread_is_ended(children):
    if not can_fork():
        pytest.skip("this process cannot fork here (one core, or other threads)")
    fed = Fed(joined)
    fed.send(b"a")
    del fed
    assert len(children) == 1 and gone(children[0])


def test_a_fork_that_fails_leaves_the_work_here_and_no_pipe(monkeypatch):
    def no_fork() -> int:
        raise BlockingIOError("no process left")

    monkeypatch.setattr(os, "fork", no_fork)
    opened = len(os.listdir("/proc/self/fd")) if Path("/proc/self/fd").is_dir() else None
    fed = Fed(joined)
    fed.send(b"a")
    assert fed.result() == b"a from " + str(os.getpid()).encode()
    assert Forked(lambda: b"made").result() == b"made"
    if opened is not None:
        assert len(os.listdir("/proc/self/fd")) == opened


@pytest.mark.parametrize("work_size, strokes, page", [(None, None, {}), (100, None, {}),
                                                      (None, 900, {}),
                                                      (None, None, {"size": "50mm",
                                                                    "dpi": 150})])
def test_the_png_drawn_as_the_layers_come_is_the_render_of_the_painting(work_size, strokes,
                                                                        page, children):
    from painterly_vec.formats.images import encode_png

    forks = can_fork()
    photo = Photo(small_photo("astronaut", 160), "astronaut")
    settings = PaintSettings.parse("impressionist", work_size=work_size, strokes=strokes)
    painted = paint_photo(photo, settings, OutputOptions.parse(**page), png=True)
    assert painted.bands is not None and len(children) == forks
    export = painted.export
    fed = painted.encode(["png"])["png"]
    assert fed == encode_png(painted.painting.render(scale=export.png_scale), export.png_dpi)
    assert painted.encode(["png"])["png"] == fed and all(gone(pid) for pid in children)


def test_a_painting_that_fails_leaves_no_fed_child(children):
    def stop(number, layer, reference):
        if number == 2:
            raise KeyboardInterrupt

    forks = can_fork()
    with pytest.raises(KeyboardInterrupt):
        paint_photo(Photo(small_photo("astronaut", 96), "astronaut"),
                    PaintSettings.parse("impressionist"), png=True, on_layer=stop)
    assert len(children) == forks and all(gone(pid) for pid in children)


def test_a_plot_or_the_visible_strokes_start_no_png_before_painting():
    for options in (OutputOptions.parse(pens="2"), OutputOptions.parse(visible_only=True)):
        assert Export.prepare(options, 32, 24, png=True).start_png((255, 255, 255)) is None


def test_the_bands_of_a_painting_made_share_it_and_take_no_more_layers(painting, monkeypatch):
    from painterly_vec.export.png import Bands
    from painterly_vec.formats.images import encode_png

    def sent(*args, **kwargs):
        raise AssertionError("a painting already made is not sent to the child")

    monkeypatch.setattr("pickle.dumps", sent)
    bands = Bands.of(painting, 0.5, None)
    assert bands.result() == encode_png(painting.render(scale=0.5))
    with pytest.raises(ValueError, match="take no more layers"):
        bands.add(painting.layers[0])


_KILLED_PARENT = """
import os, sys, time
from painterly_vec.base.forked import Fed, Forked

def busy():
    while True:  # draws on for ever unless it dies with its parent
        time.sleep(0.01)

forked = Forked(busy)
fed = Fed(lambda items: busy())
fed.send(1)
assert forked.forked
print(forked._child[0], fed._forked._child[0], flush=True)
time.sleep(60)
"""


def _alive(pid: int) -> bool:
    """Whether ``pid`` is a process that has not ended (a zombie has ended)."""
    try:
        with open(f"/proc/{pid}/stat") as stat:
            return stat.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="a parent-death signal")
def test_a_parent_killed_hard_takes_its_children_with_it():
    if len(os.sched_getaffinity(0)) < 2:
        pytest.skip("this process cannot fork here (one core)")
    import signal
    import time

    from .limited import within

    children: list[int] = []
    parent = subprocess.Popen([sys.executable, "-c", _KILLED_PARENT], stdout=subprocess.PIPE,
                              text=True)
    try:
        children += [int(pid) for pid in parent.stdout.readline().split()]
        assert len(children) == 2 and all(_alive(pid) for pid in children)
        parent.send_signal(signal.SIGKILL)
        parent.wait()
        with within(2):
            while any(_alive(pid) for pid in children):
                time.sleep(0.02)
    finally:
        parent.kill()
        parent.wait()
        for pid in children:
            if _alive(pid):  # a child left behind: not this machine's to keep
                os.kill(pid, signal.SIGKILL)
