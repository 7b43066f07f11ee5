"""What the command's subcommands share: errors, the parser, style options, output checks."""

from __future__ import annotations

import argparse
import os
from collections.abc import Sequence
from pathlib import Path

from .errors import OptionError
from .io import creation_error

PROG = "painterly-vec"


class UsageError(OptionError):
    """A command line that cannot be carried out as given (exit code 2)."""


class Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2, as argparse does
        raise UsageError(f"{message} (see {self.prog} --help)")


def add_style_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-s", "--style", default="impressionist",
                        help="a built-in style name or a .toml file (default: impressionist)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a style parameter, e.g. --set threshold=50 (repeatable)")
    parser.add_argument("--seed", type=_seed, default=0,
                        help="the random seed for stroke order and jitter (default 0)")


def _seed(text: str) -> int:
    from .seeding import parse_seed

    try:
        return parse_seed(text)
    except OptionError as error:  # argparse names the option and exits with 2
        raise argparse.ArgumentTypeError(str(error)) from None


def resolve_style(name: str, assignments: Sequence[str]):
    """The style named on the command line with its ``--set`` overrides applied."""
    from .style import load_style, parse_override

    style = load_style(name)
    if assignments:
        style = style.with_overrides(dict(parse_override(a) for a in assignments))
    return style


def check_output(path: Path, suffix: str, option: str, inputs: Sequence[Path]) -> Path:
    """An output file with the right suffix, in a writable folder, that is none of the inputs."""
    if path.suffix.lower() != suffix:
        raise UsageError(f"{option} {str(path)!r} must end in {suffix}")
    if not path.parent.is_dir():
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} does not exist")
    if path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a folder")
    if not os.access(path.parent, os.W_OK | os.X_OK) or creation_error(path.parent):
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} is not writable")
    for source in inputs:
        if path.resolve() == source.resolve():
            raise UsageError(f"{option} {str(path)!r} is the input; refusing to overwrite it")
    return path


def check_folder(path: Path, option: str, inputs: Sequence[Path] = ()) -> Path:
    """An output folder that can be made or written, and holds none of the inputs."""
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option} {str(path)!r} is a file, not a folder")
    if not path.parent.is_dir():
        raise UsageError(f"{option} {str(path)!r}: folder {str(path.parent)!r} does not exist")
    writable = path if path.is_dir() else path.parent
    if not os.access(writable, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {str(path)!r}: folder {str(writable)!r} is not writable")
    for source in inputs:
        if path.resolve() == source.resolve():
            raise UsageError(f"{option} {str(path)!r} holds the input frames; "
                             "refusing to write into it")
    return path
