"""The painterly-vec command: argument parsing and calls into the library, nothing more.

:mod:`.main` holds the parser and the still-image commands, :mod:`.video` the video
subcommand, :mod:`.common` what they share (the usage error, style options, output checks).
"""

from .main import main

__all__ = ["main"]
