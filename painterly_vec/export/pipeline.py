"""From a photograph to every file of its painting: the steps ``paint``, batch, the vpype
plugin and the studio share.

:func:`read_photo` decodes a photo's bytes through the one photo decoder and keeps its note;
:func:`paint_photo` checks the outputs asked for against the photo's size, makes the emphasis
map, paints, and builds what the outputs draw (the painting or its plot); :func:`write_painted`
makes every file asked for (SVG, PNG, PDF, stroke data, pen previews, the PNG after each
layer, the emphasis map, the timelapse, the self-drawing SVG) and commits them in one atomic
write: all of them or none, the old files kept when one fails.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..algorithm.settings import LayerCallback, PaintSettings
from ..base.files import Writer, write_all_atomic
from ..base.limits import DEFAULT_MAX_PIXELS
from ..formats.svg_animation import DEFAULT_SECONDS
from .options import OutputOptions
from .outputs import Drawing, Export
from .png import Bands, LayerPngs
from .timelapse import Timelapse, TimelapsePlan

if TYPE_CHECKING:
    from ..algorithm.budget import Budget
    from ..strokes.model import Layer, Painting

__all__ = ["Painted", "Photo", "Targets", "Written", "paint_photo", "read_photo",
           "write_painted"]

# (what, done, total): a long step's progress, as write_painted reports it.
StepCallback = Callable[[str, int, int], None]


@dataclass(frozen=True, eq=False)
class Photo:
    """An image to paint, as the command line reads it.

    Parameters
    ----------
    image : ndarray
        H x W x 3 uint8 RGB.
    name : str
        What messages call it: its file's path or name.
    note : str
        What the decoder did to it ("grey, painted as RGB", the first frame of several; empty if
        nothing).

    Examples
    --------
    >>> import numpy as np
    >>> photo = Photo(np.zeros((24, 32, 3), np.uint8), "black.png")
    >>> photo.width, photo.height, photo.note
    (32, 24, '')
    """

    image: np.ndarray
    name: str
    note: str = ""

    @property
    def width(self) -> int:
        return int(self.image.shape[1])

    @property
    def height(self) -> int:
        return int(self.image.shape[0])


def read_photo(data: bytes, name: str, max_pixels: int = DEFAULT_MAX_PIXELS) -> Photo:
    """The photo in the bytes of an image file, decoded as ``paint`` decodes it.

    Parameters
    ----------
    data : bytes
        The file's bytes (PNG, JPEG, TIFF, WebP, ... as OpenCV and Pillow read them).
    name : str
        The file's name, for messages and to tell its kind.
    max_pixels : int
        Refuse images of more pixels, from the header, before decoding.

    Returns
    -------
    Photo
        8-bit RGB, with the decoder's note.

    Raises
    ------
    InputError
        If the bytes are no image that can be used (empty, truncated, too large).

    Examples
    --------
    >>> import cv2, numpy as np
    >>> data = cv2.imencode(".png", np.full((24, 32), 90, np.uint8))[1].tobytes()
    >>> photo = read_photo(data, "grey.png")
    >>> photo.image.shape, photo.note
    ((24, 32, 3), 'grey, painted as RGB')
    """
    from ..formats.images import decode_photo

    image, note = decode_photo(data, name, max_pixels)
    return Photo(image, name, note)


@dataclass(frozen=True, eq=False)
class Painted:
    """A photo painted, as :func:`paint_photo` gives it.

    Parameters
    ----------
    photo : Photo
        What was painted.
    export : Export
        Its outputs, checked against its size.
    painting : Painting
        The strokes.
    drawing : Painting or Plot
        What the outputs draw: the painting (or its visible strokes), or its pen plot.
    budget : Budget, optional
        What a stroke budget chose (None without one).
    emphasis : ndarray, optional
        The emphasis map used (H x W uint8), if any.
    layers : tuple of bytes
        The PNG of the painting after each layer, when asked.
    notes : tuple of str
        What was said of the photo and the map.
    bands : Bands, optional
        The PNG, drawn as the layers were painted, when one was asked for.

    Examples
    --------
    >>> import numpy as np
    >>> from painterly_vec.algorithm.settings import PaintSettings
    >>> painted = paint_photo(Photo(np.full((24, 32, 3), 90, np.uint8), "grey"),
    ...                       PaintSettings.parse("pointillist"))
    >>> painted.drawing is painted.painting, sorted(painted.encode(["svg", "json"]))
    (True, ['json', 'svg'])
    """

    photo: Photo
    export: Export
    painting: Painting
    drawing: Drawing
    budget: Budget | None = None
    emphasis: np.ndarray | None = None
    layers: tuple[bytes, ...] = ()
    notes: tuple[str, ...] = ()
    bands: Bands | None = None

    def encode(self, kinds: Sequence[str]) -> dict[str, bytes]:
        """The bytes of each output in ``kinds`` ("svg", "png", "pdf", "json"), by kind.

        Parameters
        ----------
        kinds : sequence of str
            The outputs to make (see :meth:`Export.encode`); the PNG comes from the bands
            drawn as the layers were painted, when they were started.

        Returns
        -------
        dict of str to bytes
            Each output's bytes, in the order of ``kinds``.
        """
        return self.export.encode(self.drawing, kinds, bands=self.bands)


def paint_photo(photo: Photo, settings: PaintSettings, options: OutputOptions | None = None, *,
                png: bool = False, pen_previews: bool = False, layer_pngs: bool = False,
                emphasis: np.ndarray | None = None, on_layer: LayerCallback | None = None,
                on_note: Callable[[str], None] | None = None,
                on_step: StepCallback | None = None) -> Painted:
    """Paint a photo for its outputs.

    Every check of the outputs against the photo's size comes first, before any painting.

    Parameters
    ----------
    photo : Photo
        What to paint.
    settings : PaintSettings
        How: the style, seed, working size, emphasis and stroke budget.
    options : OutputOptions, optional
        The print and plot options of the outputs (by default, the painting as it is).
    png, pen_previews : bool
        Whether a PNG, or pen previews, will be asked for (so that their sizes are checked;
        the PNG of a painting is drawn on the other core as its layers are painted).
    layer_pngs : bool
        Keep the painting after each layer as a PNG (``Painted.layers``).
    emphasis : ndarray, optional
        An emphasis map already made, used instead of the one ``settings.emphasis`` names.
    on_layer : callable, optional
        ``on_layer(number, layer, reference)`` after each layer, as
        :func:`~painterly_vec.algorithm.painter.paint` calls it (it may raise to stop).
    on_note : callable, optional
        ``on_note(text)`` hears the emphasis map's notes as they come.
    on_step : callable, optional
        ``on_step(what, done, total)`` hears the steps after the painting that may take long:
        ``"refine"`` (its moves counted), ``"plot"`` (pens, cuts, the plotting order) or
        ``"visible"`` (the strokes cut to what shows), those two with no count.

    Returns
    -------
    Painted
        The painting, what its outputs draw, and what was made on the way.

    Raises
    ------
    OptionError
        If an output cannot be made for a photo of this size (a PNG too large, a fill pen
        too thin for the brushes, pen previews without a plot).

    Examples
    --------
    >>> import numpy as np
    >>> from painterly_vec.algorithm.settings import PaintSettings
    >>> from painterly_vec.export.options import OutputOptions
    >>> painted = paint_photo(Photo(np.full((24, 32, 3), 90, np.uint8), "grey"),
    ...                       PaintSettings.parse("pointillist"),
    ...                       OutputOptions.parse(pens="2"), layer_pngs=True)
    >>> type(painted.drawing).__name__, len(painted.layers)
    ('Plot', 2)
    """
    options = options or OutputOptions()
    export = Export.prepare(options, photo.width, photo.height, seed=settings.seed,
                            radii=settings.style.radii, png=png, pen_previews=pen_previews)
    notes = [photo.note] if photo.note else []
    if emphasis is None and settings.emphasis is not None:
        from ..algorithm.emphasis import emphasis_map

        emphasis, map_notes = emphasis_map(settings.emphasis, photo.image,
                                           max_pixels=options.max_pixels)
        for note in map_notes:
            if on_note is not None:
                on_note(note)
        notes += map_notes
    layers = LayerPngs(photo.width, photo.height, settings.style.canvas) if layer_pngs else None
    bands = export.start_png(settings.style.canvas) if png else None

    def each_layer(number: int, layer: Layer, reference: object) -> None:
        if on_layer is not None:
            on_layer(number, layer, reference)
        if not settings.refine:  # else the refined layers are drawn, once refined
            draw(layer)

    def draw(layer: Layer) -> None:
        if layers is not None:
            layers.add(layer)
        if bands is not None:
            bands.add(layer)

    try:
        painting, budget = settings.paint(photo.image, emphasis=emphasis, on_layer=each_layer,
                                          on_step=on_step)
        if settings.refine:
            for layer in painting.layers:
                draw(layer)
        if on_step is not None and (options.plot is not None or options.visible_only):
            on_step("plot" if options.plot is not None else "visible", 0, 0)
        drawing = export.build(painting)
    except BaseException:
        if bands is not None:
            bands.cancel()
        raise
    return Painted(photo, export, painting, drawing, budget, emphasis,
                   tuple(layers.pngs) if layers is not None else (), tuple(notes), bands)


@dataclass(frozen=True)
class Targets:
    """Where a painting's files go; None: not written.

    Parameters
    ----------
    outputs : dict
        The outputs by kind ("svg", "png", "pdf", "json") and their paths.
    pen_previews : Path, optional
        The folder of one PNG per pen (a plot's).
    layers : Path, optional
        The folder of ``layer_<n>.png``, the painting after each layer.
    emphasis_map : Path, optional
        The emphasis map's PNG.
    timelapse : Timelapse, optional
        A video of the strokes being painted.
    animated_svg : Path, optional
        The SVG that paints itself, its strokes drawn in ``seconds``.
    seconds : float
        How long the self-drawing SVG takes.

    Examples
    --------
    >>> from pathlib import Path
    >>> Targets({"svg": Path("a.svg"), "png": None}).outputs["svg"]
    PosixPath('a.svg')
    """

    outputs: dict[str, Path | None] = field(default_factory=dict)
    pen_previews: Path | None = None
    layers: Path | None = None
    emphasis_map: Path | None = None
    timelapse: Timelapse | None = None
    animated_svg: Path | None = None
    seconds: float = DEFAULT_SECONDS


@dataclass(frozen=True)
class Written:
    """What :func:`write_painted` made.

    Parameters
    ----------
    outputs : dict
        Each output's bytes by kind, those written and those kept.
    timelapse : TimelapsePlan, optional
        The timelapse's frames (None without one).

    Examples
    --------
    >>> Written({"svg": b"<svg/>"}).timelapse is None
    True
    """

    outputs: dict[str, bytes]
    timelapse: TimelapsePlan | None = None


def write_painted(painted: Painted, targets: Targets, *, keep: Sequence[str] = (),
                  on_step: StepCallback | None = None) -> Written:
    """Make every file ``targets`` names and write them in one atomic write.

    Each file goes to a temporary beside it first, and only when all are there are they
    renamed into place: a failure to make or write any one leaves every old file as it was.

    Parameters
    ----------
    painted : Painted
        What :func:`paint_photo` gave.
    targets : Targets
        Where each file goes.
    keep : sequence of str
        Outputs made but not written (the SVG for standard output).
    on_step : callable, optional
        ``on_step(what, done, total)`` hears the steps that take long, as they go: the
        ``"timelapse"``'s frames drawn of its ``total``, and ``"PDF"`` (``0, 0``) before the
        PDF is made.

    Returns
    -------
    Written
        Each output's bytes, and the timelapse's plan.

    Raises
    ------
    OSError
        Naming the file that could not be written (a full disk); no file was changed.

    Examples
    --------
    >>> import tempfile, numpy as np
    >>> from painterly_vec.algorithm.settings import PaintSettings
    >>> painted = paint_photo(Photo(np.full((24, 32, 3), 90, np.uint8), "grey"),
    ...                       PaintSettings.parse("pointillist"), layer_pngs=True)
    >>> folder = Path(tempfile.mkdtemp())
    >>> written = write_painted(painted, Targets({"svg": folder / "a.svg"},
    ...                                          layers=folder / "layers"))
    >>> sorted(p.name for p in folder.rglob("*.*"))
    ['a.svg', 'layer_1.png', 'layer_2.png']
    """
    painting, page = painted.painting, painted.export.page
    # The largest first: a disk without room for the timelapse fails before the rest.
    files: list[tuple[Path, bytes | Writer]] = []
    plan = None
    if targets.timelapse is not None:
        plan = targets.timelapse.plan(painting.width, painting.height)
        files.append((Path(targets.timelapse.path),
                      _timelapse_writer(painting, targets, plan, on_step)))
    if targets.animated_svg is not None:
        from ..formats.svg_animation import animated_svg

        width, height = page.attributes() if page else (None, None)
        files.append((Path(targets.animated_svg),
                      animated_svg(painting, seconds=targets.seconds, width=width,
                                   height=height).encode("utf-8")))
    if targets.outputs.get("pdf") is not None and on_step is not None:
        on_step("PDF", 0, 0)
    made, outputs = painted.export.files(painted.drawing, targets.outputs,
                                         pen_previews=targets.pen_previews, keep=keep,
                                         bands=painted.bands)
    files += made
    if targets.layers is not None:
        files += [(Path(targets.layers) / f"layer_{number}.png", png)
                  for number, png in enumerate(painted.layers, start=1)]
    if targets.emphasis_map is not None and painted.emphasis is not None:
        from ..algorithm.emphasis import encode_map

        files.append((Path(targets.emphasis_map), encode_map(painted.emphasis)))
    write_all_atomic(files, folders=[Path(folder) for folder in (targets.pen_previews,
                                                                 targets.layers)
                                     if folder is not None])
    return Written(outputs, plan)


def _timelapse_writer(painting: Painting, targets: Targets, plan: TimelapsePlan,
                      on_step: StepCallback | None) -> Writer:
    """The timelapse encoded into the temporary it is given; its errors name the target."""
    from ..errors import PainterlyError
    from .timelapse import encode_timelapse, named_for

    timelapse = targets.timelapse
    assert timelapse is not None

    def on_frame(done: int) -> None:
        if on_step is not None:
            on_step("timelapse", done, plan.drawing)

    def write(temporary: Path) -> None:
        try:
            encode_timelapse(painting, temporary, plan, timelapse.hold, on_frame=on_frame)
        except (OSError, PainterlyError) as error:
            raise named_for(error, temporary, Path(timelapse.path)) from None

    return write
