"""The PNG's render in two bands of rows, the bottom one drawn in a forked child process."""

from __future__ import annotations

import os
import subprocess
import sys
import threading

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.base.forked import Forked, can_fork
from painterly_vec.export.options import OutputOptions
from painterly_vec.export.outputs import Export
from painterly_vec.strokes.raster import CairoCanvas, band_rows, render_rows

from .conftest import small_photo


@pytest.fixture(scope="module")
def painting() -> pv.Painting:
    return pv.paint(small_photo("astronaut", 160), "impressionist", seed=0)


def whole_canvas(painting: pv.Painting, scale: float) -> np.ndarray:
    canvas = CairoCanvas(painting.width, painting.height, scale=scale,
                         background=painting.canvas)
    for layer in painting.layers:
        canvas.draw_layer(layer)
    return canvas.to_rgb()


@pytest.mark.parametrize("scale", [1.0, 0.37, 2.5])
def test_the_bands_are_the_whole_render_within_a_grey_level(painting, scale):
    whole = whole_canvas(painting, scale)
    bands = painting.render(scale=scale)
    assert bands.shape == whole.shape
    difference = np.abs(bands.astype(int) - whole)
    assert difference.max() <= 1 and (difference > 0).mean() < 1e-3


def test_a_band_draws_only_the_strokes_that_reach_it_and_the_same_pixels(painting):
    height = round(painting.height * 2.0)
    for rows in band_rows(height):
        canvas = CairoCanvas(painting.width, painting.height, scale=2.0, rows=rows,
                             background=painting.canvas)
        for layer in painting.layers:
            canvas.draw_layer(layer)  # every stroke, culled by cairo alone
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
    with pytest.raises(OSError, match="disk gone"):
        export.encode(painting, ("svg", "png"))
    assert len(children) == (1 if can_fork() else 0)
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
