"""Opening input files: regular files only, refused by their kind before any byte is read.

A FIFO blocks on open and on read until a writer comes, a character device such as /dev/zero
never ends (and reports a size of 0), and a symbolic link loop cannot be opened at all. The
kind is judged on the opened descriptor, and the open does not wait for a FIFO's writer, so a
FIFO swapped in for a file after any check of its path is refused too, not waited on.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import Any, BinaryIO

from ..errors import InputError, PainterlyError

# The kinds of file that are not regular, as a message names them.
_KINDS = ((stat.S_ISDIR, "a folder"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISSOCK, "a socket"))
# Never wait for a FIFO's writer, never take a terminal as the controlling one.
_OPEN_FLAGS = os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY | os.O_CLOEXEC


def file_kind(mode: int) -> str:
    """What a file of this ``st_mode`` is, as a message names it ("a FIFO (named pipe)")."""
    return next((name for is_kind, name in _KINDS if is_kind(mode)), "not a regular file")


def _not_regular(path: Path, mode: int) -> InputError:
    return InputError(f"input {str(path)!r} is {file_kind(mode)}, not a regular file")


def _unopenable(path: Path, error: OSError) -> InputError:
    """The error for an input that could not be stat'ed or opened."""
    name = repr(str(path))
    if error.errno == errno.ELOOP:
        return InputError(f"input {name} is a symbolic link loop")
    if error.errno == errno.ENOENT:
        broken = os.path.islink(path)
        return InputError(f"input {name} is a symbolic link to a missing file" if broken
                          else f"input {name} does not exist")
    return InputError(f"cannot read {name}: {error.strerror or error}")


def check_regular_file(path: Path) -> None:
    """:class:`InputError` unless ``path`` is (or links to) a regular file, named by its kind:
    a folder, a device, a FIFO, a socket, a symbolic link loop, nothing at all."""
    try:
        mode = os.stat(path).st_mode
    except OSError as error:
        raise _unopenable(Path(path), error) from None
    if not stat.S_ISREG(mode):
        raise _not_regular(Path(path), mode)


def open_regular_file(path: Path) -> BinaryIO:
    """``path`` opened for reading in binary, if it is a regular file (else
    :class:`InputError`, as :func:`check_regular_file` words it); the caller closes it."""
    check_regular_file(path)  # so that no device is opened: opening some does something
    try:
        handle = os.open(path, _OPEN_FLAGS)
    except OSError as error:
        raise _unopenable(Path(path), error) from None
    try:
        mode = os.fstat(handle).st_mode
        if not stat.S_ISREG(mode):
            raise _not_regular(Path(path), mode)
        os.set_blocking(handle, True)  # a regular file never blocks; reads stay plain
    except BaseException:
        os.close(handle)
        raise
    return os.fdopen(handle, "rb")


def read_regular_file(path: Path, most: int | None = None) -> bytes:
    """The bytes of a regular file (see :func:`open_regular_file`); with ``most``, at most
    that many plus one are read (the caller refuses a file that long)."""
    with open_regular_file(path) as file:
        try:
            return file.read() if most is None else read_at_most(file, most)
        except OSError as error:
            raise _unopenable(Path(path), error) from None


def read_at_most(file: BinaryIO, most: int) -> bytes:
    """At most ``most`` + 1 bytes of an open regular file: no more than the file holds is
    asked for (a read of n bytes sets n aside first, and a raised budget may be terabytes),
    and one byte more tells a file that grew past ``most`` while it was read."""
    size = os.fstat(file.fileno()).st_size
    return file.read(min(most, size) + 1)


def settings_table(text: str, source: str, error: type[PainterlyError]) -> dict[str, Any]:
    """A settings file's TOML text as a table; ``error`` naming ``source`` when it is not TOML
    or nests deeper than tomllib, which reads nested arrays and tables recursively, can go."""
    import tomllib

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as problem:
        raise error(f"{source} is not valid TOML ({problem})") from None
    except RecursionError:
        raise error(f"{source} is nested too deeply to read") from None


# The most a settings file (a style, a pen file) may hold: ours are a few hundred bytes.
SETTINGS_FILE_BYTES = 1 << 20


def read_settings_file(path: Path, what: str) -> str:
    """The text of a small settings file, ``what`` naming it in messages ("style file"): a
    regular file of at most :data:`SETTINGS_FILE_BYTES`, in UTF-8; else :class:`InputError`."""
    name = f"{what} {str(path)!r}"
    try:
        with open_regular_file(path) as file:
            data = file.read(SETTINGS_FILE_BYTES + 1)
    except InputError as error:  # worded for an input: "input '...' is a FIFO ..."
        raise InputError(str(error).replace(f"input {str(path)!r}", name, 1)) from None
    except OSError as error:
        raise InputError(f"cannot read {name}: {error.strerror or error}") from None
    if len(data) > SETTINGS_FILE_BYTES:
        raise InputError(f"{name} is larger than {SETTINGS_FILE_BYTES >> 20} MB; a settings file "
                         "holds a few hundred bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        raise InputError(f"{name} is not UTF-8 text ({error})") from None
