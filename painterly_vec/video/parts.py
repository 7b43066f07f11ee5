"""The files of a video job: each segment's lossless chunk and fade paintings in the job's
parts folder, and each finished frame's SVG and PNG."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..base.files import os_reason, write_bytes_atomic, write_text_atomic
from ..errors import Setting, VideoError
from ..formats.images import encode_png
from .segments import Segment


def chunk_path(parts: Path, segment: Segment) -> Path:
    """A segment's frames, lossless (see :data:`.output.CHUNK_CODEC`)."""
    return parts / f"segment_{segment.index:05d}.nut"


_KEPT = "; the finished segments are kept: free space, then "


def kept_for_resume(error: VideoError) -> VideoError:
    """``error`` (a segment or the video not written whole) telling that the finished
    segments are kept for a resume once the cause, a full disk say, is put right."""
    return VideoError(*error.parts, _KEPT, Setting("resume"))


def nothing_kept(error: BaseException) -> BaseException:
    """``error`` of a run that finished no segment (its parts folder is taken away with it)
    telling so, in place of :func:`kept_for_resume`'s word; any other error as it is."""
    parts = error.parts if isinstance(error, VideoError) else ()
    if len(parts) < 2 or parts[-1] != Setting("resume") or not str(parts[-2]).endswith(_KEPT):
        return error
    return VideoError(*parts[:-2], str(parts[-2])[: -len(_KEPT)], "; no segment was finished")


def unwritten(error: OSError) -> VideoError:
    """A frame, fade painting or plan a job could not write, as :func:`kept_for_resume`."""
    where = f" {str(error.filename)!r}" if error.filename else ""
    return kept_for_resume(VideoError(f"cannot write{where}: {os_reason(error)}"))


def fade_path(parts: Path, segment: Segment, frame: int) -> Path:
    return parts / f"segment_{segment.index:05d}_frame_{frame:06d}.npz"


def frame_name(number: int, suffix: str) -> str:
    """``frame_000001.svg`` for the first frame painted."""
    return f"frame_{number:06d}{suffix}"


def write_frame(svg_dir: str | None, png_dir: str | None, frame: int, svg: str,
                image: np.ndarray) -> None:
    """Frame ``frame`` (from 0)'s SVG and PNG, into the folders given."""
    if svg_dir is not None:
        write_text_atomic(Path(svg_dir) / frame_name(frame + 1, ".svg"), svg)
    if png_dir is not None:
        write_bytes_atomic(Path(png_dir) / frame_name(frame + 1, ".png"), encode_png(image))
