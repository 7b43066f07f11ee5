"""Many photographs painted as one task each, on any engine; outputs written by the caller.

``paint_many``, ``collect_images``, ``BatchReport`` and ``ImageResult`` are importable from
here; they load on first use.
"""

from importlib import import_module
from typing import TYPE_CHECKING

_EXPORTS = {"paint_many": "tasks", "collect_images": "inputs", "BatchReport": "tasks",
            "ImageResult": "tasks"}
__all__ = ["BatchReport", "ImageResult", "collect_images", "paint_many"]

if TYPE_CHECKING:
    from .inputs import collect_images
    from .tasks import BatchReport, ImageResult, paint_many


def __getattr__(name: str):
    if name not in _EXPORTS:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(import_module(f".{_EXPORTS[name]}", __name__), name)
