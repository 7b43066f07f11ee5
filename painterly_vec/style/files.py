"""Styles as TOML: the built-in style files, reading a style and a ``key=value`` override."""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from ..base.input_files import read_settings_file, settings_table
from ..errors import InputError, Setting, StyleError, shown
from .core import Style, from_mapping


def _styles_folder():
    """Where the built-in styles are: installed as painterly_vec.styles, or in a source tree."""
    try:
        return resources.files("painterly_vec.styles")
    except ModuleNotFoundError:  # imported from a checkout that is not installed
        return resources.files("painterly_vec").joinpath("..", "styles")


def builtin_style_names() -> list[str]:
    """The names of the styles that ship with the package.

    Parameters
    ----------
    None

    Returns
    -------
    list of str
        Their file stems, sorted.

    Examples
    --------
    >>> "impressionist" in builtin_style_names()
    True
    """
    folder = _styles_folder()
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def builtin_style_text(name: str) -> str:
    """The TOML text of a built-in style.

    Parameters
    ----------
    name : str
        A built-in style's name (case, spaces and underscores as typed: "Colorist Wash").

    Returns
    -------
    str
        The style file's text, to copy and edit.

    Examples
    --------
    >>> "threshold" in builtin_style_text("Colorist Wash")
    True
    """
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
    """A style from TOML text.

    Parameters
    ----------
    text : str
        The TOML: the style's keys at the top level or in a ``[style]`` table.
    source : str
        What error messages call it (a file's name).

    Returns
    -------
    Style
        The style, validated (:class:`~painterly_vec.StyleError` otherwise).

    Examples
    --------
    >>> parse_style("threshold = 50").threshold
    50.0
    """
    return from_mapping(settings_table(text, source, StyleError), source)


def resolve_style(style: str | Path | Style, assignments: Sequence[str] = ()) -> Style:
    """A style with overrides as typed applied.

    Parameters
    ----------
    style : str, Path or Style
        As :func:`load_style` takes it.
    assignments : sequence of str
        ``key=value`` overrides, as ``--set`` takes them.

    Returns
    -------
    Style
        The style with the overrides, validated.

    Examples
    --------
    >>> resolve_style("impressionist", ["threshold=50"]).threshold
    50.0
    """
    resolved = load_style(style)
    if assignments:
        resolved = resolved.with_overrides(dict(parse_override(a) for a in assignments))
    return resolved


def parse_override(assignment: str) -> tuple[str, Any]:
    """An override as a command line types it.

    Parameters
    ----------
    assignment : str
        ``key=value``; the value is read as TOML (``radii=8,4``: a list), else as a string.

    Returns
    -------
    tuple
        The key and its value.

    Examples
    --------
    >>> parse_override("radii=8,4"), parse_override("stroke = spline")
    (('radii', [8, 4]), ('stroke', 'spline'))
    """
    key, sep, text = assignment.partition("=")
    key = key.strip()
    if not sep or not key:
        raise StyleError(Setting("override"), f" {shown(assignment)} is not of the form "
                         "key=value")
    text = text.strip()
    for candidate in (text, f"[{text}]"):
        try:
            return key, tomllib.loads(f"v = {candidate}")["v"]
        except tomllib.TOMLDecodeError:
            continue
        except RecursionError:
            raise StyleError(Setting("override"), f" {key}: the value is nested too deeply "
                             "to read") from None
    return key, text
