"""User-facing errors: each carries a one-line message that names the problem."""


class PainterlyError(Exception):
    """An error caused by the user's input, reported without a traceback."""


class OptionError(PainterlyError, ValueError):
    """An option or settings file (print size, pens) that cannot be used as given (exit 2)."""


class StyleError(OptionError):
    """A style file or override with an unknown key, a wrong type or a value out of range."""


class InputError(PainterlyError, ValueError):
    """An input image or file that cannot be used."""
