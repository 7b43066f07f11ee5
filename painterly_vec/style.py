"""Painting styles (the paper's section 3): a frozen, validated set of parameters.

A style is loaded from a small TOML file. Brush sizes are given either as an explicit list
(``radii = [8, 4, 2]``) or as the paper's three parameters (``smallest_radius``, ``brushes``,
``size_ratio``). Every value is checked on construction; an error names the key, the value and
the allowed range.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, fields, replace
from importlib import resources
from pathlib import Path
from typing import Any

from .errors import InputError, StyleError, shown
from .hexcolors import hex_color, parse_hex, rgb
from .input_files import read_settings_file

STROKE_SHAPES = ("spline", "circle", "line")
SMOOTHINGS = ("gaussian", "diffusion")
DISTANCES = ("rgb", "luv")
# How the paper is read: as its author's program paints ("author") or as its text says ("text").
READINGS = ("author", "text")
JITTERS = ("jitter_h", "jitter_s", "jitter_v", "jitter_r", "jitter_g", "jitter_b")

# Numeric ranges as (low, high, low_inclusive); high is always inclusive.
_RANGES: dict[str, tuple[float, float, bool]] = {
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
_FLOAT_KEYS = [key for key in _RANGES if not key.endswith("_length")]
_CHOICES = {"stroke": STROKE_SHAPES, "smoothing": SMOOTHINGS, "distance": DISTANCES,
            "blur_kernel": READINGS, "cell_test": READINGS, "curve_filter": READINGS,
            "stop_test": READINGS}
_BRUSH_KEYS = ("smallest_radius", "brushes", "size_ratio")
MAX_RADIUS = 1024.0


@dataclass(frozen=True)
class Style:
    """The parameters of one painting style.

    Attributes mirror the paper's symbols: ``threshold`` is T, ``radii`` are R_n..R_1 (largest
    first), ``curvature`` is f_c, ``blur`` is f_sigma, ``opacity`` is alpha, ``grid`` is f_g.
    ``blur_kernel``, ``cell_test``, ``curve_filter`` and ``stop_test`` choose between the
    author's program ("author", the look of the paper's figures) and the paper's text ("text");
    see :mod:`painterly_vec.reference`, :mod:`painterly_vec.planner` and
    :mod:`painterly_vec.trace`.
    The canvas starts as the author's warm off-white.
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
    stroke: str = "spline"
    smoothing: str = "gaussian"
    distance: str = "rgb"
    blur_kernel: str = "author"
    cell_test: str = "author"
    curve_filter: str = "author"
    stop_test: str = "author"
    canvas: tuple[int, int, int] = (255, 243, 221)
    emphasis: float = 1.0  # how strongly an emphasis map moves the threshold (none without one)

    def __post_init__(self) -> None:
        for key, (low, high, low_inclusive) in _RANGES.items():
            _check_range(key, getattr(self, key), low, high, low_inclusive)
        for key in ("min_length", "max_length"):
            if not isinstance(getattr(self, key), int):
                low, high, _ = _RANGES[key]
                raise StyleError(f"{key} = {shown(getattr(self, key))} must be a whole number in "
                                 f"[{low:g}, {high:g}]")
        for key in ("name", "description"):
            if not isinstance(getattr(self, key), str):
                raise StyleError(f"{key} = {shown(getattr(self, key))} must be a text string")
        if self.min_length > self.max_length:
            raise StyleError(
                f"min_length = {self.min_length} is larger than max_length = {self.max_length}"
            )
        for key, choices in _CHOICES.items():
            value = getattr(self, key)
            if value not in choices:
                raise StyleError(f"{key} = {shown(value)} is not one of {', '.join(choices)}")
        object.__setattr__(self, "radii", _parse_radii(self.radii))
        object.__setattr__(self, "canvas", parse_color(self.canvas, "canvas"))

    @property
    def has_jitter(self) -> bool:
        return any(getattr(self, name) > 0 for name in JITTERS)

    def with_overrides(self, overrides: dict[str, Any]) -> Style:
        """This style with some parameters replaced, validated like a style file.

        One brush key alone (``brushes``, ``smallest_radius`` or ``size_ratio``) starts from
        this style's radii; ``radii`` with any of them is refused (two answers to one question).
        """
        try:
            _check_one_brush_form(overrides, "overrides")
            return _from_mapping({**_as_mapping(self), **overrides}, source="overrides",
                                 radii_given=False)
        except StyleError as error:  # named, so that a command line can give its flag
            raise StyleError(str(error), options=("overrides",)) from None

    def to_toml(self) -> str:
        """The style as a TOML document that :func:`load_style` reads back unchanged."""
        lines = []
        for key, value in _as_mapping(self).items():
            if key == "canvas":
                value = hex_color(value)
            lines.append(f"{key} = {_toml_value(value)}")
        return "\n".join(lines) + "\n"


def style_fields() -> list[dict[str, Any]]:
    """Every parameter of a :class:`Style` as a front end shows it: its ``name``, its ``kind``
    ("number", "integer", "choice", "radii", "color" or "text"), the default, and the range
    (``low``, ``high``, ``low_inclusive``) or the ``choices`` that validation holds it to.

    Examples
    --------
    >>> next(f for f in style_fields() if f["name"] == "opacity")["low_inclusive"]
    False
    """
    described = []
    for f in fields(Style):
        entry: dict[str, Any] = {"name": f.name, "default": _json_value(f.name, f.default)}
        if f.name in _RANGES:
            low, high, low_inclusive = _RANGES[f.name]
            kind = "number" if f.name in _FLOAT_KEYS else "integer"
            entry |= {"kind": kind, "low": low, "high": high, "low_inclusive": low_inclusive}
        elif f.name in _CHOICES:
            entry |= {"kind": "choice", "choices": list(_CHOICES[f.name])}
        elif f.name == "radii":
            entry |= {"kind": "radii", "low": 0.0, "high": MAX_RADIUS, "low_inclusive": False}
        elif f.name == "canvas":
            entry["kind"] = "color"
        else:
            entry["kind"] = "text"
        described.append(entry)
    return described


def style_values(style: Style) -> dict[str, Any]:
    """A style's parameters as JSON values (radii a list, the canvas ``"#rrggbb"``), which
    ``Style().with_overrides`` takes back."""
    return {key: _json_value(key, value) for key, value in _as_mapping(style).items()}


def _json_value(key: str, value: Any) -> Any:
    if key == "canvas":
        return hex_color(parse_color(value, key))
    return list(value) if isinstance(value, tuple) else value


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _check_range(key: str, value: Any, low: float, high: float, low_inclusive: bool,
                 options: tuple[str, ...] = ()) -> None:
    allowed = f"{'[' if low_inclusive else '('}{low:g}, {high:g}]"
    if not _is_number(value) or math.isnan(value):
        raise StyleError(f"{key} = {shown(value)} must be a number in {allowed}",
                         options=options)
    inside = (value >= low if low_inclusive else value > low) and value <= high
    if not inside:
        raise StyleError(f"{key} = {shown(value)} is out of range; allowed: {allowed}",
                         options=options)


def _parse_radii(radii: Any) -> tuple[float, ...]:
    if _is_number(radii):
        radii = [radii]
    if not isinstance(radii, list | tuple) or not radii:
        raise StyleError(f"radii = {shown(radii)} must be a non-empty list of brush radii")
    for radius in radii:
        _check_range("radii", radius, 0.0, MAX_RADIUS, False)
    return tuple(sorted({float(r) for r in radii}, reverse=True))


def parse_color(value: Any, key: str) -> tuple[int, int, int]:
    """A colour given as ``"#rrggbb"`` or as three numbers in 0..255."""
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
    """The paper's brush sizes from the smallest radius R1, their number n and R(i+1)/R(i)."""
    _check_range("smallest_radius", smallest_radius, 0.0, MAX_RADIUS, False)
    if isinstance(brushes, bool) or not isinstance(brushes, int) or not 1 <= brushes <= 16:
        raise StyleError(f"brushes = {shown(brushes)} is out of range; allowed: whole number "
                         "in [1, 16]")
    _check_range("size_ratio", size_ratio, 1.0, 16.0, brushes == 1)
    return tuple(smallest_radius * size_ratio**i for i in range(brushes))


def _as_mapping(style: Style) -> dict[str, Any]:
    return {f.name: getattr(style, f.name) for f in fields(style)}


def _check_one_brush_form(data: dict[str, Any], source: str) -> None:
    given = [k for k in _BRUSH_KEYS if k in data]
    if "radii" in data and given:
        raise StyleError(f"{source}: radii and {', '.join(given)} both set the brushes; give "
                         f"either radii or {', '.join(_BRUSH_KEYS)}")


def _from_mapping(data: dict[str, Any], source: str, radii_given: bool = True) -> Style:
    """A style from keys and values; ``radii_given`` False when ``radii`` is the base style's
    (under overrides) rather than the file's own."""
    if radii_given:
        _check_one_brush_form(data, source)
    data = dict(data)
    known = {f.name for f in fields(Style)}
    unknown = sorted(set(data) - known - set(_BRUSH_KEYS))
    if unknown:
        raise StyleError(
            f"{source}: unknown key {shown(unknown[0])}; known keys: {', '.join(sorted(known))}, "
            f"{', '.join(_BRUSH_KEYS)}"
        )
    brush_keys = [k for k in _BRUSH_KEYS if k in data]
    if brush_keys:
        if "radii" in data and set(brush_keys) != set(_BRUSH_KEYS):
            # An override of one brush key starts from the style's own radii.
            data.update({k: v for k, v in brush_parameters(data["radii"]).items() if k not in data})
        missing = [k for k in _BRUSH_KEYS if k not in data]
        if missing:
            raise StyleError(f"{source}: {', '.join(missing)} missing; give all of "
                             f"{', '.join(_BRUSH_KEYS)} or a radii list")
        try:
            data["radii"] = brush_radii(*(data.pop(k) for k in _BRUSH_KEYS))
        except StyleError as error:
            raise StyleError(f"{source}: {error}") from None
    for key in _FLOAT_KEYS:  # TOML's 100 means 100.0 here
        if _is_number(data.get(key)):
            data[key] = float(data[key])
    try:
        return Style(**data)
    except StyleError as error:
        raise StyleError(f"{source}: {error}") from None
    except TypeError as error:
        raise StyleError(f"{source}: {error}") from None


def brush_parameters(radii: Any) -> dict[str, Any]:
    """The (smallest_radius, brushes, size_ratio) that best describe a list of radii."""
    radii = _parse_radii(radii)
    count = len(radii)
    ratio = (radii[0] / radii[-1]) ** (1 / (count - 1)) if count > 1 else 2.0
    return {"smallest_radius": radii[-1], "brushes": count, "size_ratio": ratio}


def _styles_folder():
    """Where the built-in styles are: installed as painterly_vec.styles, or in a source tree."""
    try:
        return resources.files("painterly_vec.styles")
    except ModuleNotFoundError:  # imported from a checkout that is not installed
        return resources.files("painterly_vec").joinpath("..", "styles")


def builtin_style_names() -> list[str]:
    """The names of the styles that ship with the package (file stems, e.g. 'impressionist')."""
    folder = _styles_folder()
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_style_text(name: str) -> str:
    """The TOML text of a built-in style."""
    key = name.lower().replace(" ", "-").replace("_", "-")
    resource = _styles_folder() / f"{key}.toml"
    if not resource.is_file():
        raise StyleError(
            f"unknown style {shown(name)}; built-in styles: {', '.join(builtin_style_names())}"
        )
    return resource.read_text(encoding="utf-8")


def load_style(style: str | Path | Style) -> Style:
    """A style from a built-in name, a TOML file path, or a :class:`Style` (returned as is).

    Parameters
    ----------
    style : str, Path or Style
        A built-in name (see :func:`builtin_style_names`), a path ending in ``.toml`` or
        holding a folder, or a style.

    Returns
    -------
    Style
        The style, validated; :class:`~painterly_vec.StyleError` names the key, the value and
        the allowed range of anything out of place.

    Examples
    --------
    >>> load_style("impressionist").radii
    (8.0, 4.0, 2.0)
    >>> load_style("no-such-style")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    painterly_vec.errors.StyleError: unknown style 'no-such-style'; built-in styles: ...
    """
    if isinstance(style, Style):
        return style
    path = Path(style)
    # A bare word is a built-in style; a file must look like one (a .toml name or a folder).
    if path.suffix == ".toml" or len(path.parts) > 1:
        try:
            text = read_settings_file(path, "style file")
        except InputError as error:
            raise StyleError(str(error)) from None
        return parse_style(text, source=str(path))
    return parse_style(builtin_style_text(str(style)), source=str(style))


def parse_style(text: str, source: str = "style") -> Style:
    """A style from TOML text; ``source`` names it in error messages."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise StyleError(f"{source}: not valid TOML: {error}") from None
    except RecursionError:  # tomllib reads nested arrays and tables recursively
        raise StyleError(f"{source}: nested too deeply to read") from None
    return _from_mapping(data, source)


def parse_override(assignment: str) -> tuple[str, Any]:
    """An override ``key=value`` as text (a command line's); the value is read as TOML, else
    as a string."""
    key, sep, text = assignment.partition("=")
    key = key.strip()
    if not sep or not key:
        raise StyleError(f"override {shown(assignment)} is not of the form key=value",
                         options=("override",))
    text = text.strip()
    for candidate in (text, f"[{text}]"):
        try:
            return key, tomllib.loads(f"v = {candidate}")["v"]
        except tomllib.TOMLDecodeError:
            continue
        except RecursionError:
            raise StyleError(f"override {key}: the value is nested too deeply to read",
                             options=("override",)) from None
    return key, text


def interpolate(a: Style, b: Style, t: float) -> Style:
    """A style between ``a`` (t = 0) and ``b`` (t = 1), as in the paper's Figure 7.

    Numbers are interpolated linearly; brush radii one by one when both styles have as many,
    otherwise through (smallest radius, number of brushes, size ratio) with the number of
    brushes rounded up; stroke lengths are rounded to whole numbers, and choices (stroke shape,
    smoothing, distance and the readings) taken from the nearer style.

    Parameters
    ----------
    a, b : Style
        The styles at t = 0 and t = 1.
    t : float
        Where between them, in [0, 1].

    Returns
    -------
    Style
        The style at ``t``, validated as a style file is.

    Examples
    --------
    >>> a, b = load_style("impressionist"), load_style("expressionist")
    >>> interpolate(a, b, 0.0).threshold == a.threshold
    True
    >>> interpolate(a, b, 0.5).threshold == (a.threshold + b.threshold) / 2
    True
    """
    _check_range("t", t, 0.0, 1.0, True, options=("t",))

    def mix(x: float, y: float) -> float:
        return (1 - t) * x + t * y

    data: dict[str, Any] = {}
    for f in fields(Style):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name in ("name", "description", *_CHOICES):
            data[f.name] = x if t < 0.5 else y
        elif f.name == "radii" and len(x) == len(y):
            data["radii"] = [mix(p, q) for p, q in zip(x, y, strict=True)]
        elif f.name == "radii":
            pa, pb = brush_parameters(x), brush_parameters(y)
            data["smallest_radius"] = mix(pa["smallest_radius"], pb["smallest_radius"])
            data["brushes"] = math.ceil(mix(pa["brushes"], pb["brushes"]) - 1e-9)
            data["size_ratio"] = mix(pa["size_ratio"], pb["size_ratio"])
        elif f.name == "canvas":
            data["canvas"] = tuple(round(mix(p, q)) for p, q in zip(x, y, strict=True))
        elif f.name in ("min_length", "max_length"):
            data[f.name] = round(mix(x, y))
        else:
            data[f.name] = round(mix(x, y), 6)
    data["name"] = f"{a.name} to {b.name} at {t:g}"
    data["description"] = f"Interpolated: {t:g} of the way from {a.name} to {b.name}."
    try:
        style = _from_mapping(data, source="interpolate")
    except StyleError as error:
        if "radii" in data:
            raise
        # The user gave radii: say how they became the brush parameters the error names.
        inner = str(error).removeprefix("interpolate: ")
        raise StyleError(f"interpolate: radii {shown(list(a.radii))} and {shown(list(b.radii))} "
                         f"differ in number, so they are mixed as smallest_radius, brushes and "
                         f"size_ratio, and at t = {t:g} {inner}") from None
    return replace(style, radii=tuple(round(r, 6) for r in style.radii))


_TOML_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def _toml_string(text: str) -> str:
    """A TOML basic string: quotes, backslashes and control characters escaped."""
    return '"' + "".join(
        _TOML_ESCAPES.get(c) or (f"\\u{ord(c):04x}" if ord(c) < 0x20 or ord(c) == 0x7F else c)
        for c in text) + '"'


def _toml_value(value: Any) -> str:
    if isinstance(value, str):
        return _toml_string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(int(value)) if value.is_integer() else repr(value)
    return repr(value)
