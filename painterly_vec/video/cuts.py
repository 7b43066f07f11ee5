"""Scene cuts: how much a frame changed from the one before, and when that is a cut.

A cut is a mean grey-level change above :data:`CUT_FACTOR` times the median of the last
:data:`CUT_HISTORY` changes, and above :data:`CUT_FLOOR`: a steady pan changes every frame by
about as much, a new shot by many times that.
"""

from __future__ import annotations

import numpy as np

from .flow import grey

CUT_FACTOR = 4.0
CUT_FLOOR = 30.0
CUT_HISTORY = 30


def scene_change(previous: np.ndarray, source: np.ndarray,
                 recent: tuple[float, ...]) -> tuple[float, bool]:
    """The mean grey-level change between two frames, and whether it is a scene cut after
    the ``recent`` changes (the last :data:`CUT_HISTORY` of them)."""
    change = float(np.mean(np.abs(grey(source).astype(np.int16)
                                  - grey(previous).astype(np.int16))))
    typical = float(np.median(recent)) if recent else 0.0
    return change, change > max(CUT_FLOOR, CUT_FACTOR * typical)
