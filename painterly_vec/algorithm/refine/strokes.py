"""A painting's strokes held for refining: changed in place, and drawn by the raster core over
any box of the working image from the strokes that reach it.

Every stroke keeps its place in its layer's drawing order; a changed stroke's new control
points are added to one pool of points, which the core reads by span, so that a change costs
no copy of the others. A box drawn from the strokes that reach it has the whole image's
pixels but where an edge crosses the box's left or right side, which the core clips there
(a grey level at a few pixels of some boxes): the working canvas stays the painting's render
to within that, move after move, and each refresh draws it whole again.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...strokes import core
from ...strokes.model import Layer, Painting

# Device pixels a stroke's box takes in beyond its control points and radius: the antialiased
# fringe, a dot's 0.01 line, rounding.
BOX_MARGIN = 2.0


def _grown(array: np.ndarray, size: int) -> np.ndarray:
    """``array`` with room for ``size`` rows at least (doubled, its rows kept)."""
    if size <= len(array):
        return array
    bigger = np.empty((max(size, 2 * len(array)), *array.shape[1:]), array.dtype)
    bigger[: len(array)] = array
    return bigger


class PointPool:
    """Control points, checked as the core needs them when they are added, read by span."""

    def __init__(self, capacity: int = 1024) -> None:
        self.points = np.empty((max(capacity, 16), 2), np.float64)
        self.size = 0

    def add(self, points: np.ndarray) -> tuple[int, int]:
        """Add ``points`` (n x 2, n >= 1); their span (start, end) in the pool."""
        if not len(points) or not (np.abs(points) <= core.MAX_COORDINATE).all():
            raise ValueError("a stroke needs finite control points near the image")
        start = self.size
        self.points = _grown(self.points, start + len(points))
        self.points[start : start + len(points)] = points
        self.size += len(points)
        return start, self.size


@dataclass
class LayerStrokes:
    """One layer's strokes as refining changes them: n strokes of which ``alive`` are kept,
    in drawing order, each a span of the pool, its colour, id and device box."""

    radius: float
    opacity: float
    starts: np.ndarray
    ends: np.ndarray
    colors: np.ndarray
    ids: np.ndarray
    alive: np.ndarray
    boxes: np.ndarray  # n x 4 device pixels: left, top, right, bottom
    count: int = 0  # the strokes' slots, kept or dropped
    added: int = 0  # strokes added by refining, for their ids

    def grow(self, size: int) -> None:
        for name in ("starts", "ends", "colors", "ids", "alive", "boxes"):
            setattr(self, name, _grown(getattr(self, name), size))


class Strokes:
    """A painting's strokes on a working image of ``size`` (width, height) device pixels.

    Examples
    --------
    >>> layer = Layer(radius=2.0, opacity=1.0, points=[[4.0, 4.0], [12.0, 4.0]],
    ...               offsets=[0, 2], colors=[[255, 0, 0]])
    >>> painting = Painting(width=16, height=8, canvas=(255, 255, 255), layers=(layer,))
    >>> strokes = Strokes(painting, (16, 8))
    >>> strokes.draw_box(0, 0, 16, 8).tolist()[4][8], strokes.count
    ([255, 0, 0], 1)
    """

    def __init__(self, painting: Painting, size: tuple[int, int]) -> None:
        self.width, self.height = size
        self.source_size = (painting.width, painting.height)
        self.scale = (self.width / painting.width, self.height / painting.height)
        self.canvas = painting.canvas
        self.pool = PointPool(sum(len(layer.points) for layer in painting.layers) * 2)
        self.layers = [self._layer(layer) for layer in painting.layers]

    def _layer(self, layer: Layer) -> LayerStrokes:
        start, _ = self.pool.add(layer.points) if len(layer.points) else (0, 0)
        offsets = np.asarray(layer.offsets, np.int64) + start
        held = LayerStrokes(radius=layer.radius, opacity=layer.opacity,
                            starts=offsets[:-1].copy(), ends=offsets[1:].copy(),
                            colors=np.array(layer.colors, np.uint8).reshape(-1, 3),
                            ids=np.array(layer.ids, np.int64), alive=np.ones(len(layer), bool),
                            boxes=np.empty((len(layer), 4)), count=len(layer))
        if len(layer):
            held.boxes[:] = self._boxes(layer.points, np.asarray(layer.offsets), layer.radius)
        return held

    def device_radius(self, layer: int) -> float:
        """The layer's brush radius in working pixels (the core's, drawn at this scale)."""
        return self.layers[layer].radius * sum(self.scale) / 2

    def to_source(self, points: np.ndarray) -> np.ndarray:
        """Working pixels (a tracer's points) as source pixels."""
        return points / np.array(self.scale)

    def _boxes(self, points: np.ndarray, offsets: np.ndarray, radius: float) -> np.ndarray:
        """Device boxes (left, top, right, bottom) of packed strokes at ``radius``."""
        sx, sy = self.scale
        reach = radius * (sx + sy) / 2 + BOX_MARGIN
        low = np.minimum.reduceat(points, offsets[:-1], axis=0)
        high = np.maximum.reduceat(points, offsets[:-1], axis=0)
        return np.column_stack([low[:, 0] * sx - reach, low[:, 1] * sy - reach,
                                high[:, 0] * sx + reach, high[:, 1] * sy + reach])

    @property
    def count(self) -> int:
        """The strokes kept."""
        return sum(int(layer.alive[: layer.count].sum()) for layer in self.layers)

    def points(self, layer: int, index: int) -> np.ndarray:
        """A stroke's control points (a copy), source pixels."""
        held = self.layers[layer]
        return self.pool.points[held.starts[index] : held.ends[index]].copy()

    def set_points(self, layer: int, index: int, points: np.ndarray) -> None:
        """Give stroke ``index`` of ``layer`` new control points (source pixels)."""
        held = self.layers[layer]
        held.starts[index], held.ends[index] = self.pool.add(points)
        held.boxes[index] = self._boxes(points, np.array([0, len(points)]), held.radius)[0]

    def add(self, layer: int, points: np.ndarray, offsets: np.ndarray,
            colors: np.ndarray) -> int:
        """New strokes (packed, source pixels) at the end of ``layer``'s order, in their
        order; the index of the first."""
        held = self.layers[layer]
        first, count = held.count, len(offsets) - 1
        held.grow(first + count)
        start, _ = self.pool.add(points)
        new = slice(first, first + count)
        held.starts[new], held.ends[new] = offsets[:-1] + start, offsets[1:] + start
        held.boxes[new] = self._boxes(points, offsets, held.radius)
        held.alive[new] = True
        held.colors[new] = colors
        held.ids[new] = ADDED_ID | np.arange(held.added + 1, held.added + count + 1)
        held.count += count
        held.added += count
        return first

    def draw_box(self, left: int, top: int, right: int, bottom: int, *, first_layer: int = 0,
                 base: np.ndarray | None = None,
                 between: list[np.ndarray] | None = None) -> np.ndarray:
        """The working image's pixels in rows top..bottom and columns left..right (H x W x 3
        uint8), drawn from the kept strokes that reach them: those of ``first_layer`` and
        after over ``base`` (those rows and columns of the layers before, drawn; None: the
        bare canvas). ``between`` is given a copy of the image before each later layer."""
        image = np.empty((bottom - top, right - left, 3), np.uint8)
        image[:] = self.canvas if base is None else base
        transform = (*self.scale, -float(left), -float(top))
        for number in range(first_layer, len(self.layers)):
            if between is not None and number > first_layer:
                between.append(image.copy())
            held = self.layers[number]
            boxes = held.boxes[: held.count]
            chosen = np.flatnonzero(held.alive[: held.count] & (boxes[:, 0] < right)
                                    & (boxes[:, 2] > left) & (boxes[:, 1] < bottom)
                                    & (boxes[:, 3] > top))
            if len(chosen):
                core._draw(image, self.pool.points, held.starts[chosen], held.ends[chosen],
                           held.colors[chosen], radius=held.radius, opacity=held.opacity,
                           transform=transform, tolerance=core.TOLERANCE)
        return image

    def coverage(self, layer: int, index: int, box: tuple[int, int, int, int]) -> np.ndarray:
        """How much of each pixel of ``box`` (left, top, right, bottom) one stroke covers,
        0..255 (H x W uint8)."""
        left, top, right, bottom = box
        image = np.zeros((bottom - top, right - left, 3), np.uint8)
        held = self.layers[layer]
        core._draw(image, self.pool.points, held.starts[index : index + 1],
                   held.ends[index : index + 1], np.full((1, 3), 255, np.uint8),
                   radius=held.radius, opacity=1.0,
                   transform=(*self.scale, -float(left), -float(top)),
                   tolerance=core.TOLERANCE)
        return image[..., 0]

    def render(self) -> np.ndarray:
        """The whole working image."""
        return self.draw_box(0, 0, self.width, self.height)

    def painting(self) -> Painting:
        """The kept strokes as a painting, the layers and their order as they are."""
        layers = []
        for held in self.layers:
            kept = np.flatnonzero(held.alive[: held.count])
            rows, offsets = _rows(held, kept)
            layers.append(Layer(radius=held.radius, opacity=held.opacity,
                                points=self.pool.points[rows], offsets=offsets,
                                colors=held.colors[kept], ids=held.ids[kept]))
        width, height = self.source_size
        return Painting(width=width, height=height, canvas=self.canvas, layers=tuple(layers))

    def compact(self) -> None:
        """Take back the pool's points no kept stroke reads, once they are most of it: the
        memory of a long refining is its strokes', not its moves'. A dropped stroke's span
        is let go (it is never drawn again)."""
        kept = [np.flatnonzero(held.alive[: held.count]) for held in self.layers]
        live = sum(int((held.ends[k] - held.starts[k]).sum())
                   for held, k in zip(self.layers, kept, strict=True))
        if self.pool.size <= 2 * live + 4096:
            return
        pool = PointPool(live)
        for held, index in zip(self.layers, kept, strict=True):
            rows, offsets = _rows(held, index)
            start, _ = pool.add(self.pool.points[rows]) if len(rows) else (pool.size, 0)
            held.starts[index], held.ends[index] = offsets[:-1] + start, offsets[1:] + start
            dropped = ~held.alive[: held.count]
            held.starts[: held.count][dropped] = held.ends[: held.count][dropped] = 0
        self.pool = pool

    def snapshot(self) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """What :meth:`restore` needs to undo later changes of colours and kept strokes, and
        strokes added since (not of points: a span changed since is not undone)."""
        return [(held.count, held.colors[: held.count].copy(), held.alive[: held.count].copy())
                for held in self.layers]

    def restore(self, snapshot: list[tuple[int, np.ndarray, np.ndarray]]) -> None:
        for held, (count, colors, alive) in zip(self.layers, snapshot, strict=True):
            held.count = count
            held.colors[:count] = colors
            held.alive[:count] = alive


ADDED_ID = np.int64(1) << np.int64(48)  # or-ed into the ids of strokes refining adds


def _rows(held: LayerStrokes, index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pool's rows of strokes ``index`` of a layer, one after the other, and their
    offsets from 0."""
    lengths = held.ends[index] - held.starts[index]
    offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
    return np.arange(offsets[-1]) + np.repeat(held.starts[index] - offsets[:-1], lengths), offsets
