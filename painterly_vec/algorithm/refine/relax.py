"""Relaxation (after Hertzmann's "Paint by Relaxation", 2001): changes to strokes tried one
by one, each kept only when it brings the painting nearer to the photo.

A move changes one stroke, or swaps one for another in the same layer, and is judged on the
boxes it changes alone: those are drawn again from the strokes that reach them, and the move
is kept when their squared error against the photo falls. The moves, in the shares their
worth earned in trials:

* **replace**: the layer's least-shown stroke dropped, a new one traced from a pixel where
  that layer is on top (or nothing is), drawn in proportion to its error (alone, while strokes
  left hidden by the earlier steps keep the painting under its budget);
* **shift**: a stroke moved by up to its radius;
* **shorten**: a stroke's first or last control point dropped (never below the style's
  ``min_length``);
* **bend**: one control point moved by up to the radius.

Lines and dots (styles whose strokes are not curves) are only shifted: their shape is the
style's. A changed stroke's colour is fitted to the photo under its coverage where its layer
shows. Strokes stay their layer's brush, and a replacement keeps its layer's count. The moves
come from the seed in a fixed count; which are kept depends on that count alone, never on
the clock.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ...strokes.shape import StrokeShape
from ...style import Style
from ..reference import Reference
from .colors import Shown, shown, squared_error
from .replan import difference, traced
from .strokes import Strokes

ROUND_MOVES = 250  # moves a round: the new strokes' places are drawn as it starts
# Moves between readings of what shows: new strokes hide old ones, which become the next
# victims (an id buffer and a render: about 0.2 s at 1200 x 800, a tenth of the moves' time).
REFRESH_MOVES = 4000
# The moves' shares: replacing pays most (docs/benchmarks.md#refining: 20,000 moves on
# astronaut gained 1.75 dB replacing alone, 1.35 dB at 0.45 / 0.25 / 0.15 / 0.15).
KINDS = (("replace", 0.75), ("shift", 0.1), ("shorten", 0.05), ("bend", 0.1))
_BOUNDS = np.cumsum([share for _, share in KINDS])
RELAX_KEY = 0x7265_6C61_78  # keys the moves' random numbers apart from the painting's

Box = tuple[int, int, int, int]


class Relaxation:
    """The working image, its error against ``target`` and the moves tried on ``strokes``."""

    def __init__(self, strokes: Strokes, target: np.ndarray, references: list[Reference],
                 style: Style, budget: int, seen: Shown | None = None) -> None:
        self.strokes, self.target, self.budget = strokes, target, budget
        self.references, self.style = references, style
        self.kept = dict.fromkeys((name for name, _ in KINDS), 0)
        self._traced: dict[int, list[np.ndarray]] = {}  # this round's new strokes, by layer
        # Lines and dots have their shape from the style: they are only moved.
        self._kinds = ("shift",) if style.stroke is not StrokeShape.SPLINE else None
        self._refresh(seen)

    def _refresh(self, seen: Shown | None = None) -> None:
        """Read which strokes show, and draw the working image anew: the victims are chosen
        (the hidden first, so that a judged move puts each to use again), and the new strokes
        placed, from what shows now."""
        strokes = self.strokes
        self.seen = seen = shown(strokes) if seen is None else seen
        self.count = strokes.count  # the strokes kept
        # Per layer, the working image as the layers before it draw it: a move in a layer is
        # drawn from there, and a kept one passes its box on to the layers after.
        self.below = [np.empty_like(self.target)]
        self.below[0][:] = strokes.canvas
        height, width = self.target.shape[:2]
        self.render = strokes.draw_box(0, 0, width, height, between=self.below)
        self.error = squared_error(self.render, self.target)
        self.total = int(self.error.sum())
        self._victims = [np.flatnonzero(held.alive[: held.count])[
            np.argsort(counts[held.alive[: held.count]], kind="stable")]
            for held, counts in zip(strokes.layers, seen.pixels, strict=True)]
        self._next_victim = [0] * len(strokes.layers)
        self._differences: dict[int, np.ndarray] = {}

    def run(self, moves: int, seed: int, on_round: Callable[[int], None] | None = None,
            round_moves: int = ROUND_MOVES, refresh_moves: int = REFRESH_MOVES) -> None:
        """Try ``moves`` moves drawn from ``seed``, in rounds of ``round_moves``, reading
        what shows again every ``refresh_moves``; ``on_round(done)`` after each round."""
        random = np.random.default_rng(np.random.SeedSequence([seed, RELAX_KEY]))
        for first in range(0, moves, round_moves):
            if first and first % refresh_moves == 0:
                self._refresh()
            if not self.count:
                return
            # A round's numbers drawn as it starts: the stream of one draw of them all.
            numbers = random.random((min(round_moves, moves - first), 6))
            kinds = np.minimum(np.searchsorted(_BOUNDS, numbers[:, 0], side="right"),
                               len(KINDS) - 1)
            layer_counts = np.cumsum([len(victims) for victims in self._victims])
            layers = np.searchsorted(layer_counts, numbers[:, 1] * layer_counts[-1],
                                     side="right")
            self._trace_round(kinds == 0, layers, numbers[:, 2])
            self._live = [(number, np.flatnonzero(held.alive[: held.count]))
                          for number, held in enumerate(self.strokes.layers)]
            self._live_counts = np.cumsum([len(index) for _, index in self._live])
            for kind, layer, u in zip(kinds, layers, numbers, strict=True):
                if kind == 0:
                    self._replace(int(layer))
                else:
                    self._change(KINDS[kind][0], u)
            self.strokes.compact()
            if on_round is not None:
                on_round(first + len(numbers))

    def _trace_round(self, replacing: np.ndarray, layers: np.ndarray, u: np.ndarray) -> None:
        """Trace the new strokes of a round's replace moves at once (a layer's in one call),
        from pixels drawn in proportion to their error as the round starts, among those where
        the layer is on top or nothing is: a finer layer's new strokes do not start over the
        larger brushes' strokes, which keep their part of the painting."""
        self._traced = {}
        width = self.error.shape[1]
        for layer in np.unique(layers[replacing]):
            own = np.isin(self.seen.layer, (-1, layer))
            weights = np.cumsum(np.where(own, self.error, 0).ravel())
            if not weights[-1]:
                continue
            drawn = (u[replacing & (layers == layer)] * weights[-1]).astype(np.int64)
            pixels = np.minimum(np.searchsorted(weights, drawn, side="right"), len(weights) - 1)
            starts = np.column_stack([pixels % width + 0.5, pixels // width + 0.5])
            points, offsets = traced(self.strokes, int(layer), starts, self.references[layer],
                                     self._difference(int(layer)), self.style)
            self._traced[int(layer)] = [points[offsets[i] : offsets[i + 1]]
                                        for i in range(len(starts))][::-1]

    # -- the moves --------------------------------------------------------------------------

    def _pick(self, u: float) -> tuple[int, int] | None:
        """A stroke drawn uniformly from those kept as the round started (None: one a move
        of the round has dropped since)."""
        counts = self._live_counts
        chosen = min(int(u * counts[-1]), int(counts[-1]) - 1)
        slot = int(np.searchsorted(counts, chosen, side="right"))
        layer, live = self._live[slot]
        index = int(live[chosen - (int(counts[slot - 1]) if slot else 0)])
        return (layer, index) if self.strokes.layers[layer].alive[index] else None

    def _change(self, kind: str, u: np.ndarray) -> None:
        if self._kinds is not None and kind not in self._kinds:
            return
        picked = self._pick(u[1])
        if picked is None:
            return
        layer, index = picked
        points = self.strokes.points(layer, index)
        radius = self.strokes.layers[layer].radius
        if kind == "shift":
            points += (u[2:4] - 0.5) * 2 * radius
        elif kind == "bend":
            points[min(int(u[2] * len(points)), len(points) - 1)] += (u[3:5] - 0.5) * 2 * radius
        else:  # shorten
            if len(points) - 1 < max(1, self.style.min_length):
                return
            points = points[1:] if u[2] < 0.5 else points[:-1]
        width, height = self.strokes.source_size
        np.clip(points, 0, (width, height), out=points)
        held = self.strokes.layers[layer]
        span, box, color = (held.starts[index], held.ends[index]), held.boxes[index].copy(), \
            held.colors[index].copy()
        pool = self.strokes.pool.size

        def undo() -> None:
            held.starts[index], held.ends[index] = span
            held.boxes[index], held.colors[index] = box, color
            self.strokes.pool.size = pool

        self.strokes.set_points(layer, index, points)
        self._fit_color(layer, index)
        if self._judge(layer, self._regions(box, held.boxes[index]), undo):
            self.kept[kind] += 1

    def _replace(self, layer: int) -> None:
        traced = self._traced.get(layer)
        if not traced:
            return
        # Below the budget (strokes left hidden by earlier steps) a stroke is added alone.
        victim = self._victim(layer) if self.count >= self.budget else None
        if victim is None and self.count >= self.budget:
            return
        held = self.strokes.layers[layer]
        pool, count = self.strokes.pool.size, held.count
        points = traced.pop()
        added = self.strokes.add(layer, points, np.array([0, len(points)]),
                                 np.zeros((1, 3), np.uint8))
        if victim is not None:
            held.alive[victim] = False
        self._fit_color(layer, added)

        def undo() -> None:
            if victim is not None:
                held.alive[victim] = True
            held.count, held.added = count, held.added - 1
            self.strokes.pool.size = pool

        changed = held.boxes[added] if victim is None else held.boxes[victim]
        if self._judge(layer, self._regions(changed, held.boxes[added]), undo):
            self.kept["replace"] += 1
            self.count += victim is None

    def _victim(self, layer: int) -> int | None:
        """The layer's next stroke in order of fewest pixels shown (at the start), kept still."""
        victims, held = self._victims[layer], self.strokes.layers[layer]
        for _ in range(len(victims)):
            index = int(victims[self._next_victim[layer] % len(victims)])
            self._next_victim[layer] += 1
            if held.alive[index]:
                return index
        return None

    def _difference(self, layer: int) -> np.ndarray:
        """The layer's |reference - canvas| the tracer stops on (made at its first use after
        a refresh)."""
        if layer not in self._differences:
            self._differences[layer] = difference(self.render, self.references[layer],
                                                  self.style)
        return self._differences[layer]

    # -- judging ----------------------------------------------------------------------------

    def _fit_color(self, layer: int, index: int) -> None:
        """The stroke's colour: the photo's under its coverage where its layer shows, less
        what its opacity lets through of the layers before (its own layer's strokes under it
        are not counted)."""
        held = self.strokes.layers[layer]
        left, top, right, bottom = self._clipped(held.boxes[index])
        if left >= right or top >= bottom or held.opacity <= 0:
            return
        coverage = self.strokes.coverage(layer, index, (left, top, right, bottom)).astype(
            np.int64)
        coverage *= self.seen.layer[top:bottom, left:right] <= layer
        weight = int(coverage.sum())
        if not weight:
            return
        photo = np.einsum("yx,yxc->c", coverage, self.target[top:bottom, left:right]
                          .astype(np.int64))
        under = np.einsum("yx,yxc->c", coverage, self.below[layer][top:bottom, left:right]
                          .astype(np.int64))
        color = (photo - (1.0 - held.opacity) * under) / (held.opacity * weight)
        held.colors[index] = np.clip(np.rint(color), 0, 255).astype(np.uint8)

    def _clipped(self, box: np.ndarray) -> Box:
        height, width = self.error.shape
        return (max(0, int(np.floor(box[0]))), max(0, int(np.floor(box[1]))),
                min(width, int(np.ceil(box[2]))), min(height, int(np.ceil(box[3]))))

    def _regions(self, before: np.ndarray, after: np.ndarray) -> list[Box]:
        """The boxes a move changes: its strokes' before and after, one if they meet."""
        a, b = self._clipped(before), self._clipped(after)
        if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
            return [(min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]), max(a[3], b[3]))]
        return [box for box in (a, b) if box[0] < box[2] and box[1] < box[3]]

    def _judge(self, layer: int, regions: list[Box], undo: Callable[[], None]) -> bool:
        """Keep the change made to ``layer`` if the regions' error fell (drawn again from that
        layer on), else ``undo`` it."""
        drawn, errors, betweens = [], [], []
        for left, top, right, bottom in regions:
            between: list[np.ndarray] = []
            image = self.strokes.draw_box(left, top, right, bottom, first_layer=layer,
                                          base=self.below[layer][top:bottom, left:right],
                                          between=between)
            drawn.append(image)
            betweens.append(between)
            errors.append(squared_error(image, self.target[top:bottom, left:right]))
        before = sum(int(self.error[top:bottom, left:right].sum())
                     for left, top, right, bottom in regions)
        after = sum(int(error.sum()) for error in errors)
        if after >= before:
            undo()
            return False
        for image, error, between, box in zip(drawn, errors, betweens, regions, strict=True):
            self._keep(layer, box, image, error, between)
        self.total += after - before
        return True

    def _keep(self, layer: int, box: Box, image: np.ndarray, error: np.ndarray,
              between: list[np.ndarray]) -> None:
        """A kept move's box written into the render, the error and the images below the
        layers after ``layer``."""
        left, top, right, bottom = box
        self.render[top:bottom, left:right] = image
        self.error[top:bottom, left:right] = error
        for number, below in enumerate(between, start=layer + 1):
            self.below[number][top:bottom, left:right] = below
