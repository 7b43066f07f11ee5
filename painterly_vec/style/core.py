"""The :class:`Style` value: its parameters, their ranges and choices, and the checks that
hold every value to them (an error names the key, the value and the allowed range)."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, fields
from typing import Any

from ..base.hexcolors import hex_color, parse_hex, rgb
from ..base.limits import MAX_LAYERS, MAX_RADIUS, MIN_RADIUS
from ..base.text import unsafe
from ..errors import Setting, StyleError, shown
from ..strokes.shape import STROKE_SHAPES, StrokeShape

SMOOTHINGS = ("gaussian", "diffusion")
DISTANCES = ("rgb", "luv")
# How the paper is read: as its author's program paints ("author") or as its text says ("text").
READINGS = ("author", "text")
JITTERS = ("jitter_h", "jitter_s", "jitter_v", "jitter_r", "jitter_g", "jitter_b")

# Numeric ranges as (low, high, low_inclusive); high is always inclusive.
RANGES: dict[str, tuple[float, float, bool]] = {
    "threshold": (0.0, 1e6, True),
    "curvature": (0.0, 2.0, False),
    "blur": (0.0, 8.0, True),
    "opacity": (0.0, 1.0, False),
    "grid": (0.0, 8.0, False),
    "min_length": (0, 10_000, True),
    "emphasis": (0.0, 1.0, True),
    "max_length": (0, 10_000, True),
    **{name: (0.0, 1.0, True) for name in JITTERS},
}
FLOAT_KEYS = [key for key in RANGES if not key.endswith("_length")]
CHOICES = {"stroke": STROKE_SHAPES, "smoothing": SMOOTHINGS, "distance": DISTANCES,
            "blur_kernel": READINGS, "cell_test": READINGS, "curve_filter": READINGS,
            "stop_test": READINGS}
_BRUSH_KEYS = ("smallest_radius", "brushes", "size_ratio")


@dataclass(frozen=True)
class Style:
    """The parameters of one painting style.

    Attributes mirror the paper's symbols: ``threshold`` is T, ``radii`` are R_n..R_1 (largest
    first), ``curvature`` is f_c, ``blur`` is f_sigma, ``opacity`` is alpha, ``grid`` is f_g.
    ``blur_kernel``, ``cell_test``, ``curve_filter`` and ``stop_test`` choose between the
    author's program ("author", the look of the paper's figures) and the paper's text ("text");
    see :mod:`painterly_vec.algorithm.reference`, :mod:`~painterly_vec.algorithm.planner` and
    :mod:`~painterly_vec.algorithm.trace`. The canvas starts as the author's warm off-white.

    Parameters
    ----------
    name, description : str
        What the style is called and what it is for.
    threshold, radii, curvature, blur, opacity, grid, ...
        One field per style key, each with its meaning, range and default in
        ``docs/styles.md`` (and ``painterly-vec style show NAME``).

    Examples
    --------
    >>> from painterly_vec import Style, load_style
    >>> load_style("expressionist").with_overrides({"threshold": 60}).threshold
    60.0
    >>> Style().radii
    (8.0, 4.0, 2.0)
    """

    name: str = "Custom"
    description: str = ""
    threshold: float = 100.0
    radii: tuple[float, ...] = (8.0, 4.0, 2.0)
    curvature: float = 1.0
    blur: float = 0.5
    opacity: float = 1.0
    grid: float = 1.0
    min_length: int = 4
    max_length: int = 16
    jitter_h: float = 0.0
    jitter_s: float = 0.0
    jitter_v: float = 0.0
    jitter_r: float = 0.0
    jitter_g: float = 0.0
    jitter_b: float = 0.0
    stroke: StrokeShape = StrokeShape.SPLINE  # given as its text, "spline", "circle" or "line"
    smoothing: str = "gaussian"
    distance: str = "rgb"
    blur_kernel: str = "author"
    cell_test: str = "author"
    curve_filter: str = "author"
    stop_test: str = "author"
    canvas: tuple[int, int, int] = (255, 243, 221)
    emphasis: float = 1.0  # how strongly an emphasis map moves the threshold (none without one)

    def __post_init__(self) -> None:
        for key, (low, high, low_inclusive) in RANGES.items():
            check_range(key, getattr(self, key), low, high, low_inclusive)
        for key in ("min_length", "max_length"):
            if not isinstance(getattr(self, key), int):
                low, high, _ = RANGES[key]
                raise StyleError(f"{key} = {shown(getattr(self, key))} must be a whole number in "
                                 f"[{low:g}, {high:g}]")
        for key in ("name", "description"):
            if not isinstance(getattr(self, key), str):
                raise StyleError(f"{key} = {shown(getattr(self, key))} must be a text string")
        if self.min_length > self.max_length:
            raise StyleError(
                f"min_length = {self.min_length} is larger than max_length = {self.max_length}"
            )
        for key, choices in CHOICES.items():
            value = getattr(self, key)
            if value not in choices:
                raise StyleError(f"{key} = {shown(value)} is not one of {', '.join(choices)}")
        object.__setattr__(self, "stroke", StrokeShape(self.stroke))
        object.__setattr__(self, "radii", _parse_radii(self.radii))
        object.__setattr__(self, "canvas", parse_color(self.canvas, "canvas"))

    @property
    def has_jitter(self) -> bool:
        return any(getattr(self, name) > 0 for name in JITTERS)

    def with_overrides(self, overrides: dict[str, Any]) -> Style:
        """This style with some parameters replaced, validated like a style file.

        One brush key alone (``brushes``, ``smallest_radius`` or ``size_ratio``) starts from
        this style's radii; ``radii`` with any of them is refused (two answers to one question).

        Parameters
        ----------
        overrides : dict
            Style keys and their new values, as a style file gives them.

        Returns
        -------
        Style
            A new style; :class:`StyleError`, said of the overrides, if one cannot be used.

        Examples
        --------
        >>> Style().with_overrides({"brushes": 2}).radii
        (4.0, 2.0)
        """
        source = Setting("overrides")  # a setting, so that a command line can give its flag
        try:
            _check_one_brush_form(overrides)
        except StyleError as error:
            raise _from(source, error) from None
        return from_mapping({**as_mapping(self), **overrides}, source, radii_given=False)

    def to_toml(self) -> str:
        """The style as a TOML document that :func:`load_style` reads back unchanged.

        Returns
        -------
        str
            A ``key = value`` line per field, the canvas as a hex colour.

        Examples
        --------
        >>> Style().to_toml().splitlines()[:3]
        ['name = "Custom"', 'description = ""', 'threshold = 100']
        """
        lines = []
        for key, value in as_mapping(self).items():
            if key == "canvas":
                value = hex_color(value)
            lines.append(f"{key} = {_toml_value(value)}")
        return "\n".join(lines) + "\n"


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def check_range(key: str, value: Any, low: float, high: float, low_inclusive: bool,
                setting: bool = False) -> None:
    """:class:`StyleError` unless ``value`` is a number in the range; ``setting`` when ``key``
    is a setting (of a function, as ``t``) rather than a style key."""
    allowed = f"{'[' if low_inclusive else '('}{low:g}, {high:g}]"
    named = Setting(key, shown(value)) if setting else f"{key} = {shown(value)}"
    if not _is_number(value) or math.isnan(value):
        raise StyleError(named, f" must be a number in {allowed}")
    inside = (value >= low if low_inclusive else value > low) and value <= high
    if not inside:
        raise StyleError(named, f" is out of range; allowed: {allowed}")


def _parse_radii(radii: Any) -> tuple[float, ...]:
    if _is_number(radii):
        radii = [radii]
    if not isinstance(radii, list | tuple) or not radii:
        raise StyleError(f"radii = {shown(radii)} must be a non-empty list of brush radii")
    if len(radii) > MAX_LAYERS:
        raise StyleError(f"radii holds {len(radii):,} brushes, more than the {MAX_LAYERS} a style "
                         "may have")
    for radius in radii:
        check_range("radii", radius, MIN_RADIUS, MAX_RADIUS, True)
    return tuple(sorted({float(r) for r in radii}, reverse=True))


def parse_color(value: Any, key: str) -> tuple[int, int, int]:
    """A colour as a style gives it.

    Parameters
    ----------
    value : str or sequence of int
        ``"#rrggbb"`` (the ``#`` may be left out) or three numbers in 0..255.
    key : str
        The key error messages name.

    Returns
    -------
    tuple of int
        (r, g, b).

    Examples
    --------
    >>> parse_color("#ff8000", "canvas"), parse_color([1, 2, 3], "canvas")
    ((255, 128, 0), (1, 2, 3))
    """
    if isinstance(value, str):
        color = parse_hex(value if value.startswith("#") else f"#{value}")
        if color is None:
            raise StyleError(f"{key} = {shown(value)} is not a colour; use '#rrggbb'")
        return color
    if (
        isinstance(value, list | tuple)
        and len(value) == 3
        and all(_is_number(c) and 0 <= c <= 255 for c in value)
    ):
        return rgb(value)
    raise StyleError(f"{key} = {shown(value)} is not a colour; use '#rrggbb' or [r, g, b] in "
                     "0..255")


def brush_radii(smallest_radius: float, brushes: int, size_ratio: float) -> tuple[float, ...]:
    """The paper's brush sizes, smallest first.

    Parameters
    ----------
    smallest_radius : float
        R1, the finest brush's radius.
    brushes : int
        Their number n, 1 to 16.
    size_ratio : float
        R(i+1)/R(i).

    Returns
    -------
    tuple of float
        The radii, from the smallest up.

    Examples
    --------
    >>> brush_radii(2, 3, 2)
    (2, 4, 8)
    """
    check_range("smallest_radius", smallest_radius, MIN_RADIUS, MAX_RADIUS, True)
    if isinstance(brushes, bool) or not isinstance(brushes, int) or not 1 <= brushes <= 16:
        raise StyleError(f"brushes = {shown(brushes)} is out of range; allowed: whole number "
                         "in [1, 16]")
    check_range("size_ratio", size_ratio, 1.0, 16.0, brushes == 1)
    return tuple(smallest_radius * size_ratio**i for i in range(brushes))


def as_mapping(style: Style) -> dict[str, Any]:
    return {f.name: getattr(style, f.name) for f in fields(style)}


def _check_one_brush_form(data: dict[str, Any]) -> None:
    given = [k for k in _BRUSH_KEYS if k in data]
    if "radii" in data and given:
        raise StyleError(f"radii and {', '.join(given)} both set the brushes; give "
                         f"either radii or {', '.join(_BRUSH_KEYS)}")


def _from(source: str | Setting, error: StyleError) -> StyleError:
    """``error`` said of ``source``: ``source: message``."""
    return StyleError(source, ": ", *error.parts)


def from_mapping(data: dict[str, Any], source: str | Setting | None,
                 radii_given: bool = True) -> Style:
    """A style from keys and values, its errors said of ``source`` (a file's name, the
    overrides; None: as they are); ``radii_given`` False when ``radii`` is the base style's
    (under overrides) rather than the file's own."""
    try:
        return _from_mapping(data, radii_given)
    except StyleError as error:
        if source is None:
            raise
        raise _from(source, error) from None


def _from_mapping(data: dict[str, Any], radii_given: bool) -> Style:
    if radii_given:
        _check_one_brush_form(data)
    data = dict(data)
    known = {f.name for f in fields(Style)}
    unknown = sorted(set(data) - known - set(_BRUSH_KEYS))
    if unknown:
        near = difflib.get_close_matches(unknown[0], [*sorted(known), *_BRUSH_KEYS], n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise StyleError(
            f"unknown key {shown(unknown[0])}{hint}; known keys: {', '.join(sorted(known))}, "
            f"{', '.join(_BRUSH_KEYS)}"
        )
    brush_keys = [k for k in _BRUSH_KEYS if k in data]
    if brush_keys:
        if "radii" in data and set(brush_keys) != set(_BRUSH_KEYS):
            # An override of one brush key starts from the style's own radii.
            data.update({k: v for k, v in brush_parameters(data["radii"]).items() if k not in data})
        missing = [k for k in _BRUSH_KEYS if k not in data]
        if missing:
            raise StyleError(f"{', '.join(missing)} missing; give all of "
                             f"{', '.join(_BRUSH_KEYS)} or a radii list")
        data["radii"] = brush_radii(*(data.pop(k) for k in _BRUSH_KEYS))
    for key in FLOAT_KEYS:  # TOML's 100 means 100.0 here
        if _is_number(data.get(key)):
            data[key] = float(data[key])
    try:
        return Style(**data)
    except TypeError as error:
        raise StyleError(str(error)) from None


def brush_parameters(radii: Any) -> dict[str, Any]:
    """The paper's parameters that best describe a list of radii.

    Parameters
    ----------
    radii : sequence of float
        Brush radii, largest first.

    Returns
    -------
    dict
        ``smallest_radius``, ``brushes`` and ``size_ratio``.

    Examples
    --------
    >>> brush_parameters([8, 4, 2])
    {'smallest_radius': 2.0, 'brushes': 3, 'size_ratio': 2.0}
    """
    radii = _parse_radii(radii)
    count = len(radii)
    ratio = (radii[0] / radii[-1]) ** (1 / (count - 1)) if count > 1 else 2.0
    return {"smallest_radius": radii[-1], "brushes": count, "size_ratio": ratio}


_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _toml_string(text: str) -> str:
    """A TOML basic string: quotes, backslashes, control and layout characters (a bidi
    override would reorder the line it is shown on) escaped."""
    return '"' + "".join(
        _TOML_ESCAPES.get(c) or (f"\\u{ord(c):04x}" if unsafe(c) else c) for c in text) + '"'


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(int(value)) if value.is_integer() else repr(value)
    return repr(value)
