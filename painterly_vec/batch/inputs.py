"""The images a batch is given: files, folders and globs, each image once."""

from __future__ import annotations

import glob
from collections.abc import Sequence
from pathlib import Path

from ..base.files import real_path
from ..errors import InputError, OptionError
from ..formats.images import IMAGE_SUFFIXES


def collect_images(inputs: Sequence[str | Path] | str | Path) -> list[Path]:
    """The images that files, folders and globs name, in the order given, each once.

    Parameters
    ----------
    inputs : sequence of str or Path, str or Path
        Image files, folders (their images, not sub-folders) and glob patterns, or one.

    Returns
    -------
    list of Path
        Each image once (a file named twice, or through a link, under its first name).

    Raises
    ------
    InputError
        For a name that matches nothing.
    OptionError
        For two images of one stem: they would write the same outputs.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> for name in ("b.png", "a.jpg", "notes.txt"):
    ...     _ = (folder / name).write_bytes(b"")
    >>> [path.name for path in collect_images([folder])]
    ['a.jpg', 'b.png']
    """
    if isinstance(inputs, str | Path):  # one name, not its letters
        inputs = [inputs]
    found: list[Path] = []
    for given in inputs:
        path = Path(given)
        if path.is_dir():
            matches = sorted(p for p in path.iterdir()
                             if p.suffix.lower() in IMAGE_SUFFIXES and p.is_file())
            if not matches:
                raise InputError(f"folder {str(path)!r} holds no images")
        elif path.exists() or path.is_symlink():
            matches = [path]  # whatever it is: it is refused by its kind when it is read
        elif any(c in str(given) for c in "*?["):
            matches = sorted(Path(p) for p in glob.glob(str(given))
                             if Path(p).suffix.lower() in IMAGE_SUFFIXES and Path(p).is_file())
            if not matches:
                raise InputError(f"no images match {str(given)!r}")
        else:
            raise InputError(f"input {str(given)!r} does not exist")
        found += matches
    # One file named twice (or through a link) is painted once, under the name first given.
    by_file: dict[Path, Path] = {}
    for path in found:
        by_file.setdefault(real_path(path), path.absolute())
    unique = list(by_file.values())
    stems: dict[str, Path] = {}
    for path in unique:
        other = stems.setdefault(path.stem, path)
        if other != path:
            raise OptionError(f"{str(other)!r} and {str(path)!r} have the same name; their "
                             "outputs would be the same files (rename one, or paint them apart)")
    return unique
