"""Strokes packed in flat arrays: item i is rows ``offsets[i]:offsets[i + 1]`` of ``points``.

Brush layers (:class:`~painterly_vec.strokes.model.Layer`) and pen paths
(:class:`~painterly_vec.plot.paths.Paths`) keep their strokes so, one array of points for all
and n + 1 offsets, because per-stroke arrays cost a numpy call each. Offsets are made from
lengths, rows gathered and parts joined only here, so that every packed container agrees.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any, ClassVar, Self

import numpy as np


class Packed:
    """What every packed container has: ``points`` (P x 2) and ``offsets`` (n + 1, from 0).

    Subclasses are dataclasses; ``ITEM_FIELDS`` names their arrays of one row per item (colours,
    ids, ...), which :meth:`take` and :meth:`concatenate` carry with the points. An item field
    may be None (not known), and stays None.
    """

    points: np.ndarray
    offsets: np.ndarray
    ITEM_FIELDS: ClassVar[tuple[str, ...]] = ()

    def take(self, index: Any, reverse: np.ndarray | None = None) -> Self:
        """The items at ``index`` (positions, or a mask of items to keep), in that order; those
        with ``reverse`` set have their points backwards."""
        index = np.arange(len(self))[np.asarray(index, dtype=None if len(index) else np.int64)]
        rows, offsets = gather(self.offsets, index, reverse=reverse)
        items = {name: None if (values := getattr(self, name)) is None else values[index]
                 for name in self.ITEM_FIELDS}
        return dataclasses.replace(self, points=self.points[rows],  # type: ignore[type-var]
                                   offsets=offsets, **items)

    @classmethod
    def concatenate(cls, parts: Sequence[Self]) -> Self:
        """The items of ``parts`` (at least one) one after the other, with the first part's
        other fields (a layer's radius and opacity, paths' kind)."""
        first = parts[0]
        if len(parts) == 1:
            return first  # packed containers are values: nothing to copy
        points, offsets = join(parts)
        items = {name: None if any(getattr(p, name) is None for p in parts)
                 else np.concatenate([getattr(p, name) for p in parts])
                 for name in cls.ITEM_FIELDS}
        return dataclasses.replace(first, points=points,  # type: ignore[type-var]
                                   offsets=offsets, **items)

    def __len__(self) -> int:
        return len(self.offsets) - 1

    @property
    def lengths(self) -> np.ndarray:
        """The number of points of each item."""
        return np.diff(self.offsets)

    @property
    def starts(self) -> np.ndarray:
        """Each item's first point."""
        return self.points[self.offsets[:-1]]

    @property
    def ends(self) -> np.ndarray:
        """Each item's last point."""
        return self.points[self.offsets[1:] - 1]


def offsets_from_lengths(lengths: Sequence[int] | np.ndarray) -> np.ndarray:
    """The n + 1 offsets (int64) of n items of these lengths: 0, then the running total.

    Examples
    --------
    >>> offsets_from_lengths([3, 1, 2]).tolist()
    [0, 3, 4, 6]
    >>> offsets_from_lengths([]).tolist()
    [0]
    """
    lengths = np.asarray(lengths, dtype=np.int64)
    offsets = np.zeros(len(lengths) + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    return offsets


def gather(offsets: np.ndarray, index: np.ndarray,
           reverse: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """The point rows of items ``index`` (positions, in that order) and their new offsets;
    items with ``reverse`` set have their rows backwards.

    Examples
    --------
    >>> rows, offsets = gather(np.array([0, 3, 4, 6]), np.array([2, 0]),
    ...                        reverse=np.array([True, False]))
    >>> rows.tolist(), offsets.tolist()
    ([5, 4, 0, 1, 2], [0, 2, 5])
    """
    index = np.asarray(index, dtype=np.int64)
    lengths = offsets[index + 1] - offsets[index]
    new = offsets_from_lengths(lengths)
    within = np.arange(new[-1]) - np.repeat(new[:-1], lengths)
    if reverse is None:
        return np.repeat(offsets[index], lengths) + within, new
    reverse = np.asarray(reverse, dtype=bool)
    first = np.repeat(np.where(reverse, offsets[index + 1] - 1, offsets[index]), lengths)
    return first + np.repeat(np.where(reverse, -1, 1), lengths) * within, new


def join(parts: Sequence[Packed]) -> tuple[np.ndarray, np.ndarray]:
    """The points and offsets of the items of ``parts`` one after the other (at least one).

    Examples
    --------
    >>> from painterly_vec.strokes.model import Layer
    >>> a = Layer(radius=1.0, opacity=1.0, points=np.zeros((3, 2)), offsets=[0, 1, 3],
    ...           colors=np.zeros((2, 3)))
    >>> b = Layer(radius=1.0, opacity=1.0, points=np.ones((2, 2)), offsets=[0, 2],
    ...           colors=np.zeros((1, 3)))
    >>> points, offsets = join([a, b])
    >>> len(points), offsets.tolist()
    (5, [0, 1, 3, 5])
    """
    points = np.concatenate([part.points for part in parts])
    return points, offsets_from_lengths(np.concatenate([part.lengths for part in parts]))
