"""Value types: the strokes of a painting, kept as geometry.

A :class:`Layer` stores its strokes packed in arrays (all control points in one array, cut by
``offsets``), which is what tracing produces and what rendering and SVG writing consume;
``Layer.strokes`` gives them one by one as :class:`Stroke` values.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import IO

import numpy as np

from ..base.hexcolors import rgb
from .packed import Packed, offsets_from_lengths


@dataclass(frozen=True, eq=False)
class Stroke:
    """One brush stroke: the control points of a clamped cubic B-spline and how it is drawn.

    Parameters
    ----------
    points : ndarray
        N x 2 control points, x and y in source pixels; one point is a disc.
    color : tuple of int
        RGB in 0..255.
    radius : float
        The brush radius in source pixels (the stroke is twice as wide).
    opacity : float
        In (0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> stroke = Stroke(points=np.array([[2.0, 2.0], [10.0, 6.0]]), color=(200, 40, 40),
    ...                 radius=2.0)
    >>> len(stroke.points), stroke.opacity
    (2, 1.0)
    """

    points: np.ndarray
    color: tuple[int, int, int]
    radius: float
    opacity: float = 1.0


@dataclass(frozen=True, eq=False)
class Layer(Packed):
    """The strokes painted with one brush radius, in drawing order, packed in arrays.

    Stroke i has control points ``points[offsets[i]:offsets[i + 1]]``, colour ``colors[i]``
    and identity ``ids[i]`` (its grid cell for planned strokes), which keys its random choices.
    The arrays are read-only: a layer is a value.

    Parameters
    ----------
    radius : float
        The brush radius of every stroke, in source pixels.
    opacity : float
        The opacity of every stroke, in (0, 1].
    points : array_like
        All strokes' control points, P x 2 float.
    offsets : array_like
        n + 1 ints from 0 to P, rising: where each of the n strokes starts.
    colors : array_like
        n x 3 uint8 RGB.
    ids : array_like, optional
        n int64 identities; 0 .. n - 1 when not given.

    Examples
    --------
    >>> import numpy as np
    >>> layer = Layer(radius=2.0, opacity=1.0, points=[[2, 2], [10, 6], [14, 2], [5, 5]],
    ...               offsets=[0, 3, 4], colors=[[200, 40, 40], [0, 0, 200]])
    >>> len(layer), layer.lengths.tolist(), layer.strokes[1].color
    (2, [3, 1], (0, 0, 200))
    >>> layer.take([1]).points.tolist()
    [[5.0, 5.0]]
    """

    radius: float
    opacity: float
    points: np.ndarray
    offsets: np.ndarray
    colors: np.ndarray
    # None gives 0 .. n - 1; __post_init__ always stores an array, so it is typed as one.
    ids: np.ndarray = None  # type: ignore[assignment]
    ITEM_FIELDS = ("colors", "ids")

    def __post_init__(self) -> None:
        points = np.asarray(self.points, dtype=np.float64).reshape(-1, 2)
        offsets = np.asarray(self.offsets, dtype=np.int64)
        colors = np.asarray(self.colors, dtype=np.uint8).reshape(-1, 3)
        count = len(offsets) - 1
        ids = (np.arange(count, dtype=np.int64) if self.ids is None
               else np.asarray(self.ids, dtype=np.int64))
        if count < 0 or offsets[0] != 0 or offsets[-1] != len(points):
            raise ValueError("offsets must start at 0 and end at the number of points")
        if len(colors) != count or len(ids) != count:
            raise ValueError(f"{count} strokes need {count} colours and ids, "
                             f"not {len(colors)} and {len(ids)}")
        if count and np.any(offsets[1:] <= offsets[:-1]):
            raise ValueError("every stroke needs at least one control point")
        for name, value in (("points", points), ("offsets", offsets), ("colors", colors),
                            ("ids", ids)):
            view = value.view()  # read-only here, without locking the caller's array
            view.setflags(write=False)
            object.__setattr__(self, name, view)

    @classmethod
    def from_strokes(cls, strokes: Sequence[Stroke], radius: float | None = None,
                     opacity: float | None = None) -> Layer:
        """A layer of strokes that share one radius and opacity (taken from the first stroke).

        Parameters
        ----------
        strokes : sequence of Stroke
            The strokes, in drawing order; their ids are 0 .. n - 1.
        radius, opacity : float, optional
            The layer's brush radius and opacity; by default the first stroke's (the other
            strokes' own are not read). Required when ``strokes`` is empty.

        Returns
        -------
        Layer
            The strokes packed in arrays.

        Examples
        --------
        >>> import numpy as np
        >>> layer = Layer.from_strokes([Stroke(np.array([[1.0, 1.0]]), (9, 9, 9), 3.0)])
        >>> len(layer), layer.radius, layer.opacity
        (1, 3.0, 1.0)
        """
        if radius is None or opacity is None:
            if not strokes:
                raise ValueError("an empty layer needs its radius and opacity")
            radius = strokes[0].radius if radius is None else radius
            opacity = strokes[0].opacity if opacity is None else opacity
        lengths = [len(s.points) for s in strokes]
        points = (np.concatenate([np.asarray(s.points, float).reshape(-1, 2) for s in strokes])
                  if strokes else np.zeros((0, 2)))
        return cls(radius=float(radius), opacity=float(opacity), points=points,
                   offsets=offsets_from_lengths(lengths),
                   colors=np.array([s.color for s in strokes], dtype=np.uint8).reshape(-1, 3))

    @classmethod
    def empty(cls, radius: float, opacity: float) -> Layer:
        """A layer with no strokes.

        Parameters
        ----------
        radius : float
            The brush radius, in source pixels.
        opacity : float
            The opacity, in (0, 1].

        Returns
        -------
        Layer
            A layer of zero strokes.

        Examples
        --------
        >>> len(Layer.empty(4.0, 1.0))
        0
        """
        return cls(radius=radius, opacity=opacity, points=np.zeros((0, 2)),
                   offsets=np.zeros(1, dtype=np.int64), colors=np.zeros((0, 3), np.uint8),
                   ids=np.zeros(0, dtype=np.int64))

    @cached_property
    def strokes(self) -> tuple[Stroke, ...]:
        return tuple(
            Stroke(points=self.points[a:b], color=rgb(color),
                   radius=self.radius, opacity=self.opacity)
            for a, b, color in zip(self.offsets[:-1], self.offsets[1:], self.colors, strict=True)
        )


@dataclass(frozen=True, eq=False)
class Painting:
    """A painting: its size in source pixels, the canvas colour and its layers, largest first.

    Parameters
    ----------
    width, height : int
        The source image's size in pixels (the SVG's viewBox).
    canvas : tuple of int
        The RGB colour under the strokes, 0..255.
    layers : tuple of Layer
        Drawn in order, each over the ones before.

    Examples
    --------
    >>> import numpy as np
    >>> layer = Layer(radius=2.0, opacity=1.0, points=[[2, 2], [10, 6]], offsets=[0, 2],
    ...               colors=[[200, 40, 40]])
    >>> painting = Painting(width=16, height=8, canvas=(255, 255, 255), layers=(layer,))
    >>> painting.stroke_count, painting.render().shape
    (1, (8, 16, 3))
    >>> "<path" in painting.to_svg()
    True
    """

    width: int
    height: int
    canvas: tuple[int, int, int]
    layers: tuple[Layer, ...]

    @property
    def stroke_count(self) -> int:
        return sum(len(layer) for layer in self.layers)

    def render(self, scale: float = 1.0, *, background: tuple[int, int, int] | None = None,
               layers: int | None = None) -> np.ndarray:
        """The painting drawn by the raster core (:mod:`.core`): an H x W x 3 uint8 RGB array.

        Parameters
        ----------
        scale : float
            Output pixels per source pixel; each side is rounded, at least one pixel.
        background : tuple of int, optional
            An RGB colour in place of the canvas colour.
        layers : int, optional
            Draw only the first this many layers (None: all of them).

        Returns
        -------
        ndarray
            round(H scale) x round(W scale) x 3 uint8 RGB (at least a pixel a side).
        """
        from .raster import render_painting

        return render_painting(self, scale=scale, background=background, layers=layers)

    def to_svg(self, target: str | Path | IO[str] | None = None, **options) -> str:
        """The painting as SVG text, also written to ``target`` (a path or text file) if given.

        Parameters
        ----------
        target : str, Path or text file, optional
            Where to write the text too: a path is written atomically (a temporary file, then
            renamed), an open text file is written to as it is.
        **options
            Those of :func:`painterly_vec.strokes.svg.painting_to_svg`: ``width`` and
            ``height`` (a printed size such as "200mm"), ``background`` (whether to draw the
            canvas colour under the layers), ``css``, ``strokes``.

        Returns
        -------
        str
            The SVG document.
        """
        from .svg import painting_to_svg

        text = painting_to_svg(self, **options)
        if isinstance(target, str | Path):
            from ..base.files import write_text_atomic

            write_text_atomic(Path(target), text)
        elif target is not None:
            target.write(text)
        return text
