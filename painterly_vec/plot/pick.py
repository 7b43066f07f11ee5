"""Choosing K pens of a set: those whose plot looks most like the painting (CIEDE2000).

The plot's preview here is what a fill plot or a brush plotter lays down: every place in the
ink of the pen of the stroke on top there (each stroke takes the set's pen nearest its colour
in CIE Lab, as :func:`~.pens.assign_pens` does), the paper white where no stroke is. It is
read from an id buffer of the painting at most ``PICK_SIDE`` pixels a side, so a choice of
pens costs a sum over the distinct colours of the strokes on top rather than a render:

    difference(S) = mean over pixels of CIEDE2000(painting, ink of the pen of S nearest the
                    colour of the stroke on top)

A swap search (each pen of the choice against each pen outside it, the best swap taken, until
none helps) runs from the greedy choice, the set's first K pens, the k-means colours of the
strokes snapped to the set, and ``RANDOM_STARTS`` random choices drawn from
``np.random.default_rng(seed)``; the best end wins. It never ends worse than where it
started, so the choice is at least as good as the first K pens and as k-means snapped to the
set. A pen of the best end that no colour on top would take (another chosen pen is nearer
every one) is then traded for the outside pen that costs least among those that take a colour,
so K pens asked for are K pens drawn (at a small cost to the difference, where a pen had
none); fewer only when no pen of the set is left to take one.
Everything is deterministic for a seed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..strokes.model import Painting
from .pens import Pen, quantize_colors, to_lab

PICK_SIDE = 256
RANDOM_STARTS = 4
PAPER = (255, 255, 255)


@dataclass(frozen=True)
class Choice:
    """The chosen pens (in the set's order), their indices in the set, and the mean CIEDE2000
    of the preview to the painting for them, for the set's first K pens and for k-means
    snapped to the set (None when the strokes have fewer colours than K)."""

    pens: tuple[Pen, ...]
    index: tuple[int, ...]
    difference: float
    first: float
    kmeans: float | None


class _Terms:
    """What every choice's difference is made of, worked out once per painting and set."""

    def __init__(self, painting: Painting, pens: tuple[Pen, ...], side: int):
        from skimage.color import deltaE_ciede2000, rgb2lab

        from ..strokes.raster import label_buffer

        scale = min(1.0, side / max(painting.width, painting.height))
        target = rgb2lab(painting.render(scale=scale)).reshape(-1, 3)
        labels = label_buffer(painting.layers, painting.width, painting.height,
                              scale=scale).reshape(-1).astype(np.int64)
        self.pixels = len(labels)
        colors = np.concatenate([layer.colors for layer in painting.layers]
                                if painting.layers else [np.zeros((0, 3), np.uint8)])
        self.colors = colors
        inks = np.array([p.color for p in pens], np.uint8)
        ink_lab = rgb2lab(inks[None].astype(np.float64) / 255.0)[0]
        paper = rgb2lab(np.array([[PAPER]], np.float64) / 255.0)[0, 0]
        painted = labels > 0
        self.paper = float(deltaE_ciede2000(target[~painted], paper[None]).sum())
        unique, inverse = np.unique(colors, axis=0, return_inverse=True)
        used, key = np.unique(inverse.reshape(-1)[labels[painted] - 1], return_inverse=True)
        self.unique = unique[used]
        # cost[u, p]: the CIEDE2000 summed over the pixels whose top stroke has colour u, were
        # they inked with pen p.
        self.cost = np.zeros((len(used), len(pens)))
        where = target[painted]
        for p in range(len(pens)):
            self.cost[:, p] = np.bincount(key.reshape(-1), minlength=len(used),
                                          weights=deltaE_ciede2000(where, ink_lab[p][None]))
        # Which pen each colour takes: squared distance in CIE Lab, as assign_pens measures.
        lab, ink = to_lab(self.unique), to_lab(inks)
        self.near = ((lab[:, None] - ink[None]) ** 2).sum(-1)
        self.rows = np.arange(len(used))

    def taken(self, chosen: np.ndarray) -> np.ndarray:
        """The pens of ``chosen`` nearest to at least one colour on top."""
        chosen = np.sort(chosen)
        return np.unique(chosen[np.argmin(self.near[:, chosen], axis=1)])

    def difference(self, chosen: np.ndarray) -> float:
        """The mean CIEDE2000 of the preview to the painting for the pens at ``chosen``."""
        chosen = np.sort(chosen)
        taken = chosen[np.argmin(self.near[:, chosen], axis=1)]
        return (float(self.cost[self.rows, taken].sum()) + self.paper) / self.pixels


def _added(terms: _Terms, distance: np.ndarray, cost: np.ndarray,
           index: np.ndarray) -> np.ndarray:
    """For every pen j, the summed cost were j added to pens whose nearest to each colour is at
    ``distance`` (pen ``index``, costing ``cost``): j takes the colours it is nearer to (on a
    tie, the pen earlier in the set, as ``np.argmin`` over the set's order does)."""
    pens = np.arange(terms.near.shape[1])
    takes = (terms.near < distance[:, None]) | ((terms.near == distance[:, None])
                                                & (pens[None] < index[:, None]))
    return np.where(takes, terms.cost, cost[:, None]).sum(axis=0)


def _nearest_two(terms: _Terms, chosen: np.ndarray):
    near = terms.near[:, chosen]
    order = np.argsort(near, axis=1, kind="stable")[:, :2]
    return chosen[order], np.take_along_axis(near, order, axis=1)


def _swap_search(terms: _Terms, start: np.ndarray) -> tuple[np.ndarray, float]:
    """From ``start``, the best swap of a chosen pen for one outside, until none helps."""
    chosen = np.sort(start)
    best = terms.difference(chosen)
    if len(chosen) == 1:  # no second-nearest pen to fall back to: try every pen alone
        scores = [terms.difference(np.array([j])) for j in range(terms.near.shape[1])]
        j = int(np.argmin(scores))
        return (np.array([j]), float(scores[j])) if scores[j] < best - 1e-9 else (chosen, best)
    rows = terms.rows
    while True:
        index, distance = _nearest_two(terms, chosen)
        trial_best, trial = best, None
        for i in chosen.tolist():
            # Without pen i: each colour keeps its nearest pen, or falls back to its second.
            lost = index[:, 0] == i
            keep_index = np.where(lost, index[:, 1], index[:, 0])
            keep_distance = np.where(lost, distance[:, 1], distance[:, 0])
            totals = (_added(terms, keep_distance, terms.cost[rows, keep_index], keep_index)
                      + terms.paper) / terms.pixels
            totals[chosen] = np.inf
            j = int(np.argmin(totals))
            if totals[j] < trial_best - 1e-9:
                trial_best, trial = float(totals[j]), np.sort(np.append(chosen[chosen != i], j))
        if trial is None:
            return chosen, best
        chosen, best = trial, terms.difference(trial)


def _greedy(terms: _Terms, count: int) -> np.ndarray:
    """Pens added one at a time, each the one that lowers the difference most."""
    chosen: list[int] = []
    rows = terms.rows
    for _ in range(count):
        if chosen:
            index, distance = _nearest_two(terms, np.sort(np.array(chosen)))
            totals = _added(terms, distance[:, 0], terms.cost[rows, index[:, 0]], index[:, 0])
        else:
            totals = terms.cost.sum(axis=0)
        totals[chosen] = np.inf
        chosen.append(int(np.argmin(totals)))
    return np.array(chosen)


def _every_pen_drawn(terms: _Terms, chosen: np.ndarray, count: int) -> np.ndarray:
    """``chosen`` with the pens no colour takes traded, one at a time, for the outside pen that
    lowers the difference most among those that leave every chosen pen a colour."""
    chosen = terms.taken(chosen)
    kept = set(chosen.tolist())
    outside = [j for j in range(terms.near.shape[1]) if j not in kept]
    while len(chosen) < count:
        trials = ((j, np.sort(np.append(chosen, j))) for j in outside)
        fits = [(terms.difference(trial), j, trial) for j, trial in trials
                if len(terms.taken(trial)) == len(trial)]
        if not fits:
            break
        _, j, chosen = min(fits, key=lambda fit: (fit[0], fit[1]))
        outside.remove(j)
    return chosen


def snapped_kmeans(colors: np.ndarray, pens: tuple[Pen, ...], count: int,
                   seed: int) -> np.ndarray | None:
    """The indices of the set's pens nearest (CIE Lab) to ``count`` k-means colours of the
    strokes, each centre taking the nearest pen no earlier centre took; None when the strokes
    have fewer distinct colours than ``count``."""
    from ..errors import OptionError

    try:
        centres = quantize_colors(colors, count, seed=seed)
    except OptionError:
        return None
    distance = ((to_lab(centres)[:, None] - to_lab(np.array([p.color for p in pens]))[None])
                ** 2).sum(-1)
    taken: list[int] = []
    for row in distance:
        order = [int(j) for j in np.argsort(row, kind="stable") if int(j) not in taken]
        taken.append(order[0])
    return np.array(taken)


def choose_pens(painting: Painting, pens: tuple[Pen, ...], count: int, *, seed: int = 0,
                side: int = PICK_SIDE) -> Choice:
    """The ``count`` pens of ``pens`` whose plot preview is nearest the painting (see the
    module's notes); all of them when ``count`` is as large as the set."""
    total = len(pens)
    if count >= total:
        every = tuple(range(total))
        terms = _Terms(painting, pens, side)
        value = terms.difference(np.arange(total))
        return Choice(pens, every, value, value, None)
    terms = _Terms(painting, pens, side)
    first = np.arange(count)
    kmeans = snapped_kmeans(terms.colors, pens, count, seed)
    rng = np.random.default_rng(seed)
    starts = [_greedy(terms, count), first]
    if kmeans is not None:
        starts.append(kmeans)
    starts += [rng.choice(total, count, replace=False) for _ in range(RANDOM_STARTS)]
    best, best_value = None, np.inf
    for start in starts:
        chosen, value = _swap_search(terms, start)
        if value < best_value - 1e-9:
            best, best_value = chosen, value
    assert best is not None
    if len(terms.unique):
        best = _every_pen_drawn(terms, best, count)
        best_value = terms.difference(best)
    index = tuple(int(i) for i in best)
    return Choice(tuple(pens[i] for i in index), index, best_value, terms.difference(first),
                  None if kmeans is None else terms.difference(kmeans))


def preview(painting: Painting, pens: tuple[Pen, ...], *, scale: float = 1.0) -> np.ndarray:
    """The preview the choice is measured on: each place in the ink of the pen (of ``pens``,
    nearest in CIE Lab) of the stroke on top there, white paper elsewhere. H x W x 3 uint8."""
    from ..strokes.raster import label_buffer
    from .pens import assign_pens

    labels = label_buffer(painting.layers, painting.width, painting.height, scale=scale)
    colors = np.concatenate([layer.colors for layer in painting.layers]
                            if painting.layers else [np.zeros((0, 3), np.uint8)])
    inks = np.array([p.color for p in pens], np.uint8)
    table = np.concatenate([np.array([PAPER], np.uint8),
                            inks[assign_pens(colors, pens)] if len(colors) else
                            np.zeros((0, 3), np.uint8)])
    return table[labels]


def mean_difference(image: np.ndarray, other: np.ndarray) -> float:
    """The mean CIEDE2000 between two RGB images of one size (uint8)."""
    from skimage.color import deltaE_ciede2000, rgb2lab

    return float(deltaE_ciede2000(rgb2lab(image), rgb2lab(other)).mean())
