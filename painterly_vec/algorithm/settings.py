"""How a photograph is painted, as one value: the style, the seed, the working size, where the
fine strokes go and a stroke budget.

Each front end (the command line, the vpype plugin, the studio's page) parses its text into a
:class:`PaintSettings` once, where the text comes in; batch, video and the studio hold one in
their own settings, and :meth:`PaintSettings.paint` paints with it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ..base.limits import DEFAULT_MAX_STROKES, check_max_strokes, check_refine
from ..base.seeding import SEED_RANGE, parse_seed
from ..errors import OptionError, Setting, shown
from ..style import Style, load_style, resolve_style
from .worksize import WORK_SIZE, check_work_size

if TYPE_CHECKING:
    from ..strokes.model import Layer, Painting
    from .budget import Budget

LayerCallback = Callable[[int, "Layer", object], None]
_SEED_FORM = " must be a whole number in 0 .. 2^64 - 1"


@dataclass(frozen=True)
class PaintSettings:
    """How a photograph is painted.

    Parameters
    ----------
    style : Style, str or Path
        The style, or a built-in style's name or a TOML file, loaded when the settings are
        made (see :func:`~painterly_vec.style.resolve_style` for ``--set`` overrides).
    seed : int
        Keys every random choice.
    work_size : int or None
        The longer side a larger photo is painted at (None: every pixel).
    emphasis : "auto", Path or None
        Where the fine strokes go: found in the photo ("auto") or read from a map's file
        (for :func:`~painterly_vec.paint_many`, a folder of maps, one of each photo's name).
    strokes : int or None
        A stroke budget: paint about this many strokes, choosing the threshold and working
        size (see :mod:`.budget`).
    max_strokes : int
        A bound: a painting that could make more strokes (a stroke a cell of each layer's
        grid, at the working size) is refused before it is painted.
    refine : float
        Seconds of refining after painting (see :mod:`painterly_vec.algorithm.refine`): the same
        number of strokes, closer to the photo; 0 (the default) paints as the paper does.

    Examples
    --------
    >>> import numpy as np, painterly_vec as pv
    >>> settings = pv.PaintSettings.parse("pointillist", ("radii=4",), seed="7")
    >>> settings.style.radii, settings.seed
    ((4.0,), 7)
    >>> painting, budget = settings.paint(np.full((24, 32, 3), 90, np.uint8))
    >>> painting.stroke_count > 0, budget is None
    (True, True)
    """

    style: Style = field(default_factory=Style)  # a name or a file is loaded when made
    seed: int = 0
    work_size: int | None = WORK_SIZE
    emphasis: str | Path | None = None
    strokes: int | None = None
    max_strokes: int = DEFAULT_MAX_STROKES
    refine: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.style, str | Path):  # a built-in name or a TOML file
            object.__setattr__(self, "style", load_style(self.style))
        if not isinstance(self.style, Style):
            raise OptionError(Setting("style", shown(self.style)),
                              " must be a style's name, its TOML file or a Style")
        low, high = SEED_RANGE
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) \
                or not low <= self.seed <= high:
            raise OptionError(Setting("seed", shown(self.seed)), _SEED_FORM)
        check_work_size(self.work_size)
        if self.emphasis is not None and (not isinstance(self.emphasis, str | Path)
                                          or not str(self.emphasis).strip()):
            raise OptionError(Setting("emphasis", shown(self.emphasis)),
                              " must be auto or a map's file")
        if isinstance(self.emphasis, str) and self.emphasis != "auto":
            object.__setattr__(self, "emphasis", Path(self.emphasis))
        if self.strokes is not None and (isinstance(self.strokes, bool)
                                         or not isinstance(self.strokes, int)
                                         or self.strokes < 1):
            raise OptionError(Setting("strokes", shown(self.strokes)),
                              " must be a whole number of at least 1")
        check_max_strokes(self.max_strokes)
        object.__setattr__(self, "refine", check_refine(self.refine))

    @classmethod
    def parse(cls, style: str | Path | Style = "impressionist",
              assignments: tuple[str, ...] | str = (),
              *, seed: int | str = 0, work_size: int | None = WORK_SIZE,
              emphasis: str | Path | None = None, strokes: int | None = None,
              max_strokes: int = DEFAULT_MAX_STROKES, refine: float = 0.0) -> PaintSettings:
        """Settings from what a person typed: a style name or file with its ``--set``
        assignments, a seed as text or a number, and the rest as the options give them.

        Parameters
        ----------
        style : str, Path or Style
            A built-in style name, a TOML style file or a style.
        assignments : tuple of str, or str
            ``key=value`` overrides of the style, as ``--set`` takes them (or one).
        seed : int or str
            A whole number in 0 .. 2^64 - 1, as text ("42", "1_000") or a number.
        work_size, emphasis, strokes, max_strokes, refine
            As the class takes them.

        Returns
        -------
        PaintSettings
            The settings, checked; :class:`OptionError` or :class:`StyleError` names the first
            that cannot be used.
        """
        if isinstance(assignments, str):  # one assignment, not its letters
            assignments = (assignments,)
        try:
            number = parse_seed(str(seed))
        except OptionError:
            raise OptionError(Setting("seed", shown(seed)), _SEED_FORM) from None
        return cls(resolve_style(style, assignments), number, work_size, emphasis, strokes,
                   max_strokes, refine)

    def work_shape(self, height: int, width: int,
                   budget: Budget | None = None) -> tuple[int, int] | None:
        """The (height, width) a ``height`` x ``width`` photo is painted at: scaled to the
        working size, or to the one a stroke ``budget`` chose; None at its own size.

        Parameters
        ----------
        height, width : int
            The photo's size in pixels.
        budget : Budget, optional
            What a stroke budget chose; its working size replaces the settings' own.

        Returns
        -------
        tuple of int or None
            The (height, width) to paint at, or None when the photo is painted as it is.

        Examples
        --------
        >>> PaintSettings(work_size=500).work_shape(600, 1000)
        (300, 500)
        >>> PaintSettings(work_size=None).work_shape(600, 1000) is None
        True
        """
        from .worksize import work_shape

        return work_shape(height, width, self.work_size if budget is None else budget.work_size)

    def fingerprint(self) -> str:
        """The settings but the seed as text, a line each and the style's TOML last, as a
        video job's plan records them (emphasis only when given).

        Returns
        -------
        str
            ``work_size=...``, then ``emphasis=...`` if set, then the style as TOML. The
            stroke budget is not in it (a video paints without one).
        """
        emphasis = "" if self.emphasis is None else f"emphasis={self.emphasis}\n"
        return f"work_size={self.work_size}\n{emphasis}{self.style.to_toml()}"

    def paint(self, image: np.ndarray, *, emphasis: np.ndarray | None = None,
              on_layer: LayerCallback | None = None,
              timings: dict[str, float] | None = None,
              on_step: Callable[[str, int, int], None] | None = None
              ) -> tuple[Painting, Budget | None]:
        """The painting of ``image`` and, with a stroke budget, what the budget chose (None
        without one).

        Parameters
        ----------
        image : ndarray
            H x W x 3 uint8 RGB; grey, RGBA and 16-bit images are converted.
        emphasis : ndarray, optional
            The map already made from these settings' emphasis (as ``paint`` does it, with its
            notes said), to use instead of making it again.
        on_layer : callable, optional
            ``on_layer(number, layer, reference)`` after each layer, as
            :func:`~painterly_vec.algorithm.painter.paint` calls it. With a stroke budget,
            which paints several times, it is called for the kept layers once the painting
            is made, with ``reference`` None.
        timings : dict, optional
            Accumulates the seconds of each stage, as :func:`~painterly_vec.paint` does;
            left untouched with a stroke budget.
        on_step : callable, optional
            ``on_step("refine", done, total)`` as refining tries its moves. ``on_layer``
            hears the layers as they were painted, before refining.

        Returns
        -------
        tuple
            The :class:`~painterly_vec.Painting`, and the
            :class:`~painterly_vec.algorithm.budget.Budget` a stroke budget chose (None
            without one).
        """
        from .painter import paint

        where = self.emphasis if emphasis is None else emphasis
        budget = None
        if self.strokes is None:
            painting = paint(image, self.style, seed=self.seed, work_size=self.work_size,
                             on_layer=on_layer, timings=timings, emphasis=where,
                             max_strokes=self.max_strokes)
        else:
            from .budget import paint_to_budget

            painting, budget = paint_to_budget(image, self.style, self.strokes, seed=self.seed,
                                               work_size=self.work_size, emphasis=where)
            if on_layer is not None:  # the budget paints several times: the kept layers
                for number, layer in enumerate(painting.layers, start=1):
                    on_layer(number, layer, None)
        if self.refine:
            from ..formats.images import as_rgb8
            from .refine import refine

            def moves(done: int, total: int) -> None:
                if on_step is not None:
                    on_step("refine", done, total)

            photo = as_rgb8(image)
            height, width = photo.shape[:2]
            painting = refine(painting, photo, self.refine, style=self.style, seed=self.seed,
                              shape=self.work_shape(height, width, budget), on_moves=moves)
        return painting, budget


def check_no_budget(settings: PaintSettings, where: str) -> None:
    """:class:`OptionError` for settings with a stroke budget, which ``where`` does not take:
    a budget chooses one photo's threshold by painting it several times."""
    if settings.strokes is not None:
        raise OptionError(Setting("strokes", str(settings.strokes)),
                          f" applies to one photo (paint --strokes), not to {where}")


def check_no_refine(settings: PaintSettings, where: str) -> None:
    """:class:`OptionError` for settings that refine, which ``where`` does not do: a video's
    strokes are carried from frame to frame, not refined one frame at a time."""
    if settings.refine:
        raise OptionError(Setting("refine", f"{settings.refine:g}"),
                          f" applies to photos (paint, batch), not to {where}")
