"""User-facing errors: each carries a one-line message that names the problem."""


class PainterlyError(Exception):
    """An error caused by the user's input, reported without a traceback."""


class OptionError(PainterlyError, ValueError):
    """An option or settings file (print size, pens) that cannot be used as given (exit 2)."""


class StyleError(OptionError):
    """A style file or override with an unknown key, a wrong type or a value out of range."""


class InputError(PainterlyError, ValueError):
    """An input image or file that cannot be used."""


def shown(value: object) -> str:
    """A value as an error message quotes it: its repr, cut short when it is long or deeply
    nested, so that a message stays one readable line whatever the file held."""
    import reprlib

    short = reprlib.Repr()  # attributes, not keywords: Python 3.11 takes none
    short.maxlevel, short.maxlist, short.maxtuple, short.maxdict = 3, 8, 8, 4
    short.maxstring, short.maxother, short.maxlong = 60, 60, 40
    return short.repr(value)
