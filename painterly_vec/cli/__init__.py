"""The painterly-vec command: argument parsing and calls into the library, nothing more.

:mod:`.main` holds the parser, the small commands and the exit codes; :mod:`.paint` the paint
and render commands, :mod:`.batch`, :mod:`.video` and :mod:`.studio` theirs, :mod:`.common`
what they share (the usage error, style, print and plot options, output checks, each setting's
flag); :mod:`.vpype_plugin` is ``vpype painterly``.
"""

from .main import main

__all__ = ["main"]
