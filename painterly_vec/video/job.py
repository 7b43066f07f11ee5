"""A whole video job: frames in, painted frames out to a video, SVGs and PNGs, resumable.

Every frame is written as soon as it is finished: the video frame, then its SVG and PNG, then
the painter's state (``state.npz`` in the SVG folder, replaced atomically). Closing the job, also
on Ctrl-C, leaves a playable video of the finished frames. ``resume`` reads the state back and
goes on from the frame after the last finished one.
"""

from __future__ import annotations

import io
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np

from ..files import write_bytes_atomic
from ..model import Layer
from ..style import Style
from .frames import FrameSource, VideoError, VideoOutput
from .painter import PaintedFrame, VideoPainter, VideoState

STATE_NAME = "state.npz"
FrameCallback = Callable[[int, PaintedFrame], None]


@dataclass(frozen=True)
class VideoSettings:
    """What a job paints with; a resumed job must use the same."""

    style: Style
    seed: int = 0
    coherence: str = "flow"
    keyframe_every: int | None = None
    start: int = 0

    def fingerprint(self) -> str:
        return (f"seed={self.seed}\ncoherence={self.coherence}\nkeyframe_every="
                f"{self.keyframe_every}\nstart={self.start}\n{self.style.to_toml()}")


def frame_name(number: int, suffix: str) -> str:
    """``frame_000001.svg`` for the first frame painted."""
    return f"frame_{number:06d}{suffix}"


def save_state(path: Path, state: VideoState, settings: VideoSettings) -> None:
    """Write the painter's state with the settings it was painted with."""
    arrays: dict[str, np.ndarray] = {
        "fingerprint": np.array(settings.fingerprint()), "frame": np.array(state.frame),
        "since_fresh": np.array(state.since_fresh),
        "changes": np.array(state.changes, dtype=np.float64),
        "previous": state.previous if state.previous is not None else np.zeros((0, 0, 3)),
    }
    for i, (layer, born) in enumerate(zip(state.layers, state.births, strict=True)):
        arrays |= {f"points_{i}": layer.points, f"offsets_{i}": layer.offsets,
                   f"colors_{i}": layer.colors, f"ids_{i}": layer.ids, f"births_{i}": born}
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    write_bytes_atomic(path, buffer.getvalue())


def load_state(path: Path, settings: VideoSettings) -> VideoState:
    """The state saved at ``path``; a VideoError if it is missing or was painted otherwise."""
    if not path.is_file():
        raise VideoError(f"nothing to resume: {str(path)!r} does not exist")
    try:
        with np.load(path, allow_pickle=False) as data:
            if str(data["fingerprint"]) != settings.fingerprint():
                raise VideoError(f"{str(path)!r} was painted with other settings (style, seed, "
                                 "coherence, --keyframe-every or --start); resume with those")
            style = settings.style
            layers, births = [], []
            for i, radius in enumerate(style.radii):
                layers.append(Layer(radius=radius, opacity=style.opacity,
                                    points=data[f"points_{i}"], offsets=data[f"offsets_{i}"],
                                    colors=data[f"colors_{i}"], ids=data[f"ids_{i}"]))
                births.append(data[f"births_{i}"])
            previous = data["previous"]
            return VideoState(frame=int(data["frame"]), layers=tuple(layers),
                              births=tuple(births),
                              previous=previous if previous.size else None,
                              changes=tuple(data["changes"].tolist()),
                              since_fresh=int(data["since_fresh"]))
    except (OSError, KeyError, ValueError) as error:
        raise VideoError(f"cannot read the saved state {str(path)!r}: {error}") from None


class VideoJob:
    """Paints ``source`` into ``output`` (and optional SVG and PNG folders)."""

    def __init__(self, source: FrameSource, output: Path, settings: VideoSettings, *,
                 svg_dir: Path | None = None, png_dir: Path | None = None,
                 frames: int | None = None, resume: bool = False) -> None:
        if resume and svg_dir is None:
            raise VideoError("--resume needs the --svg-dir of the run it continues")
        self.source, self.output, self.settings = source, output, settings
        self.svg_dir, self.png_dir, self.limit, self.resume = svg_dir, png_dir, frames, resume
        self.done = 0  # frames finished, counting those of a resumed run
        self.cuts = 0
        self.strokes = 0  # strokes over the frames painted by this run

    def run(self, on_frame: FrameCallback | None = None,
            on_skip: Callable[[int, str], None] | None = None) -> None:
        """Paint every frame, calling ``on_frame(number, frame)`` after each is written."""
        settings = self.settings
        state = None
        if self.resume:
            state = load_state(self.svg_dir / STATE_NAME, settings)
            self.done = state.frame
        painter = VideoPainter(settings.style, seed=settings.seed,
                               coherence=settings.coherence,
                               keyframe_every=settings.keyframe_every, state=state)
        remaining = None if self.limit is None else self.limit - self.done
        if remaining is not None and remaining <= 0:
            return
        frames = self.source.frames(settings.start + self.done, on_skip)
        first = next(frames, None)
        if first is None:
            raise VideoError(f"input {self.source.location!r} has no frames after frame "
                             f"{settings.start + self.done}")
        size = (first.shape[1], first.shape[0])
        target = self.output.with_name(f".{self.output.stem}.resumed{self.output.suffix}") \
            if self.resume else self.output
        video = VideoOutput(target, self.source.fps, size)
        copied = False
        try:
            if self.resume:
                self._copy_finished(video)
            copied = True
            for frame in _chain(first, frames):
                result = painter.step(frame)
                self.done += 1
                self._write(video, result, painter.state)
                self.cuts += result.cut
                self.strokes += result.painting.stroke_count
                if on_frame is not None:
                    on_frame(self.done, result)
                if remaining is not None:
                    remaining -= 1
                    if remaining == 0:
                        break
        finally:
            video.close()
            if self.resume and copied:
                os.replace(target, self.output)
            elif self.resume:
                target.unlink(missing_ok=True)

    def _write(self, video: VideoOutput, result: PaintedFrame, state: VideoState) -> None:
        video.write(result.image)
        if self.svg_dir is not None:
            result.painting.to_svg(self.svg_dir / frame_name(self.done, ".svg"))
        if self.png_dir is not None:
            ok, data = cv2.imencode(".png", np.ascontiguousarray(result.image[..., ::-1]))
            if not ok:
                raise VideoError(f"cannot encode the PNG of frame {self.done}")
            write_bytes_atomic(self.png_dir / frame_name(self.done, ".png"), data.tobytes())
        if self.svg_dir is not None:
            save_state(self.svg_dir / STATE_NAME, state, self.settings)

    def _copy_finished(self, video: VideoOutput) -> None:
        """The frames of the interrupted run, from its video, into the new one."""
        capture = cv2.VideoCapture(str(self.output))
        try:
            for number in range(1, self.done + 1):
                ok, image = capture.read()
                if not ok:
                    raise VideoError(f"cannot resume: {str(self.output)!r} holds only "
                                     f"{number - 1} of the {self.done} finished frames")
                video.write(image[..., ::-1])
        finally:
            capture.release()


def _chain(first, rest):
    yield first
    yield from rest

