"""Painting many photographs: one task per image, on any engine, the same bytes on all.

A task gets the image's bytes and returns its outputs' bytes; only the caller reads and writes
files. So workers need no shared folder (a Dask worker on another machine sees neither the
inputs nor the output folder), every output is written whole by one process (temporary file,
then rename), and a batch stopped at any point keeps every image it finished. A still and its
outputs are a few megabytes: shipping them costs far less than painting them.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..algorithm.settings import PaintSettings, check_no_budget
from ..base.files import real_path, write_bytes_atomic
from ..errors import InputError, OptionError, PainterlyError, Part, Setting, in_words, shown
from ..export.options import OutputOptions
from ..export.outputs import KINDS
from ..formats.images import read_image_bytes
from ..run.engine import Engine, EngineLost, Outcome, WorkerDied, peak_memory_mb
from ..style import Style, load_style
from .inputs import collect_images
from .maps import check_emphasis, find_maps, missing_map

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class BatchSettings:
    """How every image of a batch is painted and written: the task's settings.

    ``outputs`` holds "svg" and any of "png", "pdf", "json"; ``options`` the print and plot
    options of every image (each image's printed size follows its own shape); ``emphasis`` is
    None or "auto" (each image's own emphasis map, see :mod:`painterly_vec.algorithm.emphasis`);
    a folder of maps is read by :func:`paint_many`, which gives each task its image's map.
    """

    paint: PaintSettings = PaintSettings()
    outputs: tuple[str, ...] = ("svg",)
    options: OutputOptions = OutputOptions()

    def __post_init__(self) -> None:
        if set(self.outputs) - set(KINDS) or "svg" not in self.outputs:
            raise OptionError(f"outputs {self.outputs} must hold 'svg' and only "
                              f"{', '.join(KINDS)}")
        if self.paint.emphasis not in (None, "auto"):
            raise OptionError(Setting("emphasis", shown(self.paint.emphasis)), " must be None "
                              "or 'auto' (paint_many gives each task its map from a folder)")
        check_no_budget(self.paint, "a batch")


@dataclass(frozen=True)
class ImageResult:
    """One image of a batch.

    Parameters
    ----------
    source : Path
        The image.
    status : str
        "painted", "skipped" (its outputs were there) or "failed".
    outputs : tuple of Path
        The files written.
    strokes : int
        The painting's strokes.
    note : str, optional
        What was done to the image or its map on the way (a CMYK JPEG converted, ...).
    error : str, optional
        Why it failed, in one line.
    peak_mb : float
        The peak memory of the process that painted it.
    error_parts : tuple
        ``error`` in parts, for a front end to name the settings it names.

    Examples
    --------
    >>> ImageResult(Path("a.png"), "skipped").outputs
    ()
    """

    source: Path
    status: str
    outputs: tuple[Path, ...] = ()
    strokes: int = 0
    note: str | None = None
    error: str | None = None
    peak_mb: float = 0.0  # the peak memory of the process that painted it
    # ``error`` in parts (PainterlyError.parts), for a front end to name the settings it names.
    error_parts: tuple[Part, ...] = ()


@dataclass
class BatchReport:
    """What a batch did, image by image, and how long it took.

    Parameters
    ----------
    results : list of ImageResult
        Each image's result, in the order they were known.
    seconds : float
        The batch's time.
    stopped : str, optional
        Why the batch ended before every image was painted (its engine was lost: a Dask
        scheduler went away).
    unfinished : int
        The images that then have no result.

    Examples
    --------
    >>> report = BatchReport([ImageResult(Path("a.png"), "failed", error="empty")])
    >>> report.failed, report.count("painted")
    (1, 0)
    """

    results: list[ImageResult] = field(default_factory=list)
    seconds: float = 0.0
    stopped: str | None = None
    unfinished: int = 0

    @property
    def peak_worker_mb(self) -> float:
        """The most memory any process that painted held, in megabytes."""
        return max((result.peak_mb for result in self.results), default=0.0)

    def count(self, status: str) -> int:
        """How many images ended with ``status``.

        Parameters
        ----------
        status : str
            "painted", "skipped" or "failed".

        Returns
        -------
        int
            The images of the batch with that status.
        """
        return sum(result.status == status for result in self.results)

    @property
    def failed(self) -> int:
        return self.count("failed")


def output_paths(source: Path, out_dir: Path, kinds: Sequence[str]) -> dict[str, Path]:
    return {kind: out_dir / f"{source.stem}.{kind}" for kind in kinds}


def paint_image(name: str, data: bytes, settings: BatchSettings,
                emphasis_file: tuple[str, bytes] | None = None) -> dict[str, Any]:
    """The task: an image's bytes in, its outputs' bytes out (and its stroke count and note).

    ``emphasis_file`` is the name and bytes of the image's emphasis map file, if it has one.
    The output is the same, byte for byte, in any process on any machine.
    """
    from ..algorithm.emphasis import decode_map, fit_map
    from ..export.pipeline import paint_photo, read_photo

    max_pixels = settings.options.max_pixels
    photo = read_photo(data, name, max_pixels)
    emphasis: np.ndarray | None = None
    map_notes: list[str] = []
    if emphasis_file is not None:  # as paint --emphasis FILE reads it
        map_name, map_data = emphasis_file
        emphasis, map_notes = fit_map(decode_map(map_data, map_name, max_pixels),
                                      photo.height, photo.width, f"emphasis map {map_name!r}")
    painted = paint_photo(photo, settings.paint, settings.options,
                          png="png" in settings.outputs, emphasis=emphasis)
    notes = [*painted.notes, *map_notes]
    return {"files": painted.encode(settings.outputs), "strokes": painted.painting.stroke_count,
            "note": "; ".join(notes) or None, "peak_mb": peak_memory_mb()}


def paint_many(inputs: Sequence[str | Path] | str | Path,
               settings: PaintSettings | str | Path | Style | None = None, *,
               out_dir: str | Path, png: bool = False, pdf: bool = False, json: bool = False,
               options: OutputOptions | None = None, workers: int | None = None,
               scheduler: str | None = None, executor: Any = None, force: bool = False,
               on_image: Callable[[ImageResult], None] | None = None) -> BatchReport:
    """Paint every image that ``inputs`` names into ``out_dir/<stem>.svg`` (and .png, .pdf,
    .json when asked).

    Parameters
    ----------
    inputs : sequence of str or Path, str or Path
        Image files, folders of images and glob patterns, or one.
    settings : PaintSettings, str, Path or Style, optional
        How every image is painted (default: Impressionist, seed 0); a style alone (its
        name, file or value) paints with the other settings' defaults. A ``PaintSettings``'s
        ``emphasis`` is "auto" (fine strokes on each image's faces and salient regions) or
        a folder of maps, one of each image's name (``<folder>/<stem>.png`` or another image
        type), as ``paint --emphasis`` paints with that file; an image without one fails
        alone.
    out_dir : str or Path
        Where the outputs go; made if it does not exist (its parent must).
    png, pdf, json : bool
        Also write these outputs.
    options : OutputOptions, optional
        The print and plot options (see :class:`~painterly_vec.export.options.OutputOptions`).
    workers : int, optional
        Local worker processes (default: every core; 1 paints in this process).
    scheduler : str, optional
        The address of a running Dask scheduler, e.g. ``"tcp://10.0.0.5:8786"``.
    executor : concurrent.futures.Executor or distributed.Client, optional
        Run the tasks there instead; the caller keeps it open and shuts it down.
    force : bool
        Paint images whose outputs all exist too (by default they are skipped, so a batch that
        was stopped goes on where it was).
    on_image : callable, optional
        Called with each :class:`ImageResult` as it is known.

    Returns
    -------
    BatchReport
        Every image's result; ``report.failed`` counts the images that could not be painted,
        ``report.stopped`` says why a batch ended early (its Dask scheduler went away).

    Examples
    --------
    >>> import tempfile, numpy as np, skimage.io
    >>> folder = Path(tempfile.mkdtemp())
    >>> skimage.io.imsave(folder / "grey.png", np.full((24, 32, 3), 90, np.uint8),
    ...                   check_contrast=False)
    >>> report = paint_many([folder / "grey.png"], out_dir=folder / "out", workers=1)
    >>> [r.status for r in report.results], sorted(p.name for p in (folder / "out").iterdir())
    (['painted'], ['grey.svg'])
    """
    started = time.perf_counter()
    Engine.check(workers=workers, scheduler=scheduler, executor=executor)
    how = settings if isinstance(settings, PaintSettings) else \
        PaintSettings(load_style("impressionist" if settings is None else settings))
    check_emphasis(how.emphasis)
    kinds = ("svg",) + tuple(k for k, on in (("png", png), ("pdf", pdf), ("json", json)) if on)
    # A folder of maps is read here, each image's map shipped with it; "auto" is the task's.
    folder = how.emphasis if isinstance(how.emphasis, Path) else None
    batch = BatchSettings(replace(how, emphasis=None) if folder else how, outputs=kinds,
                          options=options or OutputOptions())
    sources = collect_images(inputs)
    out_dir = Path(out_dir)
    _check_out_dir(out_dir, sources, batch.outputs)
    maps = None if folder is None else find_maps(folder, sources)
    report = BatchReport()

    def record(result: ImageResult) -> None:
        report.results.append(result)
        if on_image is not None:
            on_image(result)

    todo = _to_paint(sources, out_dir, batch.outputs, force, record)
    out_dir.mkdir(exist_ok=True)
    try:
        with Engine(workers=workers, scheduler=scheduler, executor=executor) as engine:
            for outcome in engine.run(paint_image, _tasks(todo, batch, record, folder, maps)):
                record(_finish(outcome, out_dir, batch))
    except EngineLost as lost:  # what was finished is written; the rest waits for a rerun
        report.stopped = str(lost)
        report.unfinished = len(sources) - len(report.results)
    report.seconds = time.perf_counter() - started
    return report


def _to_paint(sources: Sequence[Path], out_dir: Path, kinds: Sequence[str], force: bool,
              record: Callable[[ImageResult], None]) -> list[Path]:
    """The images to paint: unless ``force``, those with every output written are recorded
    as skipped instead (a batch that was stopped goes on where it was)."""
    todo = []
    for source in sources:
        targets = output_paths(source, out_dir, kinds)
        if not force and all(p.is_file() for p in targets.values()):
            record(ImageResult(source, "skipped", tuple(targets.values())))
        else:
            todo.append(source)
    return todo


def _check_out_dir(out_dir: Path, sources: Sequence[Path], kinds: Sequence[str]) -> None:
    if out_dir.exists() and not out_dir.is_dir():
        raise OptionError(f"output folder {str(out_dir)!r} is a file")
    if not out_dir.parent.is_dir():
        what = "is a file, not a folder" if out_dir.parent.exists() else "does not exist"
        raise OptionError(f"output folder {str(out_dir)!r}: {str(out_dir.parent)!r} {what}")
    inputs = {real_path(source) for source in sources}
    for source in sources:
        for path in output_paths(source, out_dir, kinds).values():
            if real_path(path) in inputs:
                raise OptionError(f"{str(path)!r} would be written over an input; choose "
                                  "another output folder")


def _tasks(sources: Sequence[Path], settings: BatchSettings,
           record: Callable[[ImageResult], None], folder: Path | None = None,
           maps: dict[Path, Path] | None = None) -> Iterator[tuple[Path, tuple]]:
    """Each image's task, its file (and its map's, from ``maps`` of ``folder``) read only when
    a worker is free for it."""
    for source in sources:
        try:
            task = _task(source, settings, folder, maps)
        except InputError as error:  # one image's problem does not stop the batch
            record(ImageResult(source, "failed", error=str(error), error_parts=error.parts))
            continue
        yield source, task


def _task(source: Path, settings: BatchSettings, folder: Path | None,
          maps: dict[Path, Path] | None) -> tuple:
    """:func:`paint_image`'s arguments for an image: its bytes, and its map's if there is a
    folder of maps (each bound by the pixel budget before it is read)."""
    max_pixels = settings.options.max_pixels
    data = read_image_bytes(source, max_pixels)
    if folder is None or maps is None:
        return str(source), data, settings
    if source not in maps:
        raise missing_map(source, folder)
    from ..algorithm.emphasis import read_map_bytes

    return str(source), data, settings, (str(maps[source]), read_map_bytes(maps[source],
                                                                            max_pixels))


def _finish(outcome: Outcome, out_dir: Path, settings: BatchSettings) -> ImageResult:
    """Write a finished image's outputs, or say why it failed."""
    source = Path(str(outcome.key))
    if outcome.error is not None:
        parts = _reason(outcome.error)
        if str(source) not in in_words(parts):
            parts = (f"{source}: ", *parts)
        return ImageResult(source, "failed", error=in_words(parts), error_parts=parts)
    targets = output_paths(source, out_dir, settings.outputs)
    try:
        for kind, path in targets.items():
            write_bytes_atomic(path, outcome.result["files"][kind])
    except OSError as error:
        return ImageResult(source, "failed", error=f"{source}: cannot write "
                           f"{error.filename!r}: {error.strerror or error}")
    return ImageResult(source, "painted", tuple(targets.values()),
                       strokes=outcome.result["strokes"], note=outcome.result["note"],
                       peak_mb=outcome.result["peak_mb"])


def _reason(error: BaseException) -> tuple[Part, ...]:
    if isinstance(error, PainterlyError):
        return error.parts
    if isinstance(error, WorkerDied):
        return (str(error),)
    if isinstance(error, MemoryError):
        return ("out of memory",)
    return (f"{type(error).__name__}: {error}",)
