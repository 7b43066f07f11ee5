"""User-facing errors: each carries a one-line message that names the problem."""


class PainterlyError(Exception):
    """An error caused by the user's input, reported without a traceback."""


class StyleError(PainterlyError, ValueError):
    """A style file or override with an unknown key, a wrong type or a value out of range."""


class InputError(PainterlyError, ValueError):
    """An input image or file that cannot be used."""
