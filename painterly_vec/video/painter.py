"""Painting a video frame by frame, coherent in time (Hertzmann and Perlin 2000, Litwinowicz 1997).

Three ways to go from one frame to the next (``coherence``):

* ``independent``: every frame is painted from scratch. Its random choices are still keyed by
  stroke identity (layer and grid cell), so only the frame's content changes them.
* ``paint-over``: a frame starts from the previous frame's strokes. New strokes go on top only
  where the canvas differs from the new reference by more than T *and* the video changed there.
* ``flow`` (the default): as paint-over, but the kept strokes' control points first move with the
  dense optical flow between the input frames, and the change test compares the new frame with
  the previous one warped by that flow, plus the pixels the motion uncovered.

In paint-over and flow, the pixels where a leaving stroke was on top of its layer count as
changed for that layer and the finer ones.

Kept strokes leave when they leave the frame, when the flow stretched them apart, when their
colour no longer matches the reference along them, or when later strokes of their own layer
cover every pixel of them (found with an id buffer; such strokes leave in the frame that covers
them, so a static video gives the same SVG from its first frame on). A stroke's mismatch is
the mean distance between its colour and the reference at its control points; it leaves once
that exceeds its mismatch at birth by 0.15 T. The test is relative because a long stroke of
the first layer may cross colours and start out more than T off: an absolute test would drop
it and paint it again every frame. Relative to a birth near 0 it is stricter than T, which
keeps moved strokes from drifting away from the video over hundreds of frames.

A scene cut (a frame-to-frame change far above the recent median) or ``keyframe_every`` frames
start a fresh painting.

An emphasis map (see :mod:`painterly_vec.algorithm.emphasis`) is either one map for every frame or
``"auto"``: found in each frame and averaged over time (an exponential average, weight
:data:`EMPHASIS_WEIGHT` for the new frame), so that a face found in one frame and missed in the
next does not make its strokes come and go. A scene cut starts the average anew.

A stroke carries the id ``(frame of birth << 32) | grid cell``; its jitter and its place among
the strokes born with it are keyed by its cell, as in :func:`painterly_vec.paint`, so a fresh
frame has exactly the strokes that ``paint`` gives it.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import cv2
import numpy as np

from ..algorithm.emphasis import auto_emphasis, emphasis_map, threshold_scale
from ..algorithm.painter import paint_layers
from ..algorithm.reference import Reference, build_reference, distance
from ..algorithm.settings import check_no_budget, check_no_refine
from ..algorithm.worksize import WORK_SIZE, check_work_size, to_photo, work_shape
from ..base.limits import DEFAULT_MAX_STROKES, check_max_strokes
from ..errors import InputError, OptionError, Setting, shown
from ..formats.images import as_rgb8
from ..strokes.model import Layer, Painting
from ..style import Style, load_style
from .coherence import (
    advect,
    in_frame,
    longest_segment,
    mismatch,
    revealed,
    start_moved,
    steadied,
    visible,
)
from .cuts import CUT_HISTORY, scene_change
from .flow import occluded, optical_flow, warp

if TYPE_CHECKING:
    from ..algorithm.settings import PaintSettings

COHERENCE_MODES = ("independent", "paint-over", "flow")


def check_at_least(name: str, value: int | None, low: int) -> None:
    """:class:`OptionError` if the setting ``name`` is given and below ``low``."""
    if value is not None and value < low:
        raise OptionError(Setting(name, str(value)), f" must be at least {low}")


def check_coherence(coherence: str) -> None:
    """:class:`OptionError` unless ``coherence`` is one of :data:`COHERENCE_MODES`."""
    if coherence not in COHERENCE_MODES:
        raise OptionError(Setting("coherence", shown(coherence)),
                          f" must be one of {', '.join(COHERENCE_MODES)}")


# A pixel of a layer's steady reference "changed" when it moved by more than this share of T,
# and a kept stroke leaves once its mismatch exceeds its mismatch at birth by this share of T.
# Both were measured on bench/bench_video.py (640 x 360): at half of T, the flow mode's warping
# error against independent painting is 0.04 and 0.16 on the pan and the moving object (the
# text's reading: 0.04 and 0.13; at 0.25 and 0.15 of T, 0.06 and 0.23), for an error to source
# within 1% of that at the lower shares.
CHANGE_SHARE = 0.5
PRUNE_MARGIN = 0.5
# A kept stroke leaves once the flow stretched a gap between its control points past this many
# times the gap it was traced with (R, or 4 R for straight lines).
STRETCH_LIMIT = 2.0
# The weight of a frame's own automatic emphasis map in the running average.
EMPHASIS_WEIGHT = 0.25


@dataclass(frozen=True, eq=False)
class VideoState:
    """What carries from one frame to the next (and what a resumed job starts from)."""

    frame: int = 0  # frames painted so far
    layers: tuple[Layer, ...] = ()
    births: tuple[np.ndarray, ...] = ()  # per stroke: its mismatch when it was painted
    previous: np.ndarray | None = None  # the last input frame at the working size, RGB uint8
    changes: tuple[float, ...] = ()  # recent frame-to-frame changes, for scene cuts
    since_fresh: int = 0  # frames since the last fresh painting
    emphasis: np.ndarray | None = None  # the automatic emphasis map's running average, float32


@dataclass(frozen=True, eq=False)
class PaintedFrame:
    """One finished frame: its strokes, its rendering (H x W x 3 uint8, or None when not asked
    for) and how it began."""

    painting: Painting
    image: np.ndarray | None
    fresh: bool
    cut: bool = False
    counts: dict[str, int] = field(default_factory=dict)  # strokes kept, added, pruned


class VideoPainter:
    """Paints frames one after another, carrying strokes between them.

    Parameters
    ----------
    style : str, Path or Style
        The painting style.
    seed : int
        Keys every random choice, together with each stroke's identity.
    coherence : {"flow", "paint-over", "independent"}
        How a frame follows the previous one (see the module's description).
    keyframe_every : int, optional
        Start a fresh painting every this many frames.
    state : VideoState, optional
        Continue from a saved state instead of the start.
    detect_cuts : bool
        Start a fresh painting at a scene cut; off where the cuts are known beforehand (a
        segmented job starts a segment at each).
    work_size : int or None
        Frames whose longer side exceeds this many pixels are painted scaled down to it, as
        :func:`painterly_vec.paint` paints a photo; the strokes are given in the frames' own
        coordinates. None paints every pixel.
    emphasis : "auto", path or ndarray, optional
        Where fine strokes go: one map for every frame (an array or an image file, fitted to
        the frames), or "auto" to find it in each frame, averaged over time.
    max_strokes : int
        The most new strokes a frame may make (see :func:`painterly_vec.paint`): a frame
        size that could make more is refused before it is painted.
    refit_colors : bool
        Give each frame's strokes the colours the frame has where they show
        (:func:`painterly_vec.algorithm.refine.colors.fitted_painting`); the strokes carried to the
        next frame keep the colours they were painted in, so their places and their
        pruning are as without.
    """

    def __init__(self, style: str | Path | Style = "impressionist", *, seed: int = 0,
                 coherence: str = "flow", keyframe_every: int | None = None,
                 state: VideoState | None = None, detect_cuts: bool = True,
                 work_size: int | None = WORK_SIZE,
                 emphasis: str | Path | np.ndarray | None = None,
                 max_strokes: int = DEFAULT_MAX_STROKES, refit_colors: bool = False) -> None:
        check_coherence(coherence)
        check_at_least("keyframe_every", keyframe_every, 1)
        check_work_size(work_size)
        self.work_size = work_size
        self._frame_size: tuple[int, int] | None = None  # width, height of the first frame
        self.style = load_style(style)
        self.seed = seed
        self.coherence = coherence
        self.keyframe_every = keyframe_every
        self.detect_cuts = detect_cuts
        self.state = state or VideoState()
        self._previous_steady: list[Reference] | None = None
        self.emphasis = emphasis
        self.max_strokes = check_max_strokes(max_strokes)  # new strokes a frame may make
        self._fixed_map: np.ndarray | None = None
        self.refit_colors = refit_colors

    @classmethod
    def from_settings(cls, paint: PaintSettings, **video: Any) -> VideoPainter:
        """A painter of frames painted as ``paint`` says (style, seed, working size and
        emphasis), with the video's own keywords above; an :class:`OptionError` for a
        stroke budget or refining, which a video does not take.

        Parameters
        ----------
        paint : PaintSettings
            The style, seed, working size and emphasis; without a stroke budget.
        **video
            The video's own keywords: ``coherence``, ``keyframe_every``, ``state`` and
            ``detect_cuts``.

        Returns
        -------
        VideoPainter
            A painter at the first frame (or at ``state``).
        """
        check_no_budget(paint, "a video")
        check_no_refine(paint, "a video")
        return cls(paint.style, seed=paint.seed, work_size=paint.work_size,
                   emphasis=paint.emphasis, max_strokes=paint.max_strokes, **video)

    def step(self, frame: np.ndarray, *, render: bool = True) -> PaintedFrame:
        """Paint the next frame (H x W x 3 uint8 RGB; other image types are converted).

        Parameters
        ----------
        frame : ndarray
            The next frame, of the first frame's size (else an :class:`InputError`).
        render : bool
            Also render the painting; False leaves the frame's ``image`` None, for callers
            that want strokes only.

        Returns
        -------
        PaintedFrame
            The frame's painting in the frame's own coordinates, its render, whether it was
            painted afresh (and at a scene cut), and its strokes kept, added and pruned.

        Examples
        --------
        >>> import numpy as np
        >>> painter = VideoPainter("pointillist", seed=1)
        >>> frame = np.full((24, 32, 3), 120, np.uint8)
        >>> first, second = painter.step(frame), painter.step(frame, render=False)
        >>> first.fresh, first.image.shape, second.fresh, second.image is None
        (True, (24, 32, 3), False, True)
        """
        source = self._at_work_size(as_rgb8(frame))
        style = self.style
        references = [build_reference(source, radius, style) for radius in style.radii]
        steady = [steadied(reference, radius, style)
                  for reference, radius in zip(references, style.radii, strict=True)]
        change, cut = self._scene_change(source)
        fresh = self._starts_fresh(cut)
        kept, births, changed = self._bare() if fresh else self._carry(source, steady)
        emphasis = self._emphasis(source, self.state.previous is None or cut)
        layers, births = self._painted(references, steady, kept, births, changed, emphasis)
        height, width = source.shape[:2]
        painting = Painting(width=width, height=height, canvas=style.canvas, layers=tuple(layers))
        counts = self._advance(painting, births, source, steady, change, fresh, emphasis)
        if self.refit_colors:
            from ..algorithm.refine.colors import fitted_painting

            painting = fitted_painting(painting, source)
        return self._finished(painting, fresh, cut, counts, render)

    def _starts_fresh(self, cut: bool) -> bool:
        """Whether this frame is painted anew: the first, one after a cut, one every
        ``keyframe_every`` frames, and every frame of independent coherence."""
        state = self.state
        return (state.previous is None or cut or self.coherence == "independent"
                or (self.keyframe_every is not None
                    and state.since_fresh >= self.keyframe_every))

    def _bare(self) -> tuple[list[Layer], list[np.ndarray], list[np.ndarray | None]]:
        """A fresh frame's start: no stroke carried, and no part judged unchanged."""
        radii, opacity = self.style.radii, self.style.opacity
        return ([Layer.empty(r, opacity) for r in radii], [np.zeros(0) for _ in radii],
                [None] * len(radii))

    def _painted(self, references: list[Reference], steady: list[Reference],
                 kept: list[Layer], births: list[np.ndarray], changed: list[np.ndarray | None],
                 emphasis: np.ndarray | None) -> tuple[list[Layer], list[np.ndarray]]:
        """Each layer's kept and new strokes, and their birth mismatches."""
        height, width = references[0].shape
        scale = None if emphasis is None else threshold_scale(
            np.rint(emphasis).astype(np.uint8), self.style.emphasis, (height, width))
        layers, new_births = self._paint_layers(references, steady, kept, changed, scale)
        births = [np.concatenate([b, n]) for b, n in zip(births, new_births, strict=True)]
        if self.coherence != "independent":
            # Strokes that later strokes of their layer cover wholly leave now: the layer still
            # covers the same pixels of the guide canvas, and the output barely changes.
            shown = [visible(layer, width, height) for layer in layers]
            layers = [layer.take(keep) for layer, keep in zip(layers, shown, strict=True)]
            births = [born[keep] for born, keep in zip(births, shown, strict=True)]
        return layers, births

    def _advance(self, painting: Painting, births: list[np.ndarray], source: np.ndarray,
                 steady: list[Reference], change: float | None, fresh: bool,
                 emphasis: np.ndarray | None) -> dict[str, int]:
        """Carry this frame into the state the next one starts from; the strokes it kept,
        added and pruned."""
        state = self.state
        carried = sum(int(np.sum(layer.ids >> 32 < state.frame)) for layer in painting.layers)
        before = sum(len(layer) for layer in state.layers)
        changes = state.changes if change is None else (*state.changes, change)[-CUT_HISTORY:]
        self.state = VideoState(
            frame=state.frame + 1, layers=painting.layers, births=tuple(births),
            previous=source, changes=changes,
            since_fresh=1 if fresh else state.since_fresh + 1,
            emphasis=emphasis if isinstance(self.emphasis, str) and self.emphasis == "auto"
            else None)
        self._previous_steady = steady
        return {"kept": carried, "added": painting.stroke_count - carried,
                "pruned": before - carried}

    def _finished(self, painting: Painting, fresh: bool, cut: bool, counts: dict[str, int],
                  render: bool) -> PaintedFrame:
        """The frame as given back: at the frames' own size, rendered if asked."""
        frame_width, frame_height = self._frame_size or (painting.width, painting.height)
        if (frame_width, frame_height) != (painting.width, painting.height):
            painting = to_photo(painting, frame_width, frame_height)
        image = painting.render() if render else None
        return PaintedFrame(painting=painting, image=image, fresh=fresh, cut=cut,
                            counts=counts)

    def _at_work_size(self, frame: np.ndarray) -> np.ndarray:
        """The frame as it is painted: scaled down (area-averaged) to the working size."""
        height, width = frame.shape[:2]
        if self._frame_size is None:
            self._frame_size = (width, height)
        elif self._frame_size != (width, height):
            raise InputError(f"frame {self.state.frame + 1} is {width} x {height} pixels, the "
                             f"previous one {self._frame_size[0]} x {self._frame_size[1]}")
        shape = work_shape(height, width, self.work_size)
        if shape is None:
            return frame
        return cv2.resize(frame, (shape[1], shape[0]), interpolation=cv2.INTER_AREA)

    def _emphasis(self, source: np.ndarray, new_shot: bool) -> np.ndarray | None:
        """This frame's emphasis map (float, 0..255), or None without one; an automatic one's
        average starts anew with each shot."""
        if self.emphasis is None:
            return None
        if not (isinstance(self.emphasis, str) and self.emphasis == "auto"):
            if self._fixed_map is None or self._fixed_map.shape != source.shape[:2]:
                self._fixed_map = emphasis_map(self.emphasis, source)[0].astype(np.float32)
            return self._fixed_map
        found = auto_emphasis(source).astype(np.float32)
        before = self.state.emphasis
        if new_shot or before is None or before.shape != found.shape:
            return found
        return before + np.float32(EMPHASIS_WEIGHT) * (found - before)

    def _scene_change(self, source: np.ndarray) -> tuple[float | None, bool]:
        if self.state.previous is None:
            return None, False
        change, cut = scene_change(self.state.previous, source, self.state.changes)
        return change, cut and self.detect_cuts

    def _carry(self, source: np.ndarray, steady: list[Reference]
               ) -> tuple[list[Layer], list[np.ndarray], list[np.ndarray | None]]:
        """The previous frame's strokes brought into this frame (kept strokes and their birth
        mismatches per layer), and per layer where the video changed, judged on the layers'
        steady references (see :func:`~.coherence.steadied`)."""
        state, style = self.state, self.style
        previous = state.previous
        assert previous is not None  # only a frame after a painted one carries strokes
        if self._previous_steady is None:
            self._previous_steady = [steadied(build_reference(previous, r, style), r, style)
                                     for r in style.radii]
        still = np.array_equal(previous, source)
        backward = uncovered = None
        if self.coherence == "flow" and not still:
            forward = optical_flow(previous, source)
            backward = optical_flow(source, previous)
            uncovered = occluded(backward, forward)
        kept, births, changed, carried, leaving = [], [], [], [], []
        for layer, born, reference, before in zip(
                state.layers, state.births, steady, self._previous_steady, strict=True):
            if backward is not None:
                layer = advect(layer, forward)
                before_features = warp(before.features, backward)
            else:
                before_features = before.features
            moved = (distance(reference.features, before_features)
                     > CHANGE_SHARE * style.threshold)
            error = mismatch(layer, reference)
            spacing = layer.radius * style.stroke.spacing
            keep = (in_frame(layer, source.shape[:2])
                    & (error <= born + PRUNE_MARGIN * style.threshold)
                    & ~start_moved(layer, moved)
                    & (longest_segment(layer) <= STRETCH_LIMIT * spacing))
            kept.append(layer.take(keep))
            births.append(born[keep])
            carried.append(layer)
            leaving.append(~keep)
            changed.append(moved if uncovered is None else moved | uncovered)
        # Where a leaving stroke was on top of its layer, the layer's canvas now shows what lay
        # under it: that changed too, for that layer and the finer ones painted over it.
        height, width = source.shape[:2]
        left = revealed(carried, leaving, width, height)
        return kept, births, [mask | gone for mask, gone in zip(changed, left, strict=True)]

    def _paint_layers(self, references: list[Reference], steady: list[Reference],
                      kept: list[Layer], changed: list[np.ndarray | None],
                      scale: np.ndarray | None) -> tuple[list[Layer], list[np.ndarray]]:
        """Each layer: its kept strokes, then new ones where the canvas needs them (and the new
        strokes' birth mismatches), by the layer loop of :func:`painterly_vec.paint`."""
        height, width = references[0].shape
        layers, births = [], []
        for (old, new, _), calm in zip(paint_layers(
                references, self.style, width, height, seed=self.seed, kept=kept,
                changed=changed, birth=self.state.frame << 32, scale=scale,
                max_strokes=self.max_strokes), steady,
                strict=True):
            layers.append(new if old is None else Layer.concatenate([old, new]))
            births.append(mismatch(new, calm))
        return layers, births


def paint_video(frames: Iterable[np.ndarray], style: str | Path | Style = "impressionist", *,
                seed: int = 0, coherence: str = "flow", keyframe_every: int | None = None,
                work_size: int | None = WORK_SIZE,
                emphasis: str | Path | np.ndarray | None = None) -> Iterator[Painting]:
    """Paint a sequence of frames, coherent in time, yielding one Painting per frame.

    Parameters
    ----------
    frames : iterable of ndarray
        H x W x 3 uint8 RGB frames, all of one size; read one at a time.
    style : str, Path or Style
        A built-in style name, a TOML style file or a :class:`~painterly_vec.Style`.
    seed : int
        Keys every random choice; a stroke keeps its choices from frame to frame.
    coherence : {"flow", "paint-over", "independent"}
        How a frame follows the last: strokes carried along the optical flow, kept in place
        and painted over where the video changed, or each frame painted afresh.
    keyframe_every : int, optional
        Start a fresh painting every this many frames.
    work_size : int or None
        Frames larger than this are painted at it (see :class:`VideoPainter`).
    emphasis : "auto", path or ndarray, optional
        Where fine strokes go (see :class:`VideoPainter`).

    Returns
    -------
    iterator of Painting
        Each frame's painting, as soon as it is painted.

    Examples
    --------
    >>> import numpy as np
    >>> frames = [np.full((24, 32, 3), 120, dtype=np.uint8)] * 3
    >>> svgs = [p.to_svg() for p in paint_video(frames, "impressionist", seed=1)]
    >>> svgs[1] == svgs[2]
    True
    """
    painter = VideoPainter(style, seed=seed, coherence=coherence, keyframe_every=keyframe_every,
                           work_size=work_size, emphasis=emphasis)
    for frame in frames:
        yield painter.step(frame, render=False).painting
