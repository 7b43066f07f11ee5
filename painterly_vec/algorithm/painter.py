"""The paper's paint() and paintLayer(): orchestration only.

Layers go from the largest brush to the smallest. Each layer's strokes are planned and traced
against the canvas as it was before the layer, then drawn in a seeded random order.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np

from ..base.limits import DEFAULT_MAX_STROKES, check_max_strokes
from ..base.seeding import JITTER, keyed_order, keyed_uniform
from ..formats.images import as_rgb8
from ..strokes.model import Layer, Painting
from ..strokes.raster import CairoCanvas, composite
from ..style import Style, load_style
from .emphasis import emphasis_map, threshold_scale
from .jitter import jitter_colors
from .planner import plan_starts, stroke_bound
from .reference import Reference, build_reference, distance, to_features
from .trace import trace_strokes
from .worksize import WORK_SIZE, scale_layer, work_shape

_BAND_ROWS = 64
_CHUNK = 2048
# cairo's flattening tolerance (pixels) on the guide canvas, and on the video's id buffers,
# which must cover the pixels the guide canvas does.
GUIDE_TOLERANCE = 0.25

LayerCallback = Callable[[int, Layer, Reference], None]


def paint(image: np.ndarray, style: str | Path | Style = "impressionist", *, seed: int = 0,
          work_size: int | None = WORK_SIZE, on_layer: LayerCallback | None = None,
          timings: dict[str, float] | None = None,
          emphasis: str | Path | np.ndarray | None = None,
          max_strokes: int = DEFAULT_MAX_STROKES) -> Painting:
    """Paint an image in a style: one layer of curved strokes per brush, largest first.

    Parameters
    ----------
    image : ndarray
        H x W x 3 uint8 RGB; grey, RGBA and 16-bit images are converted.
    style : str, Path or Style
        A built-in style name, a TOML style file or a :class:`~painterly_vec.Style`.
    seed : int
        Keys every random choice (stroke order, colour jitter): the same image, style and seed
        give the same painting.
    work_size : int or None
        A photo whose longer side exceeds this many pixels is painted as if scaled down to it,
        its strokes given in the photo's own coordinates (see :mod:`.worksize`);
        None paints every pixel.
    on_layer : callable, optional
        ``on_layer(number, layer, reference)`` after each layer is painted (number from 1); the
        layer in the photo's coordinates, the reference at the working size.
    timings : dict, optional
        Accumulates the seconds spent in each stage ("reference", "planning" for planning and
        tracing, "rendering", and "emphasis" for making or reading the emphasis map).
    emphasis : "auto", path or ndarray, optional
        Where fine strokes go (see :mod:`.emphasis`): a grey map over the image,
        white for the most detail (an array, floats as 0..1, or an image file), or "auto" for
        faces and salient regions; the style's ``emphasis`` says how strongly it acts.
    max_strokes : int
        The most strokes the painting may make: its grids' cells (a stroke a cell of each
        layer) are counted first, and a painting that could make more is refused
        (:class:`~painterly_vec.errors.OptionError`) before anything is painted.

    Returns
    -------
    Painting
        The strokes of every layer, the canvas colour and the image's size.

    Examples
    --------
    >>> import numpy as np
    >>> image = np.full((32, 48, 3), 200, dtype=np.uint8)
    >>> painting = paint(image, "impressionist", seed=1)
    >>> painting.width, painting.height, len(painting.layers)
    (48, 32, 3)
    """
    source = as_rgb8(image)
    style = load_style(style)
    height, width = source.shape[:2]
    shape = work_shape(height, width, work_size)
    stroke_bound(shape or (height, width), style.radii, style.grid, style.cell_test,
                 check_max_strokes(max_strokes))
    scale = None
    if emphasis is not None:
        with _timed(timings, "emphasis"):
            emphasis = emphasis_map(emphasis, source)[0]
        scale = threshold_scale(emphasis, style.emphasis, shape or (height, width))
        del emphasis
    if shape is None:
        return _paint(source, style, seed, on_layer, timings, scale, max_strokes)
    small = cv2.resize(source, (shape[1], shape[0]), interpolation=cv2.INTER_AREA)
    del source  # a converted copy (16-bit, grey) would stay held through the painting
    fx, fy = width / shape[1], height / shape[0]
    layers: list[Layer] = []

    def scaled(number: int, layer: Layer, reference: Reference) -> None:
        # Scaled once, as it is painted: on_layer is given the layer the painting keeps.
        layers.append(scale_layer(layer, fx, fy))
        if on_layer is not None:
            on_layer(number, layers[-1], reference)

    painting = _paint(small, style, seed, scaled, timings, scale, max_strokes)
    return replace(painting, width=width, height=height, layers=tuple(layers))


def _paint(source: np.ndarray, style: Style, seed: int, on_layer: LayerCallback | None,
           timings: dict[str, float] | None, scale: np.ndarray | None,
           max_strokes: int) -> Painting:
    """:func:`paint` of an image at the size it is painted at."""
    height, width = source.shape[:2]
    layers: list[Layer] = []
    # No enumerate() over the layers: it holds its last item, a whole reference, until the
    # next one is made.
    for _, layer, reference in paint_layers(_references(source, style, timings), style, width,
                                            height, seed=seed, timings=timings, scale=scale,
                                            max_strokes=max_strokes):
        layers.append(layer)
        if on_layer is not None:
            on_layer(len(layers), layer, reference)
        del reference  # free this layer's images before the next are made
    return Painting(width=width, height=height, canvas=style.canvas, layers=tuple(layers))


def paint_layers(references: Iterable[Reference], style: Style, width: int, height: int, *,
                 seed: int, kept: Sequence[Layer] | None = None,
                 changed: Sequence[np.ndarray | None] | None = None, birth: int = 0,
                 timings: dict[str, float] | None = None, scale: np.ndarray | None = None,
                 max_strokes: int = DEFAULT_MAX_STROKES
                 ) -> Iterator[tuple[Layer | None, Layer, Reference]]:
    """The paper's layer loop, largest brush first: per layer, ``(kept, new, reference)``.

    Each layer's new strokes are planned against the canvas as it is before them: the layers
    above, then that layer's ``kept`` strokes (a video frame's carried ones), drawn first.
    ``changed`` (per layer; None: everywhere) limits new strokes to where the video changed,
    except on bare canvas, which is always painted. ``birth`` is or-ed into the new strokes' ids.
    ``scale`` (H x W) multiplies the threshold per cell (an emphasis map's). New strokes that
    could be more than ``max_strokes`` are refused before any layer is painted.
    """
    stroke_bound((height, width), style.radii, style.grid, style.cell_test, max_strokes)
    canvas = guide_canvas(width, height)
    number = 0
    for reference in references:  # not enumerate(): see paint()
        number += 1  # noqa: SIM113 (enumerate would hold the last reference)
        old = kept[number - 1] if kept is not None else None
        mask = changed[number - 1] if changed is not None else None
        if old is not None:
            canvas.draw_layer(old)
        with _timed(timings, "planning"):
            if number > 1 or (old is not None and len(old)):
                difference = canvas_difference(canvas, reference, style)
                if mask is not None:
                    difference[~mask & np.isfinite(difference)] = 0.0
            else:  # the first layer covers the bare canvas whole
                difference = np.full((height, width), np.inf, dtype=np.float32)
            new = paint_layer(reference, difference, style.radii[number - 1], style, seed=seed,
                              number=number, scale=scale)
        del difference
        if birth:
            new = Layer(radius=new.radius, opacity=new.opacity, points=new.points,
                        offsets=new.offsets, colors=new.colors, ids=new.ids | np.int64(birth))
        if number < len(style.radii):  # the last layer plans nothing after it
            with _timed(timings, "rendering"):
                canvas.draw_layer(new)
        yield old, new, reference
        del reference


def _references(source: np.ndarray, style: Style,
                timings: dict[str, float] | None) -> Iterator[Reference]:
    """Each layer's reference, made only when that layer is painted."""
    for radius in style.radii:
        with _timed(timings, "reference"):
            reference = build_reference(source, radius, style)
        yield reference
        del reference


def guide_canvas(width: int, height: int) -> CairoCanvas:
    """The canvas that layers are planned against.

    It only guides later layers: a pixel counts as painted when a stroke covers its centre,
    which halves cairo's work. Outputs are rendered anti-aliased.
    """
    return CairoCanvas(width, height, antialias="none", tolerance=GUIDE_TOLERANCE)


def canvas_difference(canvas: CairoCanvas, reference: Reference, style: Style) -> np.ndarray:
    """|reference - canvas| per pixel; infinite where nothing is painted yet (the paper's C).

    Computed in bands of rows so that no float copy of the whole canvas is ever made.
    """
    bgra = canvas.bgra()
    difference = np.empty(bgra.shape[:2], dtype=np.float32)
    for top in range(0, len(bgra), _BAND_ROWS):
        band = slice(top, top + _BAND_ROWS)
        rgb, painted = composite(bgra[band], style.canvas)
        gap = distance(to_features(rgb, style.distance), reference.features[band], scratch=True)
        gap[~painted] = np.inf
        difference[band] = gap
    return difference


@contextmanager
def _timed(timings: dict[str, float] | None, stage: str) -> Iterator[None]:
    if timings is None:
        yield
        return
    started = time.perf_counter()
    try:
        yield
    finally:
        timings[stage] = timings.get(stage, 0.0) + time.perf_counter() - started


def paint_layer(reference: Reference, difference: np.ndarray, radius: float, style: Style, *,
                seed: int, number: int, scale: np.ndarray | None = None) -> Layer:
    """One layer's strokes, in drawing order, planned against ``difference`` (inf: unpainted)."""
    starts, ids = plan_starts(difference, radius, style.grid, style.threshold,
                               style.cell_test, scale)
    # Put the starts in drawing order first, so the traced strokes need no reordering.
    order = keyed_order(seed, number, ids)
    starts, ids = starts[order], ids[order]
    keep = _last_at_each_start(starts, difference.shape[1])
    starts, ids = starts[keep], ids[keep]
    del order, keep
    # In chunks, so that the working arrays of strokes in flight stay small. Each chunk's ids
    # are its own, not a view that would keep the whole array alive.
    chunks = [_strokes(starts[i : i + _CHUNK], ids[i : i + _CHUNK].copy(), reference,
                       difference, radius, style, seed=seed, number=number)
              for i in range(0, max(len(starts), 1), _CHUNK)]
    del starts, ids  # a start and an id are the size of a disc stroke: free them first
    return _joined(chunks)


def _last_at_each_start(starts: np.ndarray, width: int) -> np.ndarray:
    """Which starts (in drawing order) to trace: one per start pixel, the last drawn.

    Neighbouring cells of the author's grid overlap, and two or four of them may choose the
    same pixel of largest error; each would trace the same stroke from it, the later hiding
    the earlier. The last is the one that shows, so it is the one kept.
    """
    pixels = np.floor(starts).astype(np.int64)
    keys = pixels[:, 1] * width + pixels[:, 0]
    _, first_from_end = np.unique(keys[::-1], return_index=True)
    return np.sort(len(keys) - 1 - first_from_end)


def _joined(chunks: list[Layer]) -> Layer:
    """The chunks' strokes as one layer, held once plus at most one chunk: the list is
    emptied as each chunk is copied, and the joined arrays grow in place."""
    if len(chunks) == 1:
        return chunks.pop()

    def grow(array: np.ndarray, rows: np.ndarray) -> None:
        # In place (realloc, which moves a large block by remapping its pages rather than
        # copying it); safe only because no view of these new arrays exists yet.
        done = len(array)
        array.resize((done + len(rows), *array.shape[1:]), refcheck=False)
        array[done:] = rows

    radius, opacity = chunks[0].radius, chunks[0].opacity
    points, colors = np.empty((0, 2)), np.empty((0, 3), dtype=np.uint8)
    offsets, ids = np.zeros(1, dtype=np.int64), np.empty(0, dtype=np.int64)
    while chunks:
        chunk = chunks.pop(0)
        grow(offsets, chunk.offsets[1:] + len(points))
        for joined, part in ((points, chunk.points), (colors, chunk.colors), (ids, chunk.ids)):
            grow(joined, part)
        del chunk
    return Layer(radius=radius, opacity=opacity, points=points, offsets=offsets,
                 colors=colors, ids=ids)


def _strokes(starts: np.ndarray, ids: np.ndarray, reference: Reference, difference: np.ndarray,
             radius: float, style: Style, *, seed: int, number: int) -> Layer:
    """The strokes from some start points: traced, then coloured (and jittered)."""
    points, offsets = trace_strokes(starts, reference, difference, radius, style)
    colors = reference.image[starts[:, 1].astype(np.int64), starts[:, 0].astype(np.int64)]
    if style.has_jitter:
        colors = jitter_colors(colors, style, keyed_uniform(seed, number, ids, JITTER, 6))
    return Layer(radius=radius, opacity=style.opacity, points=points, offsets=offsets,
                 colors=colors, ids=ids)
