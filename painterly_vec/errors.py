"""User-facing errors: each carries a one-line message that names the problem.

A message is kept as parts: text, and the settings it names as :class:`Setting` parts, so
that a front end can name each setting its own way by looking it up in a table (the command
line says ``--dpi 0`` where the library says ``dpi = 0``) without reading the text.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Self


@dataclass(frozen=True)
class Setting:
    """A setting a message names, with the value it was given when the message quotes it
    (as shown: ``"0"``, ``"'still'"``): ``dpi = 0`` or ``pens`` in the library's words."""

    key: str
    value: str | None = None

    def named(self, names: Mapping[str, str] | None = None) -> str:
        """The setting as ``names`` (a front end's word for each setting) has it, followed by
        its value: ``--dpi 0``; as the library says it, ``dpi = 0``, if ``names`` has none."""
        word = None if names is None else names.get(self.key)
        if word is None:
            word, between = self.key, " = "
        else:
            between = " "
        return word if self.value is None else f"{word}{between}{self.value}"


Part = str | Setting


def in_words(parts: Iterable[Part], names: Mapping[str, str] | None = None) -> str:
    """A message's parts as one line, each setting named as ``names`` has it (see
    :meth:`Setting.named`)."""
    return "".join(part if isinstance(part, str) else part.named(names) for part in parts)


class PainterlyError(Exception):
    """An error caused by the user's input, reported without a traceback.

    Made of the message's parts, as ``OptionError(Setting("dpi", "0"), " must be a positive
    number")``. ``str(error)`` speaks the library's words (``dpi = 0 must be ...``);
    :meth:`text` a front end's. The parts travel with the error when it is pickled (from a
    worker process), as an exception's ``__dict__`` does.
    """

    def __init__(self, *parts: Part) -> None:
        self.parts = _joined(parts)
        super().__init__(in_words(self.parts))

    def text(self, names: Mapping[str, str] | None = None) -> str:
        """The message with each setting named as ``names`` (a front end's table) has it."""
        return in_words(self.parts, names)

    @property
    def options(self) -> tuple[str, ...]:
        """The settings the message names, in order."""
        return tuple(dict.fromkeys(p.key for p in self.parts if isinstance(p, Setting)))

    def replaced(self, old: str, new: str) -> Self:
        """This error with ``old`` written ``new`` (a path) in its text, never in a setting."""
        return type(self)(*(p.replace(old, new) if isinstance(p, str) else p
                            for p in self.parts))


def _joined(parts: Iterable[Part]) -> tuple[Part, ...]:
    """Parts with neighbouring texts as one (so that a path is never split) and none empty."""
    joined: list[Part] = []
    for part in parts:
        last = joined[-1] if joined else None
        if isinstance(part, str) and isinstance(last, str):
            joined[-1] = last + part
        elif part != "":
            joined.append(part)
    return tuple(joined)


class OptionError(PainterlyError, ValueError):
    """An option or settings file (print size, pens) that cannot be used as given (exit 2)."""


class StyleError(OptionError):
    """A style file or override with an unknown key, a wrong type or a value out of range."""


class InputError(PainterlyError, ValueError):
    """An input image or file that cannot be used."""


class VideoError(PainterlyError):
    """A video that cannot be read as frames or cannot be written."""


def shown(value: object) -> str:
    """A value as an error message quotes it: its repr, cut short when it is long or deeply
    nested, so that a message stays one readable line whatever the file held."""
    import reprlib

    short = reprlib.Repr()  # attributes, not keywords: Python 3.11 takes none
    short.maxlevel, short.maxlist, short.maxtuple, short.maxdict = 3, 8, 8, 4
    short.maxstring, short.maxother, short.maxlong = 60, 60, 40
    return short.repr(value)
