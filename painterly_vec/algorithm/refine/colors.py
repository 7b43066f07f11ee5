"""Which strokes show, and each stroke's colour fitted to the photo where it shows.

Which stroke is on top at each pixel is read from an id buffer of the working image (the
strokes drawn opaque and unantialiased, in colours that encode their numbers). A stroke of an
opaque layer that is on top nowhere is hidden: it is dropped. Strokes of translucent layers
are kept: what lies under them shows through.

A stroke's colour is then moved by the mean, over the pixels where it is on top, of the
photo less the render there, divided by its opacity: for an opaque stroke drawn whole over
a pixel, that is the mean of the photo it shows; for a translucent one, the colour whose
blend over what lies under it comes nearest to the photo; at its antialiased edge, the
step that brings the edge's blend nearer too. The arithmetic is in integers and IEEE
doubles, the same on every machine.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...strokes.model import Painting
from ...strokes.raster import label_buffer
from .strokes import Strokes


@dataclass(frozen=True)
class Shown:
    """The id buffer read: per pixel, the layer on top (-1: bare canvas) and that stroke's
    index in its layer; per layer, how many pixels each of its strokes is on top at."""

    layer: np.ndarray  # H x W int16
    index: np.ndarray  # H x W int64 (-1: bare canvas)
    pixels: list[np.ndarray]  # per layer, n counts


def shown(strokes: Strokes, *, supersample: float = 1.0) -> Shown:
    """Which stroke is on top at each pixel of the working image (at ``supersample`` times
    its size: its maps are then of that size, and only the counts are for use)."""
    painting = strokes.painting()
    width, height = strokes.source_size
    size = (round(strokes.width * supersample), round(strokes.height * supersample))
    labels = label_buffer(painting.layers, width, height, size=size).astype(np.int64)
    kept = [np.flatnonzero(held.alive[: held.count]) for held in strokes.layers]
    firsts = np.cumsum([1] + [len(k) for k in kept])  # label of each layer's first stroke
    # int16: a style has up to 256 brushes.
    layer = (np.searchsorted(firsts, labels, side="right") - 1).astype(np.int16)
    layer[labels == 0] = -1
    index = np.full(labels.shape, -1, np.int64)
    pixels = []
    for number, rows in enumerate(kept):
        mine = layer == number
        index[mine] = rows[labels[mine] - firsts[number]]
        counts = np.zeros(strokes.layers[number].count, np.int64)
        counts[rows] = np.bincount(labels[mine] - firsts[number], minlength=len(rows))
        pixels.append(counts)
    return Shown(layer=layer, index=index, pixels=pixels)


def drop_hidden(strokes: Strokes, seen: Shown) -> int:
    """Drop the strokes of opaque layers that are on top nowhere; how many were."""
    dropped = 0
    for held, counts in zip(strokes.layers, seen.pixels, strict=True):
        if held.opacity < 1.0:
            continue
        hidden = held.alive[: held.count] & (counts == 0)
        held.alive[: held.count] &= ~hidden
        dropped += int(hidden.sum())
    return dropped


def refit_colors(strokes: Strokes, seen: Shown, target: np.ndarray, render: np.ndarray) -> None:
    """Move each shown stroke's colour toward the photo where it is on top (the module's
    docstring says how); ``render`` is the working image as the strokes are now."""
    gap = target.astype(np.int64) - render.astype(np.int64)
    for number, held in enumerate(strokes.layers):
        mine = seen.layer == number
        if not mine.any() or held.opacity <= 0:  # a layer that is not seen has no colour
            continue
        index = seen.index[mine]
        counts = np.bincount(index, minlength=held.count).astype(np.float64)
        colors = held.colors[: held.count].astype(np.float64)
        on_top = counts > 0
        for channel in range(3):
            sums = np.bincount(index, weights=gap[..., channel][mine], minlength=held.count)
            colors[on_top, channel] += sums[on_top] / counts[on_top] / held.opacity
        held.colors[: held.count] = np.clip(np.rint(colors), 0, 255).astype(np.uint8)


COLOR_ROUNDS = 2  # refits of every colour: the second corrects for the first's under-colours


def fit_colors(strokes: Strokes, seen: Shown, target: np.ndarray, render: np.ndarray, *,
               rounds: int = COLOR_ROUNDS) -> np.ndarray:
    """Every colour refit, ``rounds`` times, each kept if it lowers the error; the render."""
    error = squared_error(render, target).sum()
    for _ in range(rounds):
        before = strokes.snapshot()
        refit_colors(strokes, seen, target, render)
        again = strokes.render()
        now = squared_error(again, target).sum()
        if now >= error:
            strokes.restore(before)
            break
        render, error = again, now
    return render


def fitted_painting(painting: Painting, target: np.ndarray) -> Painting:
    """``painting`` with every colour fitted to ``target`` (an image of the painting's size)
    where its stroke shows, its strokes as they were: a video frame's colours.

    Examples
    --------
    >>> from painterly_vec.strokes.model import Layer
    >>> layer = Layer(radius=20.0, opacity=1.0, points=[[4.0, 4.0]], offsets=[0, 1],
    ...               colors=[[0, 0, 0]])
    >>> painting = Painting(width=8, height=8, canvas=(255, 255, 255), layers=(layer,))
    >>> fitted_painting(painting, np.full((8, 8, 3), 90, np.uint8)).layers[0].colors.tolist()
    [[90, 90, 90]]
    """
    strokes = Strokes(painting, (painting.width, painting.height))
    fit_colors(strokes, shown(strokes), target, strokes.render())
    return strokes.painting()


def squared_error(image: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Per pixel, the sum over R, G, B of the squared difference (int64: exact)."""
    gap = image.astype(np.int32) - target.astype(np.int32)
    return np.einsum("...c,...c->...", gap, gap).astype(np.int64)
