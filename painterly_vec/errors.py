"""User-facing errors: each carries a one-line message that names the problem."""


class PainterlyError(Exception):
    """An error caused by the user's input, reported without a traceback.

    The message speaks the library's words: a setting by its keyword name, as ``dpi = 0`` or
    ``max_pixels``. ``options`` lists the names the message uses, so that a front end can put
    its own names in their place (the command line shows ``--dpi 0``). The names travel with
    the error when it is pickled (from a worker process), as an exception's ``__dict__`` does.
    """

    def __init__(self, message: str = "", *, options: tuple[str, ...] = ()) -> None:
        super().__init__(message)
        self.options = tuple(options)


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
