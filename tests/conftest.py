"""Shared fixtures: small crops of scikit-image's bundled photographs, painted once per session."""

from __future__ import annotations

import numpy as np
import pytest
import skimage.data
from skimage.transform import resize

import painterly_vec as pv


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


@pytest.fixture(scope="module")
def small(tmp_path_factory, astronaut):
    """A 64 x 64 crop of the astronaut, as a PNG file and as its pixels."""
    import cv2

    crop = np.ascontiguousarray(astronaut[20:84, 30:94])
    path = tmp_path_factory.mktemp("in") / "small.png"
    cv2.imwrite(str(path), crop[..., ::-1])
    return path, crop
