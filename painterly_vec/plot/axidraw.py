"""AxiDraw's layer names: the layer number first, then control codes, then the pen's name.

AxiDraw's software (its Inkscape extension, CLI and Python API; see "AxiDraw Layer Control"
on Evil Mad Scientist's wiki) reads a layer's name so, and vpype takes its first number for
the layer's: ``!`` before the number pauses the plot before that layer
(here before every layer but the first: a pen change, or a refill between runs); ``+S`` sets
the pen-down speed in percent of AxiDraw's top speed, ``+H`` the pen-down height in percent.
``3+S23+H40 red`` plots layer 3 at 23% speed with the pen at 40%; ``!4 blue`` stops first.
AxiDraw numbers layers 0 to 1000, and plots them in that order (as ours are numbered).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from ..errors import OptionError, Setting

# AxiDraw's top pen-down speed (its speed_lim_xy_hr, 8.6979 in/s) in mm/s.
TOP_SPEED_MM_S = 8.6979 * 25.4
MAX_LAYER = 1000  # AxiDraw reads layer numbers 0 to 1000


@dataclass(frozen=True)
class AxiDraw:
    """Layer names in AxiDraw's syntax: ``speed`` and ``height`` in percent (None: AxiDraw's
    own settings)."""

    speed: int | None = None
    height: int | None = None

    @classmethod
    def from_options(cls, axidraw: bool, speed: float | None,
                     pen_height: float | None) -> AxiDraw | None:
        """``speed`` in mm/s (the plot's ``speed`` as given, or None), ``pen_height`` 0..100."""
        if not axidraw:
            if pen_height is not None:
                raise OptionError(Setting("pen_height"), " applies to AxiDraw layer names: "
                                  "give ", Setting("axidraw"))
            return None
        if pen_height is not None and not 0 <= pen_height <= 100:  # also refuses nan
            raise OptionError(Setting("pen_height", f"{pen_height:g}"),
                              " must be a percentage, 0 to 100")
        percent = None
        if speed is not None:
            percent = round(speed / TOP_SPEED_MM_S * 100)
            if not 1 <= percent <= 100:  # +S takes 1 to 100
                raise OptionError(Setting("speed", f"{speed:g}"), " mm/s is "
                                  f"{speed / TOP_SPEED_MM_S:.1%} of AxiDraw's top speed "
                                  f"({TOP_SPEED_MM_S:.0f} mm/s); its layer names take 1% to "
                                  "100%")
        return cls(percent, None if pen_height is None else round(pen_height))

    def label(self, number: int, name: str, *, pause: bool) -> str:
        """A layer's name: ``!`` if it pauses, its number, the codes, then ``name``.

        Examples
        --------
        >>> AxiDraw(speed=23, height=40).label(2, "red", pause=True)
        '!2+S23+H40 red'
        """
        codes = "".join(f"+{code}{value}" for code, value in (("S", self.speed),
                                                               ("H", self.height))
                        if value is not None)
        return f"{'!' if pause else ''}{number}{codes} {name}"

    def name_groups(self, groups: list) -> list:
        """The plot's groups (:class:`~.groups.PlotGroup`) with their AxiDraw labels;
        :class:`OptionError` if there are more than AxiDraw numbers."""
        if groups and max(group.number for group in groups) > MAX_LAYER:
            raise OptionError(Setting("axidraw"), f": the plot has {len(groups):,} layers, and "
                              f"AxiDraw numbers at most {MAX_LAYER} (give a longer ",
                              Setting("refill"), ")")
        return [replace(group, label=self.label(group.number, group.layer_name, pause=i > 0))
                for i, group in enumerate(groups)]
