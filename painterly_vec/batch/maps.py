"""A batch's folder of emphasis maps: ``maps/<stem>.<image suffix>`` is the map of each photo
``<stem>.*``, read by the caller and shipped to the task with the photo's bytes."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ..base.files import real_path
from ..errors import InputError, OptionError, Setting, shown
from ..formats.images import IMAGE_SUFFIXES

_FORMS = " must be 'auto' or a folder of emphasis maps (one per photo, of its name)"


def check_emphasis(emphasis: object) -> None:
    """An :class:`OptionError` for a batch's ``emphasis`` that is neither None, ``"auto"``
    nor a folder that exists."""
    if emphasis is None or emphasis == "auto":
        return
    if not isinstance(emphasis, (str, Path)) or not str(emphasis).strip():
        raise OptionError(Setting("emphasis", shown(emphasis)), _FORMS)
    path = Path(emphasis)
    if path.is_dir():
        return
    what = "is a file (paint takes one map, a batch a folder of them)" if path.exists() else \
        "does not exist"
    raise OptionError(Setting("emphasis", repr(str(emphasis))), f"{_FORMS}; it {what}")


def find_maps(folder: Path, sources: Sequence[Path]) -> dict[Path, Path]:
    """Each photo's map in ``folder``, by the photo's path (a photo without one has none).

    An :class:`OptionError` for a folder that holds a photo (its maps would be painted, and
    be their own maps) or two maps of one photo's name.
    """
    inside = real_path(folder)
    for source in sources:
        if real_path(source).parent == inside:
            raise OptionError(Setting("emphasis", repr(str(folder))), ": the folder of maps "
                              f"holds the input {str(source)!r}; keep the maps in a folder of "
                              "their own")
    by_stem: dict[str, list[Path]] = {}
    for path in sorted(folder.iterdir()):
        if path.suffix.lower() in IMAGE_SUFFIXES and path.is_file():
            by_stem.setdefault(path.stem, []).append(path)
    found = {}
    for source in sources:
        maps = by_stem.get(source.stem, [])
        if len(maps) > 1:
            raise OptionError(f"{str(maps[0])!r} and {str(maps[1])!r} are both maps of "
                              f"{str(source)!r}; keep one")
        if maps:
            found[source] = maps[0]
    return found


def missing_map(source: Path, folder: Path) -> InputError:
    """The error of a photo that has no map in ``folder``."""
    looked = str(folder / source.stem) + ".*"
    return InputError(f"{source}: no emphasis map {looked!r} in the ", Setting("emphasis"),
                      " folder (one map per photo, of its name)")
