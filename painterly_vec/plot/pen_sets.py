"""Pen sets: the built-in sets of real pens (package data, one pen file each) and ``pens``.

A built-in set is a pen file (see :func:`~.pens.load_pens`) with three more keys at its top,
``name``, ``description`` and ``source`` (where its colours come from), which ``load_pens``
leaves alone. ``pens`` on the command line is a count, a built-in set's name or a pen file,
the last two optionally followed by ``:K`` to let :mod:`.pick` choose K of the set's pens.
"""

from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..errors import OptionError, Setting, shown
from .pens import Pen, load_pens


@dataclass(frozen=True)
class PenSet:
    """A built-in pen set: its key (``stabilo-point-88``), title, one line, source, pens."""

    key: str
    name: str
    description: str
    source: str
    pens: tuple[Pen, ...]


@dataclass(frozen=True)
class PenPick:
    """``pens = "SET:K"``: the K pens of ``pens`` that paint the image best (see :mod:`.pick`),
    chosen when the painting is known."""

    pens: tuple[Pen, ...]
    count: int
    label: str


def _sets_folder():
    """Where the built-in sets are: the package painterly_vec.pens (data only)."""
    return resources.files("painterly_vec.pens")


def builtin_pen_set_names() -> list[str]:
    """The keys of the pen sets that ship with the package (file stems)."""
    return sorted(p.name[: -len(".toml")] for p in _sets_folder().iterdir()
                  if p.name.endswith(".toml"))


def _key(name: str) -> str:
    return re.sub(r"[\s_]+", "-", name.strip().lower())


def pen_set_path(name: str) -> Path:
    """The file of a built-in pen set; :class:`OptionError` naming the sets if there is none."""
    key = _key(name)
    if key not in builtin_pen_set_names():
        raise OptionError(f"unknown pen set {shown(name)}; built-in sets: "
                          f"{', '.join(builtin_pen_set_names())}")
    return Path(str(_sets_folder() / f"{key}.toml"))


def pen_set_text(name: str) -> str:
    """The TOML text of a built-in pen set."""
    return pen_set_path(name).read_text(encoding="utf-8")


def load_pen_set(name: str) -> PenSet:
    """A built-in pen set by its key (case, spaces and underscores do not matter).

    Examples
    --------
    >>> pen_set = load_pen_set("stabilo-point-88")
    >>> pen_set.pens[0].width_mm, len(pen_set.pens) >= 12
    (0.4, True)
    """
    path = pen_set_path(name)
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    return PenSet(key=path.stem, name=str(data.get("name", path.stem)),
                  description=str(data.get("description", "")),
                  source=str(data.get("source", "")), pens=load_pens(path))


_PICK = re.compile(r"(?s)(.*\S)\s*:\s*(\d+)\s*")


def parse_pens(text: str) -> int | tuple[Pen, ...] | PenPick:
    """``pens``: a count ("6"), a built-in set ("stabilo-point-88"), a pen file ("my.toml"),
    or a set or file and how many of its pens to choose ("stabilo-point-88:6").

    Asking for as many pens as the set has, or more, takes the whole set.

    Examples
    --------
    >>> parse_pens("4")
    4
    >>> pick = parse_pens("sakura-pigma-micron:5")
    >>> pick.count, len(pick.pens) > 5
    (5, True)
    """
    text = str(text)
    if re.fullmatch(r"[+-]?[0-9]+", text.strip()):
        return _count(text)
    match = _PICK.fullmatch(text)
    source, count = (match.group(1), int(match.group(2))) if match else (text, None)
    if source.lower().endswith(".toml"):
        pens, label = load_pens(Path(source)), repr(source)
    elif re.fullmatch(r"[A-Za-z][A-Za-z0-9 _.-]*", source):
        pens, label = load_pen_set(source).pens, _key(source)
    else:
        raise OptionError(Setting("pens", repr(text)), " must be a number of pens, a built-in "
                          "pen set, or a .toml pen file (either optionally followed by :K)")
    if count is None or count >= len(pens):
        return pens
    if count < 1:
        raise OptionError(Setting("pens", repr(text)), ": choose at least one pen")
    return PenPick(pens, count, label)


def _count(text: str) -> int:
    count = int(text.strip())
    if count < 1:
        raise OptionError(Setting("pens", repr(text)), " must be a number of pens (1 or more), "
                          "a built-in pen set or a .toml pen file")
    return count
