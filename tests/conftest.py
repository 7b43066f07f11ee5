"""Shared fixtures: small crops of scikit-image's bundled photographs, painted once per session."""

from __future__ import annotations

import inspect
import os

# Each xdist worker has one core's share: BLAS and OpenCV threads of their own would only
# wait for each other (OpenBLAS spins) and slow both workers down. The outputs are the same
# bytes on any number of threads (tested), so this changes only the time.
if "PYTEST_XDIST_WORKER" in os.environ:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    os.environ.setdefault("OMP_NUM_THREADS", "1")

import cv2  # noqa: E402
import numpy as np  # noqa: E402
import pytest
import skimage.data
from skimage.transform import resize

import painterly_vec as pv

if "PYTEST_XDIST_WORKER" in os.environ:
    cv2.setNumThreads(1)


def small_photo(name: str, size: int = 128) -> np.ndarray:
    """A bundled photograph scaled to ``size`` pixels wide (fast enough for the suite)."""
    image = getattr(skimage.data, name)()
    height = round(image.shape[0] * size / image.shape[1])
    return (resize(image, (height, size), anti_aliasing=True) * 255).round().astype(np.uint8)


@pytest.fixture(scope="session")
def astronaut() -> np.ndarray:
    return small_photo("astronaut")


@pytest.fixture(scope="session")
def chelsea() -> np.ndarray:
    return small_photo("chelsea", 120)


@pytest.fixture(scope="session")
def impressionist(astronaut) -> pv.Painting:
    return pv.paint(astronaut, "impressionist", seed=0)


@pytest.fixture(scope="session")
def painted(astronaut):
    """``painted(style)``: the astronaut crop painted in ``style`` (seed 0), once per session."""
    cache: dict[str, pv.Painting] = {}

    def get(style: str) -> pv.Painting:
        if style not in cache:
            cache[style] = pv.paint(astronaut, style, seed=0)
        return cache[style]

    return get


def pytest_addoption(parser):
    parser.addoption("--update-golden", action="store_true",
                     help="rewrite tests/data/golden/ from the current outputs")


# The slow outside programs a test starts, each a marker (pyproject.toml registers them), so
# that a developer can leave them out (pytest -m "not browser and not inkscape and not dask");
# CI runs every test. Found in each test's own source and fixtures, so no test is missed.
_BROWSER_FIXTURES = {"browser", "page", "chromium"}


def pytest_collection_modifyitems(items):
    # The slow tests (several seconds each) run first, the rest in their order after them:
    # started last, one would keep a worker busy while the other has nothing left to do.
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
    for item in items:
        function = getattr(item, "function", None)
        source = inspect.getsource(function) if function is not None else ""
        params = str(getattr(getattr(item, "callspec", None), "params", ""))
        if _BROWSER_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.browser)
        if '"inkscape"' in source or "inkscape" in params:
            item.add_marker(pytest.mark.inkscape)
        if "LocalCluster" in source:
            item.add_marker(pytest.mark.dask)


@pytest.fixture(scope="module")
def small(tmp_path_factory, astronaut):
    """A 64 x 64 crop of the astronaut, as a PNG file and as its pixels."""
    import cv2

    crop = np.ascontiguousarray(astronaut[20:84, 30:94])
    path = tmp_path_factory.mktemp("in") / "small.png"
    cv2.imwrite(str(path), crop[..., ::-1])
    return path, crop
