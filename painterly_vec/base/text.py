"""Text that comes from a file (a pen's, a style's name) made safe where it goes.

A name is checked where it is read: control characters (a newline, ESC, NUL, BEL, the C1
range) and the characters that reorder or break lines (bidirectional overrides, line and
paragraph separators) have no place in a name, and would break an SVG, end a G-code comment
or drive a terminal. What is printed from a file goes through :func:`printable`; what is
written into a G-code comment through :func:`gcode_comment`; what names a file or an id
through :func:`slug`.
"""

from __future__ import annotations

import re
import unicodedata

from ..errors import OptionError

# Reorder or break a line as shown: bidirectional embeddings, overrides and isolates, and the
# line and paragraph separators.
_LAYOUT = frozenset("\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069\u2028\u2029")
# What opens or closes a G-code comment: ( ... ) and ; to the end of the line.
_GCODE_COMMENT = {"(": "[", ")": "]", ";": ","}


def unsafe(character: str) -> bool:
    """Whether ``character`` is a control or layout character, shown escaped wherever a file's
    text is printed."""
    return unicodedata.category(character) == "Cc" or character in _LAYOUT


def printable(text: str) -> str:
    """``text`` with every control or layout character shown as its escape (``\\x1b``,
    ``\\n``, ``\\u202e``), as a terminal should see what a file holds."""
    return "".join(repr(c)[1:-1] if unsafe(c) else c for c in text)


def check_name(text: str, what: str, error: type[OptionError] = OptionError) -> str:
    """``text`` stripped, or ``error`` naming ``what`` it is ("pen file 'p.toml', pen 2: name")
    if it holds a control or layout character."""
    bad = [c for c in text if unsafe(c)]
    if bad:
        raise error(f"{what} '{printable(text)}' holds a control character "
                    f"(U+{ord(bad[0]):04X}); it must be plain text")
    return text.strip()


def gcode_comment(text: str) -> str:
    """``text`` as it may stand inside a G-code comment: nothing in it can close the comment
    or open another (parentheses become brackets, ``;`` a comma), and no control or layout
    character is left (each becomes a space)."""
    return "".join(" " if unsafe(c) else _GCODE_COMMENT.get(c, c) for c in text)


def slug(name: str) -> str:
    """A name as an id or file name part: lower case letters, digits and dashes ("pen" if
    nothing is left)."""
    return re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-") or "pen"
