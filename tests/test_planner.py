"""The grid loop of paintLayer: where a layer's strokes start."""

from __future__ import annotations

import numpy as np
import pytest

from painterly_vec.algorithm.planner import Grid, area_errors, plan_starts


def window(image: np.ndarray, centre_x: float, centre_y: float, step: int) -> np.ndarray:
    """The square of ``step`` pixels centred on the grid point (centre_x, centre_y)."""
    x0, y0 = int(centre_x) - step // 2, int(centre_y) - step // 2
    return image[max(y0, 0) : y0 + step, max(x0, 0) : x0 + step]


def grid_point_of(start: np.ndarray, step: int) -> tuple[float, float]:
    """The grid point (multiple of ``step``) whose cell holds the pixel of ``start``."""
    offset = step // 2
    return tuple(((np.floor(start) + offset) // step) * step)


@pytest.mark.parametrize(("radius", "factor", "step"),
                         [(8, 1.0, 8), (4, 1.0, 4), (4, 0.5, 2), (2, 1.5, 3), (1, 0.25, 1)])
def test_grid_step_is_grid_factor_times_radius(radius, factor, step):
    assert Grid.for_layer((40, 50), radius, factor).step == step


@pytest.mark.parametrize(("radius", "factor"), [(4, 1.0), (8, 1.0), (3, 1.0), (4, 0.5)])
def test_unpainted_canvas_gives_one_stroke_per_cell_near_its_centre(radius, factor):
    height, width = 37, 50
    difference = np.full((height, width), np.inf, dtype=np.float32)
    starts, ids = plan_starts(difference, radius, factor, threshold=1e6)
    step = round(radius * factor)
    grid_x = np.arange(0, width + step // 2, step)
    grid_y = np.arange(0, height + step // 2, step)
    assert len(starts) == len(grid_x) * len(grid_y)
    assert len(np.unique(ids)) == len(ids)
    gx, gy = np.meshgrid(grid_x, grid_y)
    expected = np.stack([np.clip(gx, 0.5, width - 0.5), np.clip(gy, 0.5, height - 0.5)], -1)
    nearest = np.abs(starts[:, None, :] - expected.reshape(1, -1, 2)).max(-1).min(-1)
    assert nearest.max() <= 0.5 + 1e-9  # within half a pixel of the grid point


def test_unpainted_canvas_puts_a_start_near_every_pixel():
    difference = np.full((30, 41), np.inf, dtype=np.float32)
    starts, _ = plan_starts(difference, 4, 1.0, threshold=0.0)
    y, x = np.mgrid[0:30, 0:41] + 0.5
    pixels = np.stack([x.ravel(), y.ravel()], axis=-1)
    chebyshev = np.abs(pixels[:, None, :] - starts[None, :, :]).max(-1).min(-1)
    assert chebyshev.max() <= 4 / 2 + 0.5
    assert np.all((starts > 0) & (starts < [41, 30]))


@pytest.mark.parametrize("step", [2, 3, 4, 5])
def test_each_start_is_its_cells_largest_difference(step):
    rng = np.random.default_rng(step)
    difference = rng.uniform(0, 100, size=(33, 29)).astype(np.float32)
    starts, _ = plan_starts(difference, step, 1.0, threshold=0.0)
    assert len(starts) > 0
    for start in starts:
        cell = window(difference, *grid_point_of(start, step), step)
        x, y = np.floor(start).astype(int)
        assert difference[y, x] == cell.max()


def test_cells_at_or_below_threshold_get_no_stroke():
    step, threshold = 4, 50.0
    difference = np.zeros((32, 32), dtype=np.float32)
    difference[6:10, 6:10] = threshold  # the cell of grid point (8, 8): mean exactly T
    difference[14:18, 14:18] = threshold + 1  # the cell of (16, 16): mean above T
    difference[22:26, 22:24] = 2 * threshold + 4  # the cell of (24, 24): half of it, mean T + 2
    difference[2:6, 22:26] = 10.0  # the cell of (24, 4): mean below T
    starts, _ = plan_starts(difference, step, 1.0, threshold)
    cells = sorted(grid_point_of(s, step) for s in starts)
    assert cells == [(16.0, 16.0), (24.0, 24.0)]


def test_one_hot_pixel_does_not_lift_a_cell_over_the_threshold_alone():
    difference = np.zeros((24, 24), dtype=np.float32)
    difference[9, 9] = 1000.0  # mean over its 4 x 4 cell: 62.5
    assert len(plan_starts(difference, 4, 1.0, threshold=70.0)[0]) == 0
    (start,), _ = plan_starts(difference, 4, 1.0, threshold=60.0)
    np.testing.assert_array_equal(start, [9.5, 9.5])


def test_area_error_is_the_cell_mean():
    difference = np.random.default_rng(0).uniform(0, 9, size=(16, 16))
    grid = Grid.for_layer(difference.shape, 4, 1.0)
    errors = area_errors(grid.cells(difference), grid.pixel_counts(difference.shape))
    np.testing.assert_allclose(errors[2, 3], difference[6:10, 10:14].mean())


def test_painted_region_gets_strokes_only_where_the_error_is():
    difference = np.zeros((40, 40), dtype=np.float32)
    difference[20:, 20:] = 120.0
    starts, _ = plan_starts(difference, 4, 1.0, threshold=100.0)
    assert len(starts) > 0
    assert np.all(starts >= 20)


def test_partly_unpainted_cell_starts_on_an_unpainted_pixel():
    difference = np.full((16, 16), 5.0, dtype=np.float32)
    difference[5, 6] = np.inf  # in the cell of grid point (8, 4)
    starts, _ = plan_starts(difference, 4, 1.0, threshold=10.0)
    np.testing.assert_array_equal(starts, [[6.5, 5.5]])


def authors_loop(difference: np.ndarray, radius: float, factor: float,
                 threshold: float) -> list[tuple[float, float]]:
    """The author's grid loop (Painter.doLayer), pixel by pixel: the starts it paints."""
    height, width = difference.shape
    step = max(int(radius * factor), 1)
    starts = []
    for y in range(0, height, step):
        for x in range(0, width, step):
            total, best, where = 0.0, 0.0, (x, y)
            for i in range(x - step // 2, x + step // 2 + 1):  # x-major, as the author's loop
                for j in range(y - step // 2, y + step // 2 + 1):
                    if 0 <= i < width and 0 <= j < height:
                        total += difference[j, i]
                        if difference[j, i] > best:
                            best, where = difference[j, i], (i, j)
            if total > threshold * step * step:
                starts.append((where[0] + 0.5, where[1] + 0.5))
    return starts


@pytest.mark.parametrize(("radius", "factor", "threshold"),
                         [(8, 1.0, 30.0), (4, 1.0, 50.0), (2, 1.0, 45.0), (4, 0.5, 30.0),
                          (3, 1.0, 50.0), (5, 0.7, 40.0)])
def test_author_cell_test_paints_where_the_authors_loop_does(radius, factor, threshold):
    # 48 x 40 with these steps: the author's cells reach the image's edges, so no cell is added.
    rng = np.random.default_rng(radius)
    difference = (rng.uniform(0, 100, size=(40, 48)) * (rng.uniform(size=(40, 48)) < 0.5))
    difference = difference.astype(np.float32)
    starts, ids = plan_starts(difference, radius, factor, threshold, "author")
    expected = authors_loop(difference, radius, factor, threshold)
    assert 0 < len(expected) < difference.size
    assert sorted(map(tuple, starts)) == sorted(expected)
    assert len(np.unique(ids)) == len(ids)


def test_author_cell_sums_its_g_plus_one_square_against_t_g_squared():
    # Step 4: the cell of grid point (8, 8) is the 5 x 5 pixels 6..10; T g^2 = 16 T.
    threshold = 25.0
    difference = np.zeros((24, 24), dtype=np.float32)
    difference[6:11, 6:11] = 16 * threshold / 25  # a sum of exactly T g^2: not painted
    assert len(plan_starts(difference, 4, 1.0, threshold, "author")[0]) == 0
    difference[10, 10] += 0.01  # now over; this pixel is shared with cells (12, 8) ... (12, 12)
    starts, _ = plan_starts(difference, 4, 1.0, threshold, "author")
    np.testing.assert_array_equal(starts, [[10.5, 10.5]])


def test_author_grid_on_bare_canvas_starts_at_its_grid_points_and_reaches_the_edges():
    difference = np.full((47, 50), np.inf, dtype=np.float32)
    starts, _ = plan_starts(difference, 8, 1.0, 100.0, "author")
    # x: 0, 8, ..., 48 (the last cell, 44..52, reaches the edge); y: 0, ..., 40, and one more
    # for rows 45 and 46, which the cell of 40 (36..44) leaves out: it starts on the last row.
    xs, ys = np.unique(starts[:, 0]), np.unique(starts[:, 1])
    np.testing.assert_array_equal(xs, np.arange(0, 50, 8) + 0.5)
    np.testing.assert_array_equal(ys, [*(np.arange(0, 41, 8) + 0.5), 46.5])
    assert len(starts) == len(xs) * len(ys)
