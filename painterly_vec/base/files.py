"""Writing outputs whole: to a temporary file beside the target, then renamed over it."""

from __future__ import annotations

import contextlib
import os
import secrets
from collections.abc import Callable, Sequence
from pathlib import Path


def write_bytes_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` so that readers see the old file or the new one, never half.

    An ``OSError`` names ``path`` itself, not the temporary file.
    """
    write_all_atomic([(Path(path), data)])


def write_text_atomic(path: Path, text: str) -> None:
    """:func:`write_bytes_atomic` of UTF-8 text."""
    write_bytes_atomic(path, text.encode("utf-8"))


Writer = Callable[[Path], None]  # writes a whole file at the path it is given


def write_all_atomic(outputs: Sequence[tuple[Path, bytes | Writer]], *,
                     folders: Sequence[Path] = ()) -> None:
    """Write several files so that a failure to write any of them changes none.

    Those of ``folders`` that are missing are made for the files first, and taken away
    again if the write fails.

    A file is given as its bytes, or as a function that writes it (an encoder that streams
    its frames to disk) at the temporary path it is given, which keeps the target's suffix.
    Every file goes to its temporary first; only when all are on disk are they renamed over
    their targets, one after the other (a rename within a folder does not run out of space).
    An ``OSError`` in writing bytes names the target whose temporary could not be written;
    a writer's own errors are its own to name.
    """
    made: list[Path] = []
    try:
        for folder in map(Path, folders):
            try:
                folder.mkdir()
            except FileExistsError:  # there before (or named twice): not this write's
                continue
            made.append(folder)
        _write_all(outputs)
    except BaseException:
        for folder in reversed(made):
            with contextlib.suppress(OSError):  # not empty: another's file is in it
                folder.rmdir()
        raise


def _write_all(outputs: Sequence[tuple[Path, bytes | Writer]]) -> None:
    written: list[tuple[Path, Path]] = []
    try:
        for path, data in outputs:
            path = Path(path)
            hidden = f".{path.name}.{secrets.token_hex(4)}.tmp"
            if callable(data):
                temporary = path.with_name(hidden + path.suffix)
                written.append((temporary, path))
                data(temporary)
                continue
            temporary = path.with_name(hidden)
            written.append((temporary, path))
            try:
                # Mode 0o666 lets the umask give the file the permissions any new file gets.
                handle = os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
                with os.fdopen(handle, "wb") as file:
                    file.write(data)
                    file.flush()
                    os.fsync(file.fileno())
            except OSError as error:
                raise OSError(error.errno, error.strerror, str(path)) from None
        for temporary, path in written:
            os.replace(temporary, path)
    finally:
        for temporary, _ in written:
            temporary.unlink(missing_ok=True)


def file_identity(path: Path) -> str:
    """A file's full path, size and time of change (or that it cannot be read), by which a
    resumed job notices another or a changed file."""
    try:
        status = path.stat()
    except OSError as error:
        return f"{path.absolute()} unreadable: {error.strerror}"
    return f"{path.resolve()} {status.st_size} {status.st_mtime_ns}"


def creation_error(folder: Path) -> OSError | None:
    """Why a file cannot be created in ``folder`` (None if it can), found by creating and
    removing an empty temporary one: permission bits do not tell, e.g. for /proc or /sys, or
    a read-only mount."""
    probe = Path(folder) / f".painterly-vec.{secrets.token_hex(4)}.tmp"
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as error:
        return error
    probe.unlink(missing_ok=True)
    return None


def real_path(path: Path) -> Path:
    """``path`` with its symbolic links followed, as ``Path.resolve`` gives it, but a symbolic
    link loop as it is rather than a RuntimeError (Python 3.11 and 3.12 raise one)."""
    return Path(os.path.realpath(path))


# What a probe writes to learn why a file could not be written: more than FFmpeg's 32 KB
# write buffer, whose failed flush is what cut a video short.
PROBE_BYTES = 1 << 16


def os_reason(error: OSError) -> str:
    """An OS error's reason as our messages put it: "no space left on device"."""
    reason = error.strerror or str(error)
    return reason[:1].lower() + reason[1:]


def write_failure(folder: Path) -> str | None:
    """Why a file cannot be written in ``folder`` now, in an error's words ("no space left on
    device"), found by writing :data:`PROBE_BYTES` to a temporary; None if it can."""
    probe = Path(folder) / f".painterly-vec.{secrets.token_hex(4)}.probe"
    try:
        handle = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        with os.fdopen(handle, "wb") as file:  # buffered: it writes on after a short write
            file.write(bytes(PROBE_BYTES))
            file.flush()
            os.fsync(file.fileno())
    except OSError as error:
        return os_reason(error)
    finally:
        probe.unlink(missing_ok=True)
    return None
