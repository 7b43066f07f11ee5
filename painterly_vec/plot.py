"""Pen plotter output: pen sets, colour quantization, stroke order, and pen passes that fill.

A plotter draws a layer per pen, each path as one pen-down line, so a painting for it is
re-cut into one group per pen (:func:`assign_pens`), each group ordered to keep the pen-up
travel short (:func:`plot_order`), and optionally each brush stroke replaced by parallel passes
of the pen that cover what the brush covered (:func:`fill_passes`).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from .errors import OptionError, shown
from .hexcolors import parse_hex
from .model import Layer
from .page import parse_length
from .spline import to_beziers

DEFAULT_PEN_MM = 0.5


@dataclass(frozen=True)
class Pen:
    """A plotter pen: a name, an ink colour (RGB 0..255) and a line width in millimetres.

    ``width_mm`` None means the width is set elsewhere (``--fill-pen`` or the default).
    """

    name: str
    color: tuple[int, int, int]
    width_mm: float | None = None


def parse_color(text, where: str) -> tuple[int, int, int]:
    """An ``#rrggbb`` colour as an RGB tuple; :class:`OptionError` naming ``where`` otherwise."""
    color = parse_hex(text)
    if color is None:
        raise OptionError(f"{where}: colour {shown(text)} is not #rrggbb")
    return color


def load_pens(path: Path) -> tuple[Pen, ...]:
    """The pens of a TOML file: ``[[pen]]`` tables with ``name``, ``color`` and ``width``.

    ``width`` is a length such as ``"0.3mm"`` or a number of millimetres, and may be left out.

    Examples
    --------
    A file for two pens::

        [[pen]]
        name = "black"
        color = "#000000"
        width = "0.3mm"

        [[pen]]
        name = "red"
        color = "#d02020"
    """
    path = Path(path)
    if not path.is_file():
        raise OptionError(f"pen file {str(path)!r} does not exist")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise OptionError(f"pen file {str(path)!r} is not TOML ({error})") from None
    except RecursionError:  # tomllib reads nested arrays and tables recursively
        raise OptionError(f"pen file {str(path)!r} is nested too deeply to read") from None
    tables = data.get("pen")
    if not isinstance(tables, list) or not tables:
        raise OptionError(f"pen file {str(path)!r} defines no pens (it needs [[pen]] tables)")
    pens = []
    for number, table in enumerate(tables, start=1):
        where = f"pen file {str(path)!r}, pen {number}"
        if not isinstance(table, dict):
            raise OptionError(f"{where} is {shown(table)}, not a table of name, color and width")
        unknown = set(table) - {"name", "color", "width"}
        if unknown:
            raise OptionError(f"{where}: unknown key {shown(sorted(unknown)[0])} "
                             "(a pen has name, color, width)")
        name = table.get("name", f"pen {number}")
        if not isinstance(name, str) or not name.strip():
            raise OptionError(f"{where}: name must be a non-empty string")
        color = parse_color(table.get("color"), f"{where} ({name})")
        width = table.get("width")
        if width is not None:
            if isinstance(width, bool) or not isinstance(width, int | float | str):
                raise OptionError(f"{where} ({name}): width {shown(width)} is not a length")
            width = parse_length(str(width), what=f"{where} ({name}) width",
                                 default_unit="mm").mm
        pens.append(Pen(name=name.strip(), color=color, width_mm=width))
    return tuple(pens)


def to_lab(rgb: np.ndarray) -> np.ndarray:
    """CIE L*a*b* (L in 0..100) of RGB colours (m x 3, 0..255)."""
    values = np.asarray(rgb, dtype=np.float32).reshape(1, -1, 3) / 255.0
    return cv2.cvtColor(values, cv2.COLOR_RGB2Lab)[0].astype(np.float64)


def _from_lab(lab: np.ndarray) -> np.ndarray:
    rgb = cv2.cvtColor(lab.astype(np.float32).reshape(1, -1, 3), cv2.COLOR_Lab2RGB)[0]
    return np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)


def quantize_colors(colors: np.ndarray, count: int, *, seed: int = 0,
                    iterations: int = 50) -> np.ndarray:
    """``count`` pen colours (count x 3 uint8) for stroke colours, by k-means in CIE Lab.

    Each distinct colour weighs as many strokes as have it; centres start by k-means++ from
    ``np.random.default_rng(seed)``. Raises :class:`OptionError` when there are fewer distinct
    colours than pens.
    """
    unique, weights = np.unique(np.asarray(colors, np.uint8).reshape(-1, 3), axis=0,
                                return_counts=True)
    if count < 1:
        raise OptionError(f"--pens {count}: a plot needs at least one pen")
    if count > len(unique):
        raise OptionError(f"--pens {count}: more pens than the {len(unique)} distinct stroke "
                         "colours of the painting")
    lab, weights = to_lab(unique), weights.astype(np.float64)
    rng = np.random.default_rng(seed)
    centres = [lab[rng.choice(len(lab), p=weights / weights.sum())]]
    for _ in range(1, count):
        gap = np.min(((lab[:, None] - np.array(centres)[None]) ** 2).sum(-1), axis=1) * weights
        centres.append(lab[rng.choice(len(lab), p=gap / gap.sum())])
    centres = np.array(centres)
    for _ in range(iterations):
        label = np.argmin(((lab[:, None] - centres[None]) ** 2).sum(-1), axis=1)
        totals = np.zeros_like(centres)
        np.add.at(totals, label, lab * weights[:, None])
        mass = np.bincount(label, weights=weights, minlength=count)
        moved = np.where(mass[:, None] > 0, totals / np.maximum(mass, 1e-12)[:, None], centres)
        if np.allclose(moved, centres, atol=1e-6):
            break
        centres = moved
    # Lightest first: plotted in that order, dark inks go over light ones, as a painter's
    # dark details go over the broad light strokes.
    return _from_lab(centres[np.argsort(-centres[:, 0], kind="stable")])


def assign_pens(colors: np.ndarray, pens: tuple[Pen, ...]) -> np.ndarray:
    """For each colour (m x 3), the index of the pen whose ink is nearest in CIE Lab."""
    lab = to_lab(colors)
    inks = to_lab(np.array([p.color for p in pens]))
    return np.argmin(((lab[:, None] - inks[None]) ** 2).sum(-1), axis=1)


@dataclass(frozen=True, eq=False)
class Paths:
    """Pen paths packed like a layer: path i is ``points[offsets[i]:offsets[i + 1]]``.

    ``splines`` tells whether the points are B-spline control points (written as Beziers) or
    a polyline; ``radii`` is each path's brush radius, ``colors`` its colour.
    """

    points: np.ndarray
    offsets: np.ndarray
    colors: np.ndarray
    radii: np.ndarray
    splines: bool

    def __len__(self) -> int:
        return len(self.offsets) - 1

    @property
    def starts(self) -> np.ndarray:
        return self.points[self.offsets[:-1]]

    @property
    def ends(self) -> np.ndarray:
        return self.points[self.offsets[1:] - 1]

    @classmethod
    def concatenate(cls, parts: list[Paths], splines: bool) -> Paths:
        if not parts:
            return cls(np.zeros((0, 2)), np.zeros(1, np.int64), np.zeros((0, 3), np.uint8),
                       np.zeros(0), splines)
        lengths = np.concatenate([np.diff(p.offsets) for p in parts])
        return cls(points=np.concatenate([p.points for p in parts]),
                   offsets=np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64),
                   colors=np.concatenate([p.colors for p in parts]),
                   radii=np.concatenate([p.radii for p in parts]), splines=splines)

    def select(self, order: np.ndarray, flipped: np.ndarray | None = None) -> Paths:
        """The paths ``order`` names, in that order, those with ``flipped`` set reversed.

        Reversing the control points of a clamped uniform B-spline gives the same curve run
        backwards, so splines and polylines reverse alike.
        """
        order = np.asarray(order, dtype=np.int64)
        flipped = np.zeros(len(order), bool) if flipped is None else np.asarray(flipped, bool)
        lengths = np.diff(self.offsets)[order]
        offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int64)
        step = np.repeat(np.where(flipped, -1, 1), lengths)
        first = np.repeat(np.where(flipped, self.offsets[order + 1] - 1, self.offsets[order]),
                          lengths)
        within = np.arange(offsets[-1]) - np.repeat(offsets[:-1], lengths)
        return Paths(self.points[first + step * within], offsets, self.colors[order],
                     self.radii[order], self.splines)


def layer_paths(layer: Layer, index: np.ndarray | None = None) -> Paths:
    """A layer's strokes (or those at ``index``) as spline paths."""
    full = Paths(layer.points, layer.offsets, layer.colors,
                 np.full(len(layer), layer.radius), splines=True)
    return full if index is None else full.select(index)


def pen_up_travel(paths: Paths) -> float:
    """The pen-up distance of drawing the paths in order: end of one to start of the next."""
    if len(paths) < 2:
        return 0.0
    return float(np.linalg.norm(paths.starts[1:] - paths.ends[:-1], axis=1).sum())


def _nearest_neighbour(starts: np.ndarray, ends: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Greedy order from the origin: always the nearest free path end, drawn from that end.

    Path ends are looked up in a k-d tree, rebuilt without the taken paths once they are half
    of it, so a step costs about log n rather than n.
    """
    from scipy.spatial import cKDTree

    count = len(starts)
    order = np.empty(count, np.int64)
    flipped = np.zeros(count, bool)
    # End j of the tree is path j % count's start (j < count) or its end.
    points = np.concatenate([starts, ends])
    free = np.ones(count, bool)
    alive = np.arange(2 * count)
    tree = cKDTree(points) if count else None
    taken_since = 0
    here = np.zeros(2)
    for step in range(count):
        k = 8
        while True:
            _, found = tree.query(here, k=min(k, len(alive)))
            candidates = alive[np.atleast_1d(found)]
            open_ = free[candidates % count]
            if open_.any():
                end = int(candidates[np.argmax(open_)])
                break
            k *= 4
        path, flip = end % count, end >= count
        order[step], flipped[step] = path, flip
        here = starts[path] if flip else ends[path]
        free[path] = False
        taken_since += 2
        if taken_since * 2 > len(alive) and free.any():
            alive = alive[free[alive % count]]
            tree, taken_since = cKDTree(points[alive]), 0
    return order, flipped


def _two_opt(starts: np.ndarray, ends: np.ndarray, budget: int) -> tuple[np.ndarray, np.ndarray]:
    """Improve an open route of oriented paths by segment reversals (2-opt).

    Reversing positions i..j runs those paths backwards in reverse order, which changes only
    the two pen-up moves at the segment's ends (the moves inside keep their lengths). Each
    position i tries every j at once and takes the best gain. ``budget`` caps the pairs tried:
    a deterministic stand-in for a time limit, so that the same input gives the same order.
    """
    count = len(starts)
    s, e = starts.copy(), ends.copy()
    order, flipped = np.arange(count), np.zeros(count, bool)
    # hop[k]: the pen-up move after position k (none after the last).
    hop = np.append(np.linalg.norm(s[1:] - e[:-1], axis=1), 0.0)
    work, improved = 0, True
    while improved and work < budget:
        improved = False
        for i in range(count):
            # Gains of reversing i..j for j = i .. count - 1.
            new_out = np.append(np.hypot(*(s[i + 1 :] - s[i]).T), 0.0)
            gain = hop[i:] - new_out
            if i:
                gain += np.linalg.norm(s[i] - e[i - 1]) - np.hypot(*(e[i:] - e[i - 1]).T)
            best = int(np.argmax(gain))
            work += count - i
            if gain[best] > 1e-9:
                k = i + best + 1
                s[i:k], e[i:k] = e[i:k][::-1].copy(), s[i:k][::-1].copy()
                order[i:k] = order[i:k][::-1].copy()
                flipped[i:k] = ~flipped[i:k][::-1]
                hop[i : k - 1] = hop[i : k - 1][::-1].copy()
                for edge in (i - 1, k - 1):
                    if 0 <= edge < count - 1:
                        hop[edge] = np.linalg.norm(s[edge + 1] - e[edge])
                improved = True
            if work >= budget:
                break
    return order, flipped


def plot_order(paths: Paths, *, budget: int = 10_000_000) -> Paths:
    """The paths reordered, and some reversed, to shorten the pen-up travel between them.

    Nearest neighbour from the origin, trying both ends of every path, then 2-opt within
    ``budget`` pair evaluations (about a second on this project's reference machine).
    """
    if len(paths) < 2:
        return paths
    order, flipped = _nearest_neighbour(paths.starts, paths.ends)
    greedy = paths.select(order, flipped)
    order, flipped = _two_opt(greedy.starts, greedy.ends, budget)
    return greedy.select(order, flipped)


def fill_passes(paths: Paths, pen_width: float, *, samples: int = 4) -> Paths:
    """Each spline path as one polyline of parallel passes that fills its brush stroke.

    A stroke of radius R needs ceil(2 R / w) passes of a pen of width w, spread so the outer
    passes' edges lie on the stroke's edges; each pass runs past the ends as far as the round
    cap reaches at its offset, and passes alternate direction so the pen goes down once per
    stroke. A one-point stroke (a disc) becomes concentric circles joined inwards.
    """
    if not paths.splines:
        raise ValueError("fill_passes takes brush strokes (spline paths), not polylines")
    if not pen_width > 0:
        raise ValueError(f"pen_width = {pen_width!r} must be positive")
    parts, where = [], []
    lengths = np.diff(paths.offsets)
    for radius in np.unique(paths.radii):
        for n in np.unique(lengths[paths.radii == radius]):
            index = np.nonzero((paths.radii == radius) & (lengths == n))[0]
            rows = paths.offsets[index][:, None] + np.arange(n)[None, :]
            control = paths.points[rows]
            if n == 1:
                points = _disc_passes(control[:, 0], float(radius), pen_width)
            else:
                points = _curve_passes(to_beziers(control), float(radius), pen_width, samples)
            parts.append(points)
            where.append(index)
    index = np.concatenate(where) if where else np.zeros(0, np.int64)
    sizes = np.zeros(len(paths), np.int64)
    sizes[index] = np.concatenate([np.full(len(p), p.shape[1]) for p in parts]) if parts else []
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    points = np.zeros((offsets[-1], 2))
    for idx, block in zip(where, parts, strict=True):
        rows = offsets[idx][:, None] + np.arange(block.shape[1])[None, :]
        points[rows] = block
    return Paths(points, offsets, paths.colors, paths.radii, splines=False)


def _sample(beziers: np.ndarray, samples: int) -> np.ndarray:
    """Points along each Bezier chain (m x (3 k + 1) x 2) -> m x (k samples + 1) x 2."""
    t = np.linspace(0.0, 1.0, samples, endpoint=False)
    basis = np.stack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3], axis=1)
    k = (beziers.shape[1] - 1) // 3
    segments = beziers[:, 3 * np.arange(k)[:, None] + np.arange(4)]  # m x k x 4 x 2
    along = np.einsum("tc,mkcd->mktd", basis, segments).reshape(len(beziers), -1, 2)
    return np.concatenate([along, beziers[:, -1:]], axis=1)


def _curve_passes(beziers: np.ndarray, radius: float, width: float, samples: int) -> np.ndarray:
    line = _sample(beziers, samples)
    tangent = np.gradient(line, axis=1)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=2, keepdims=True), 1e-9)
    normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=2)
    count = max(1, int(np.ceil(2 * radius / width - 1e-9)))
    reach = max(radius - width / 2, 0.0)
    offsets = np.linspace(-reach, reach, count) if count > 1 else np.zeros(1)
    runs = []
    for j, d in enumerate(offsets):
        cap = max(np.sqrt(max(radius**2 - d**2, 0.0)) - width / 2, 0.0)
        body = line + d * normal
        head = body[:, :1] - cap * tangent[:, :1]
        tail = body[:, -1:] + cap * tangent[:, -1:]
        run = np.concatenate([head, body, tail], axis=1)
        runs.append(run if j % 2 == 0 else run[:, ::-1])
    return np.concatenate(runs, axis=1)


def _disc_passes(centres: np.ndarray, radius: float, width: float) -> np.ndarray:
    reach = max(radius - width / 2, 0.0)
    rings = int(np.ceil(reach / width - 1e-9)) if reach > 0 else 0
    angle = np.linspace(0.0, 2 * np.pi, 25)
    circle = np.stack([np.cos(angle), np.sin(angle)], axis=1)
    radii = np.linspace(reach, 0.0, rings + 1)[:-1]
    ring_points = np.concatenate([(radii[:, None, None] * circle[None]).reshape(-1, 2),
                                  np.zeros((1, 2))])
    return centres[:, None, :] + ring_points[None]
