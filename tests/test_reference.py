"""Each layer's reference: blur of sigma = f_sigma R, luminance gradients, colour distances."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.ndimage import correlate1d
from scipy.stats import norm
from skimage.color import rgb2luv
from skimage.filters import gaussian

from painterly_vec.algorithm.reference import (
    author_taps,
    blur_sigma,
    build_reference,
    distance,
    luminance_gradient,
    smooth,
    to_features,
)
from painterly_vec.style import Style, load_style


def step_image(width: int = 160) -> np.ndarray:
    image = np.zeros((8, width, 3), dtype=np.uint8)
    image[:, width // 2 :] = 255
    return image


def blurred_step(x: np.ndarray, sigma: float) -> np.ndarray:
    """A 0..255 step between pixels 79 and 80 blurred by a Gaussian of ``sigma``."""
    return 255 * norm.cdf((x - 79.5) / sigma)


@pytest.mark.parametrize("blur", [0.5, 1.0])
@pytest.mark.parametrize("radius", [8.0, 4.0, 2.0])
def test_blur_sigma_is_blur_factor_times_radius(radius, blur):
    style = Style(blur=blur, blur_kernel="text")
    reference = build_reference(step_image(), radius, style)
    assert blur_sigma(radius, style) == pytest.approx(blur * radius)
    row, x = reference.image[4, :, 0].astype(float), np.arange(160)
    assert np.abs(row - blurred_step(x, blur * radius)).max() < 2.5
    for wrong in (0.9, 1.1):  # the check tells sigma from 10% more or less
        assert np.abs(row - blurred_step(x, wrong * blur * radius)).max() > 2.5


def test_blur_matches_scikit_image_gaussian(astronaut):
    for radius in load_style("impressionist").radii:
        expected = gaussian(astronaut.astype(np.float64), sigma=0.5 * radius, mode="reflect",
                            truncate=4.0, channel_axis=-1, preserve_range=True)
        assert np.abs(smooth(astronaut, 0.5 * radius) - expected).max() < 0.01
        reference = build_reference(astronaut, radius, Style(blur=0.5, blur_kernel="text"))
        assert np.abs(reference.image - expected).max() <= 0.5 + 0.01  # rounded to uint8


@pytest.mark.parametrize(("radius", "length"), [(8.0, 5), (4.0, 3), (16.0, 10), (32.0, 21)])
def test_author_kernel_has_the_authors_length_and_taps(radius, length):
    taps = author_taps(radius, 0.5)
    std = 0.5 * radius / 6
    assert len(taps) == length == max(3, int(8 * std))
    expected = np.exp(-((np.arange(length) - length // 2) ** 2) / (2 * np.pi * std**2))
    np.testing.assert_allclose(taps, expected / expected.sum(), rtol=1e-6)
    # The effective sigma is sqrt(pi) * std, about 0.148 R at f_sigma = 0.5.
    assert blur_sigma(radius, Style(blur=0.5)) == pytest.approx(0.1477 * radius, rel=1e-3)


def test_author_blur_is_the_kernel_applied_along_both_axes(astronaut):
    taps = author_taps(8.0, 0.5)
    expected = astronaut.astype(np.float64)
    for axis in (0, 1):
        expected = correlate1d(expected, taps, axis=axis, mode="reflect")
    reference = build_reference(astronaut, 8.0, Style(blur=0.5))
    assert np.abs(reference.image - expected).max() <= 0.5 + 0.01


def test_author_blur_leaves_the_smallest_brush_unblurred(astronaut):
    # At R = 2 the 3-tap kernel's end tap is under 0.01: the author keeps the image as is.
    assert author_taps(2.0, 0.5) is None and author_taps(4.0, 0.5) is not None
    assert blur_sigma(2.0, Style(blur=0.5)) == 0.0
    np.testing.assert_array_equal(build_reference(astronaut, 2.0, Style(blur=0.5)).image,
                                  astronaut)


def test_zero_blur_keeps_the_source():
    image = np.random.default_rng(0).integers(0, 256, (20, 30, 3), dtype=np.uint8)
    reference = build_reference(image, 4.0, Style(blur=0.0))
    np.testing.assert_array_equal(reference.image, image)


@pytest.mark.parametrize(("channel", "weight"), [(0, 0.30), (1, 0.59), (2, 0.11)])
def test_gradient_is_sobel_of_luminance_030_059_011(channel, weight):
    image = np.zeros((16, 16, 3), dtype=np.uint8)
    image[..., channel] = 5 * np.arange(16)[None, :]  # slope 5 in x
    gx, gy = build_reference(image, 4.0, Style(blur=0.0)).gradient[:, 8, 8]
    assert gx == pytest.approx(8 * 5.0 * weight, rel=1e-5)  # the 3 x 3 Sobel of slope s is 8 s
    assert gy == pytest.approx(0.0, abs=1e-5)


def test_gradient_points_up_the_luminance_in_y():
    luminance = (3.0 * np.arange(16)[:, None] * np.ones(16)).astype(np.float32)
    gx, gy = luminance_gradient(luminance)[:, 8, 8]
    assert gy == pytest.approx(24.0, rel=1e-5)
    assert gx == pytest.approx(0.0, abs=1e-5)


def test_rgb_distance_is_euclidean_on_0_255():
    a = np.array([[10, 20, 30]], dtype=np.float32)
    b = np.array([[13, 24, 30]], dtype=np.float32)
    assert distance(to_features(a, "rgb"), to_features(b, "rgb"))[0] == pytest.approx(5.0)


def test_luv_distance_is_cie_luv_with_l_on_0_255():
    colours = np.array([[255, 255, 255], [0, 0, 0], [200, 30, 40], [20, 180, 90],
                        [90, 90, 200]], dtype=np.uint8)
    features = to_features(colours[None].astype(np.float32), "luv")[0]
    expected = rgb2luv(colours[None])[0] * 2.55
    np.testing.assert_allclose(features, expected, atol=0.1)
    luv = distance(features[2], features[3])
    assert luv == pytest.approx(np.linalg.norm(expected[2] - expected[3]), rel=1e-3)
    assert luv != pytest.approx(distance(colours[2], colours[3]), rel=0.05)


def test_luv_reference_carries_luv_features(astronaut):
    reference = build_reference(astronaut, 4.0, Style(distance="luv"))
    assert reference.distance == "luv"
    np.testing.assert_allclose(reference.features, to_features(reference.image, "luv"))
    assert not np.allclose(reference.features, reference.image)


def noisy_step(noise: int = 6) -> np.ndarray:
    image = np.full((48, 96, 3), 40, dtype=np.int64)
    image[:, 48:] = 210
    rng = np.random.default_rng(0)
    return np.clip(image + rng.integers(-noise, noise + 1, image.shape), 0, 255).astype(np.uint8)


def edge_width(smoothed: np.ndarray) -> int:
    """Pixels across the middle row that lie between 10% and 90% of the step."""
    row = smoothed[24, :, 0]
    return int(np.count_nonzero((row > 40 + 17) & (row < 210 - 17)))


@pytest.mark.parametrize("sigma", [1.0, 2.0, 4.0])
def test_diffusion_keeps_a_strong_edge_sharper_than_gaussian(sigma):
    image = noisy_step()
    assert edge_width(smooth(image, sigma, "diffusion")) < edge_width(smooth(image, sigma))
    assert edge_width(smooth(image, sigma, "diffusion")) <= 2


@pytest.mark.parametrize("sigma", [2.0, 4.0])
def test_diffusion_smooths_weak_texture(sigma):
    image = noisy_step()
    smoothed = smooth(image, sigma, "diffusion")
    flat = np.s_[8:-8, 8:40]
    assert smoothed[flat].std() < 0.5 * image[flat].astype(float).std()
    assert abs(smoothed[flat].mean() - image[flat].mean()) < 2


@pytest.mark.parametrize("sigma", [1.0, 4.0])
def test_diffusion_leaves_a_flat_image_flat(sigma):
    image = np.full((30, 40, 3), 100, dtype=np.uint8)
    np.testing.assert_array_equal(smooth(image, sigma, "diffusion"), image)


def test_diffusion_stays_close_to_the_photo(astronaut):
    for sigma in (1.0, 2.0, 4.0):
        smoothed = smooth(astronaut, sigma, "diffusion")
        blurred = smooth(astronaut, sigma)
        assert np.abs(smoothed - astronaut).mean() < np.abs(blurred - astronaut).mean() + 5
        assert smoothed.min() >= astronaut.min() and smoothed.max() <= astronaut.max()


def test_luv_distance_paints_and_plans_differently(astronaut):
    import painterly_vec as pv
    from painterly_vec.algorithm.quality import coverage

    style = pv.load_style("impressionist")
    luv = pv.paint(astronaut, style.with_overrides({"distance": "luv"}))
    rgb = pv.paint(astronaut, style)
    assert coverage(pv.Painting(luv.width, luv.height, luv.canvas, luv.layers[:1])) == 1.0
    assert [len(layer) for layer in luv.layers] != [len(layer) for layer in rgb.layers]
