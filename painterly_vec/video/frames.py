"""Reading frames from videos or numbered images, each with its time."""

from __future__ import annotations

import glob
import os
import re
from collections.abc import Callable, Iterator
from fractions import Fraction
from pathlib import Path

# FFmpeg's own log lines ("moov atom not found") would add to our one-line errors.
os.environ.setdefault("OPENCV_FFMPEG_LOGLEVEL", "-8")

import cv2  # noqa: E402  (after the log level, which OpenCV reads as it loads FFmpeg)
import numpy as np

from ..base.input_files import check_regular_file
from ..base.limits import DEFAULT_MAX_PIXELS, check_input_pixels
from ..errors import VideoError
from ..formats.images import IMAGE_SUFFIXES, image_header_size

# An unreadable frame is our one-line warning; OpenCV's own would add lines.
cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_SILENT)

FOLDER_FPS = 25
# Failed reads in a row after which a video file is taken to have ended.
MAX_FAILED_READS = 25

SkipCallback = Callable[[int, str], None]


def _number_key(path: str) -> tuple:
    """Sort key that orders frame_2 before frame_10."""
    return tuple(int(part) if part.isdigit() else part
                 for part in re.split(r"(\d+)", Path(path).name))


class FrameSource:
    """The frames of a video file, a folder of numbered images or a glob of them, as RGB uint8.

    ``skipped`` counts frames that could not be decoded and were left out. A frame of more than
    ``max_pixels`` pixels is refused from the video's properties or the image file's header,
    before it is decoded. ``evenly_timed`` tells, once a video file has been read from its
    first frame, whether every frame read decoded and sat at time (number / fps): then a seek
    by frame number lands exactly on the frame of that number.

    Times: ``rate`` is the frames a second (exact, as the container states it),
    ``time_base`` the unit of the frames' timestamps and ``start_time`` the seconds the
    video's timeline starts at (its sound's times count from the same origin);
    ``last_time`` is the time of the frame last given, in ``time_base`` from ``start_time``.
    A folder's frames are :data:`FOLDER_FPS` a second.
    """

    def __init__(self, location: str | Path, max_pixels: int = DEFAULT_MAX_PIXELS) -> None:
        text = str(location)
        path = Path(text)
        self.max_pixels = max_pixels
        self.skipped = 0
        self.last_item = -1
        self.evenly_timed = False
        self._images: list[str] | None = None
        self.fps: float = FOLDER_FPS
        self.rate = Fraction(FOLDER_FPS)
        self.time_base = 1 / self.rate
        self.start_time = 0.0
        self.last_time = -1
        self.frame_count: int | None = None
        if path.is_dir():
            self._images = sorted((str(p) for p in path.iterdir()
                                   if p.suffix.lower() in IMAGE_SUFFIXES), key=_number_key)
            if not self._images:
                raise VideoError(f"folder {text!r} holds no images")
        elif any(c in text for c in "*?[") and not path.exists():
            self._images = sorted(glob.glob(text), key=_number_key)
            if not self._images:
                raise VideoError(f"no files match {text!r}")
        else:
            # OpenCV would wait on a FIFO and read a device without end.
            check_regular_file(path)
            capture = cv2.VideoCapture(text)
            try:
                if not capture.isOpened():
                    raise VideoError(f"input {text!r} is not a video OpenCV can read")
                fps = capture.get(cv2.CAP_PROP_FPS)
                count = int(capture.get(cv2.CAP_PROP_FRAME_COUNT))
                check_input_pixels(int(capture.get(cv2.CAP_PROP_FRAME_WIDTH)),
                                   int(capture.get(cv2.CAP_PROP_FRAME_HEIGHT)),
                                   f"the frames of {text!r}", max_pixels)
            finally:
                capture.release()
            self.fps = fps if np.isfinite(fps) and 0 < fps < 1000 else FOLDER_FPS
            self.frame_count = count if count > 0 else None
            self.rate, self.time_base, self.start_time = _timing(text, self.fps)
        if self._images is not None:
            self.frame_count = len(self._images)
        self.location = text

    @property
    def folders(self) -> list[Path]:
        """The folders the input's frame images are in; none for a video file."""
        return sorted({Path(name).parent for name in self._images or []})

    @property
    def images(self) -> list[str]:
        """The image files of a folder or glob, in frame order (none for a video file)."""
        return list(self._images or [])

    def frames(self, start: int = 0, on_skip: SkipCallback | None = None, *,
               skip_items: int = 0, seek: bool = False) -> Iterator[np.ndarray]:
        """RGB uint8 frames from number ``start`` (counting readable ones from 0), all one size.

        Frames that cannot be decoded are skipped; ``on_skip(position, reason)`` hears of each.
        ``skip_items`` first passes over that many files (or video frames) without decoding
        them, as a segment of a job does to reach its first frame: a video's are grabbed one by
        one, or with ``seek`` (for a video found ``evenly_timed``) sought past. ``last_item``
        is then the file (or video frame) number of the frame last given.
        """
        if self._images is not None:
            reader = self._read_images(skip_items)
        else:
            reader = self._read_video(skip_items, seek)
        size = None
        position = 0
        for index, item in reader:
            if isinstance(item, str):
                self.skipped += 1
                if on_skip is not None:
                    on_skip(position, item)
                continue
            if size is None:
                size = item.shape
            elif item.shape != size:
                frame = (repr(self._images[index]) if self._images is not None
                         else f"frame {index + 1}")
                raise VideoError(f"{frame} is {item.shape[1]} x {item.shape[0]} pixels but the "
                                 f"first frame read is {size[1]} x {size[0]}; frames must keep "
                                 "one size")
            if position >= start:
                self.last_item = index
                yield item
            position += 1
        if size is None:
            raise VideoError(f"input {self.location!r} has no readable frames")

    def _read_images(self, skip: int) -> Iterator[tuple[int, np.ndarray | str]]:
        images = self._images or []
        for index in range(skip, len(images)):
            name = images[index]
            size = image_header_size(Path(name))
            if size is not None:
                check_input_pixels(*size, f"frame {name!r}", self.max_pixels)
            image = cv2.imread(name, cv2.IMREAD_COLOR)
            if image is None:
                yield index, f"{name!r} is not a readable image"
            else:
                self.last_time = index
                yield index, cv2.cvtColor(image, cv2.COLOR_BGR2RGB)

    def _read_video(self, skip: int, seek: bool) -> Iterator[tuple[int, np.ndarray | str]]:
        capture, sought = self._open_at(skip, seek)
        failed = 0
        self.evenly_timed = not skip
        try:
            index = skip - 1
            while failed < MAX_FAILED_READS:
                ok, image = capture.read()
                index += 1
                if not ok or image is None:
                    failed += 1
                    continue
                timed = not failed and self._at_time_of(capture, index)
                if sought and not timed:  # the seek landed elsewhere: grab the way there
                    capture.release()
                    capture, sought = self._open_at(skip, seek=False)
                    index, failed = skip - 1, 0
                    continue
                sought = False
                self.evenly_timed &= timed
                # Failures count as skipped frames only when a good frame follows them.
                for back in range(failed, 0, -1):
                    yield index - back, "a frame could not be decoded"
                failed = 0
                self.last_time = round(capture.get(cv2.CAP_PROP_POS_MSEC) / 1000
                                       / self.time_base)
                yield index, cv2.cvtColor(image, cv2.COLOR_BGR2RGB)
        finally:
            capture.release()

    def _open_at(self, item: int, seek: bool) -> tuple[cv2.VideoCapture, bool]:
        """The video, opened so that its next frame is frame ``item``, and whether a seek took
        it there.

        A seek is kept only where OpenCV, which decodes up to the frame before the one sought,
        then shows that frame's time (and the reader checks the next frame's time too): a frame
        past the end, or a seek that lands elsewhere, is reached by grabbing every frame before
        it instead (a grab skips the colour conversion of a read, not the decoding: 0.6 ms a
        frame of 1280 x 720 MPEG-4, 19 ms of FFV1).
        """
        capture = cv2.VideoCapture(self.location)
        if seek and item > 0:
            if capture.set(cv2.CAP_PROP_POS_FRAMES, item) and self._at_time_of(capture, item - 1):
                return capture, True
            capture.release()
            capture = cv2.VideoCapture(self.location)
        for _ in range(item):
            capture.grab()
        return capture, False

    def _at_time_of(self, capture: cv2.VideoCapture, index: int) -> bool:
        """Is the frame last decoded at video frame ``index``'s time, to a quarter frame?"""
        time = capture.get(cv2.CAP_PROP_POS_MSEC)
        return abs(time - 1000.0 * index / self.fps) < 250.0 / self.fps


def _timing(location: str, fps: float) -> tuple[Fraction, Fraction, float]:
    """A video file's frame rate, its frames' time base and the seconds its timeline starts
    at, as FFmpeg reads them from the container (OpenCV's float rate if it cannot)."""
    import av

    try:
        with av.open(location) as container:
            stream = container.streams.video[0]
            rate = stream.average_rate or stream.guessed_rate
            start = stream.start_time or 0
            if rate and stream.time_base:
                return Fraction(rate), Fraction(stream.time_base), float(start * stream.time_base)
    except (av.FFmpegError, OSError, IndexError):
        pass
    rate = Fraction(fps).limit_denominator(1001)
    return rate, Fraction(1, 1000), 0.0
