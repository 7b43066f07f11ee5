"""The plotting order's 2-opt: its rounds of moves, and the travel it reaches on fixtures."""

from __future__ import annotations

import numpy as np
import pytest

import painterly_vec as pv
from painterly_vec.plot.paths import Paths, pen_up_travel
from painterly_vec.plot.route import plot_order
from painterly_vec.plot.two_opt import MIN_GAIN, _gains, _independent, _moves, _neighbours, two_opt

from .exporting import make_export
from .test_golden import crop


def random_route(count: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    starts = rng.uniform(0, 500, (count, 2))
    return starts, starts + rng.normal(0, 4, (count, 2))


def travel(starts, ends, order, flipped) -> float:
    s = np.where(flipped[:, None], ends[order], starts[order])
    e = np.where(flipped[:, None], starts[order], ends[order])
    return float(np.linalg.norm(s[1:] - e[:-1], axis=1).sum())


def test_two_opt_keeps_every_path_and_ends_where_no_candidate_move_gains():
    starts, ends = random_route(1500, seed=2)
    order, flipped = two_opt(starts, ends, budget=10**9)
    assert np.array_equal(np.sort(order), np.arange(1500))
    assert travel(starts, ends, order, flipped) < 0.9 * travel(starts, ends, np.arange(1500),
                                                               np.zeros(1500, bool))
    s = np.where(flipped[:, None], ends[order], starts[order])
    e = np.where(flipped[:, None], starts[order], ends[order])
    hop = np.append(np.hypot(*(s[1:] - e[:-1]).T), 0.0)
    i, j, _ = _moves(*_neighbours(starts, ends), order, flipped)
    assert len(i) and (_gains(s.T.copy(), e.T.copy(), hop, i, j) <= MIN_GAIN).all()


def test_moves_made_together_save_what_their_gains_say():
    starts, ends = random_route(400, seed=5)
    order, flipped = np.arange(400), np.zeros(400, bool)
    hop = np.append(np.hypot(*(starts[1:] - ends[:-1]).T), 0.0)
    i, j, _ = _moves(*_neighbours(starts, ends), order, flipped)
    gain = _gains(starts.T.copy(), ends.T.copy(), hop, i, j)
    moves = _independent(gain, i, j)
    assert len(moves) > 5
    # The pen-up moves each changes (i - 1 to j): apart or one inside the other, no end shared.
    for n, (a, b) in enumerate(moves):
        for c, d in moves[n + 1 :]:
            assert b < c - 1 or d < a - 1 or (a < c and d < b) or (c < a and b < d)
    assert any(a < c and d < b for a, b in moves for c, d in moves)  # some nested
    assert [b - a for a, b in moves] == sorted(b - a for a, b in moves)  # innermost first
    saved = sum(gain[(i == a) & (j == b)].max() for a, b in moves)
    take, turn = np.arange(400), np.zeros(400, bool)
    for a, b in moves:
        take[a : b + 1] = take[a : b + 1][::-1]
        turn[a : b + 1] = ~turn[a : b + 1][::-1]
    before = travel(starts, ends, order, flipped)
    assert travel(starts, ends, take, turn) == pytest.approx(before - saved, rel=1e-12)


def test_the_same_route_every_time_and_for_the_budget_a_prefix_of_the_work():
    starts, ends = random_route(800, seed=7)
    first = two_opt(starts, ends, budget=10**9)
    again = two_opt(starts.copy(), ends.copy(), budget=10**9)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))
    none = two_opt(starts, ends, budget=0)
    assert np.array_equal(none[0], np.arange(800)) and not none[1].any()


def test_the_golden_plots_travel_is_within_its_recorded_bound():
    # Recorded: 335.97 mm after the full-scan 2-opt this replaced, 321.14 mm now.
    painting = pv.paint(crop(), "impressionist", seed=3)
    export = make_export(painting.width, painting.height, size="40mm", pens="3",
                         plot_order=True, fill_pen="0.8mm", seed=3)
    plot = export.build(painting)
    assert plot.travel.after < 322.0
    assert plot.travel.after * 3.5 < plot.travel.before


def test_plot_order_of_one_or_two_paths():
    one = Paths(np.array([[1.0, 1.0], [2.0, 2.0]]), np.array([0, 2]),
                np.zeros((1, 3), np.uint8), np.ones(1), splines=False)
    assert plot_order(one) is one
    two = Paths.concatenate([one, one])
    assert pen_up_travel(plot_order(two)) <= pen_up_travel(two)


def greedy_steps_are_nearest(starts, ends, order, flipped) -> bool:
    """Every step goes to a free end at the least distance from where the pen is."""
    count = len(starts)
    points = np.concatenate([starts, ends])
    free = np.ones(count, bool)
    here = np.zeros(2)
    for path, flip in zip(order.tolist(), flipped.tolist(), strict=True):
        d = np.linalg.norm(points - here, axis=1)
        d[np.concatenate([~free, ~free])] = np.inf
        if d[path + count * flip] != d.min():
            return False
        free[path] = False
        here = starts[path] if flip else ends[path]
    return True


@pytest.mark.parametrize("case", ["random", "grid", "closed"])
def test_nearest_neighbour_steps_to_the_nearest_free_end_ties_included(case):
    from painterly_vec.plot.route import _nearest_neighbour

    if case == "random":
        starts, ends = random_route(700, seed=3)
    else:  # many ends equally near: on a grid, or both ends of a path at one point
        grid = np.stack(np.meshgrid(np.arange(25.0), np.arange(25.0)), -1).reshape(-1, 2)
        starts, ends = grid, grid + 1 if case == "grid" else grid.copy()
    order, flipped = _nearest_neighbour(starts, ends)
    assert np.array_equal(np.sort(order), np.arange(len(starts)))
    assert greedy_steps_are_nearest(starts, ends, order, flipped)


@pytest.mark.parametrize("count", [300, 5000])
def test_nearest_rows_are_the_nearest_by_distance_then_index(count):
    from painterly_vec.plot.near import nearest

    rng = np.random.default_rng(count)
    points = np.round(rng.uniform(0, 60, (count, 2)), 1)  # many equal distances
    distance, rows, reach = nearest(points, 12)
    assert np.isinf(reach).all() == (count <= 2048) and (reach > 0).all()
    for p in range(0, count, 37):
        d = np.sqrt(((points - points[p]) ** 2).sum(axis=1))
        found = np.isfinite(distance[p])  # a row the grid did not fill ends in infinities
        assert found.sum() >= 2 and np.array_equal(distance[p][found], d[rows[p][found]])
        assert all(np.diff(distance[p][found]) >= 0)
        # Every point nearer than the row's last (and than its reach) is in it, ties by index.
        nearer = np.flatnonzero(d < min(distance[p][-1], reach[p]))
        assert set(nearer) <= set(rows[p].tolist())
        if count <= 2048:  # among all points, ties by index
            equal = rows[p][distance[p] == distance[p][1]]
            assert np.array_equal(equal, np.sort(equal))


def test_nearest_of_crowded_or_many_ends_stays_within_its_memory():
    # 60,000 path ends at one point: every pair would be 3.6e9; the grid measures 16 of the
    # cell's, and says the rows may miss nearer ends.
    import subprocess
    import sys

    from .limited import _limits

    code = ("import numpy as np\nfrom painterly_vec.plot.near import nearest\n"
            "distance, rows, reach = nearest(np.zeros((60000, 2)), 16)\n"
            "assert not reach.any() and distance.shape == (60000, 16) and not distance.any()\n"
            # 330,000 ends spread out: their rows made 2^19 pairs at a time, not all at once
            # (which took 1.3 GB more): 600 MB of address space beyond what is mapped now.
            "import resource\n"
            "mapped = int(open('/proc/self/statm').read().split()[0]) * resource.getpagesize()\n"
            "most = mapped + (600 << 20)\n"
            "resource.setrlimit(resource.RLIMIT_AS, (most, most))\n"
            "points = np.random.default_rng(0).uniform(0, 5000, (330000, 2))\n"
            "distance, rows, reach = nearest(points, 16)\n"
            "assert (reach > 0).all() and (rows[:, 0] == np.arange(330000)).all()\n"
            "print('done')")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          preexec_fn=_limits, timeout=120, check=False)
    assert done.returncode == 0 and done.stdout.strip() == "done", done.stderr[-2000:]


def test_a_plot_estimate_does_not_import_scipy():
    # SciPy's spatial package took 0.3 to 0.6 s to import, a fifth of the plot estimate.
    import subprocess
    import sys

    code = ("import sys, numpy as np, painterly_vec as pv\n"
            "from painterly_vec.export.options import OutputOptions\n"
            "from painterly_vec.export.outputs import Export\n"
            "photo = (np.random.default_rng(0).random((40, 50, 3)) * 255).astype(np.uint8)\n"
            "painting = pv.paint(photo, 'impressionist', seed=0)\n"
            "options = OutputOptions.parse(size='50mm', pens='3', plot_order=True, "
            "fill_pen='1mm')\n"
            "export = Export.prepare(options, 50, 40, seed=0)\n"
            "plot = export.build(painting)\n"
            "assert plot.travel.after < plot.travel.before\n"
            "print(sorted(name for name in sys.modules if name.startswith('scipy')))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120, check=True)
    assert done.stdout.strip() == "[]"
