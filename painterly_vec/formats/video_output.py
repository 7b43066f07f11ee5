"""Writing RGB frames to a video file through FFmpeg's libraries (PyAV), its sound beside them.

A frame is converted to the codec's pixel format with the BT.709 matrix and tagged so, as
browsers and editors read HD video; its time is given in the output's time base (the
input's, so that a variable-frame-rate clip keeps its timing). The container is written with
FFmpeg's bit-exact flag: the same frames give the same bytes on every run.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path
from typing import TYPE_CHECKING, Any

import av
import numpy as np
from av.video.reformatter import Interpolation

from ..base.files import write_failure
from ..errors import VideoError
from .codecs import ENCODER_THREADS, Codec, Container, Encoding, container_for

if TYPE_CHECKING:
    from .sound import Soundtrack

# SVT-AV1 prints its banner unless told to keep to errors; FFmpeg's own log is off too.
os.environ.setdefault("SVT_LOG", "1")
av.logging.set_level(None)

# The lossless chunks a video job keeps its segments in: HuffYUV on RGB gives every pixel
# back and encodes and decodes 1080p at about 75 and 50 frames a second here (FFV1 at 17).
CHUNK_CONTAINER = Container("nut", ("huffyuv",), None, "pcm_s16le")
CHUNK_CODEC = Codec("huffyuv", "huffyuv", "rgb24")

_BT709 = 1  # FFmpeg's code for BT.709 primaries, transfer and matrix
# Chroma at half resolution, each sample the mean of its four (and rounded exactly): 0.1 grey
# levels closer to the painted frames than FFmpeg's default bilinear filter.
_CHROMA_FILTER = Interpolation.AREA | Interpolation.ACCURATE_RND
_LIMITED_RANGE = 1


class VideoOutput:
    """A video file that RGB frames are appended to, of one size, with the given ``rate``
    (frames a second) and ``time_base`` (the unit of each frame's time; default 1 / rate).

    ``sound``, when given, is muxed beside the frames as their times pass it; ``frames``,
    when known, is how many frames will be written (a codec may encode a short video so).
    """

    def __init__(self, path: Path, rate: Fraction | float, size: tuple[int, int], *,
                 encoding: Encoding | None = None, time_base: Fraction | None = None,
                 sound: Soundtrack | None = None, chunk: bool = False,
                 frames: int | None = None) -> None:
        self.path = Path(path)
        self.size = size
        self.rate = Fraction(rate).limit_denominator(1001 * 1000)
        self.time_base = time_base or 1 / self.rate
        self.written = 0
        self.sound = sound
        if chunk:
            container, codec, options = CHUNK_CONTAINER, CHUNK_CODEC, {}
        else:
            encoding = encoding or Encoding()
            container, codec = container_for(self.path), encoding.codec_for(self.path)
            options = encoding.options(self.path, frames)
        codec.check_size(*size)  # before FFmpeg's encoder, which may abort the process
        self.codec = codec
        self._output: Any = None  # PyAV's container, None once closed
        try:
            self._output = av.open(str(self.path), "w", format=container.format,
                                   options={**container.options, "fflags": "+bitexact"})
            self._stream = self._video_stream(codec, options)
            if sound is not None:
                sound.attach(self._output, container)
        except (av.FFmpegError, OSError, ValueError) as error:
            self.close()
            raise self._failure(error) from None

    def _video_stream(self, codec: Codec, options: dict[str, str]) -> Any:
        stream: Any = self._output.add_stream(codec.encoder, rate=self.rate, options=options)
        stream.width, stream.height = self._coded_size(codec)
        stream.pix_fmt = codec.pixel_format
        stream.thread_count = ENCODER_THREADS
        stream.codec_context.flags |= av.codec.context.Flags.bitexact
        stream.codec_context.time_base = self.time_base
        if codec.pixel_format.startswith("yuv") and not _is_jpeg(codec):
            context = stream.codec_context
            context.color_primaries = context.color_trc = context.colorspace = _BT709
            context.color_range = _LIMITED_RANGE
        return stream

    def _coded_size(self, codec: Codec) -> tuple[int, int]:
        """The frames' size as encoded: chroma at half resolution needs even sides, so an odd
        side gets its edge pixels once more."""
        width, height = self.size
        if codec.pixel_format.startswith("yuv"):
            return width + width % 2, height + height % 2
        return width, height

    def write(self, rgb: np.ndarray, time: int | None = None) -> None:
        """Append a frame (H x W x 3 uint8 RGB) at ``time`` in the time base (default: the
        frame's number at the rate)."""
        if (rgb.shape[1], rgb.shape[0]) != self.size:
            raise VideoError(f"frame of {rgb.shape[1]} x {rgb.shape[0]} pixels does not fit "
                             f"the {self.size[0]} x {self.size[1]} video")
        width, height = self._coded_size(self.codec)
        if (width, height) != self.size:
            rgb = np.pad(rgb, ((0, height - rgb.shape[0]), (0, width - rgb.shape[1]), (0, 0)),
                         mode="edge")
        frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(rgb), format="rgb24")
        if self.codec.pixel_format != "rgb24":
            jpeg = _is_jpeg(self.codec)  # JPEG's own matrix and range: BT.601, full
            frame = frame.reformat(format=self.codec.pixel_format,
                                   dst_colorspace="ITU601" if jpeg else "ITU709",
                                   dst_color_range="JPEG" if jpeg else "MPEG",
                                   interpolation=_CHROMA_FILTER)
        if time is None:
            time = self.written * round(1 / (self.rate * self.time_base))
        frame.pts, frame.time_base = time, self.time_base
        self._encode(frame, time)
        self.written += 1

    def _encode(self, frame: av.VideoFrame | None, time: int = 0) -> None:
        """Encode a frame (None: flush the encoder) and mux what comes out, with the sound up
        to the frame's ``time``."""
        try:
            self._output.mux(self._stream.encode(frame))
            if self.sound is not None and frame is not None:
                self.sound.mux_until(float(time * self.time_base), self._output)
        except (av.FFmpegError, OSError) as error:
            raise self._failure(error) from None

    def _failure(self, error: Exception) -> VideoError:
        """The error of a file that could not be written (a full disk, say) or of frames the
        encoder refused."""
        cause = write_failure(self.path.parent)
        if cause is not None:
            return VideoError(f"cannot write {str(self.path)!r}: {cause}")
        reason = getattr(error, "strerror", None) or str(error)
        return VideoError(f"cannot encode {str(self.path)!r} ({self.codec.name} at "
                          f"{self.size[0]} x {self.size[1]}): {reason[:1].lower()}{reason[1:]}")

    def close(self) -> None:
        """Release the file, whole or not (again: nothing)."""
        output, self._output = self._output, None
        if self.sound is not None:
            self.sound.close()
        if output is not None:
            with contextlib.suppress(av.FFmpegError, OSError):  # a file given up
                output.close()

    def finish(self) -> None:
        """Flush the encoders, close the file and check that it decodes to every frame
        written: nothing short is taken for whole."""
        try:
            self._encode(None)
            if self.sound is not None:
                self.sound.finish(self._output)
            output, self._output = self._output, None
            output.close()
        except (av.FFmpegError, OSError) as error:
            self.close()
            raise self._failure(error) from None
        count = decodable_frames(self.path)
        if count != self.written:
            cause = write_failure(self.path.parent)
            raise VideoError(f"cannot write {str(self.path)!r}: {cause or 'it holds '}"
                             f"{'' if cause else f'{count} of its {self.written} frames'}")

    def __enter__(self) -> VideoOutput:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _is_jpeg(codec: Codec) -> bool:
    return codec.pixel_format.startswith("yuvj")


def decodable_frames(path: Path) -> int:
    """The frames of a video that decode, counted by decoding them: a file cut short keeps
    the frame count its header promised."""
    count = 0
    try:
        with av.open(str(path)) as container:
            stream = container.streams.video[0]
            stream.thread_type = "AUTO"
            for packet in container.demux(stream):
                try:
                    count += len(packet.decode())
                except av.FFmpegError:
                    break
    except (av.FFmpegError, OSError, IndexError):
        pass
    return count


def read_frames(path: Path) -> av.container.InputContainer:
    """A lossless chunk opened to decode its frames (see :func:`chunk_frames`); a
    :class:`VideoError` for a file that is not a video."""
    try:
        return av.open(str(path))
    except (av.FFmpegError, OSError) as error:
        raise VideoError(f"cannot read {str(path)!r}: {error}") from None


def chunk_frames(container: av.container.InputContainer) -> Iterator[np.ndarray]:
    """The RGB frames of a chunk opened by :func:`read_frames`, one at a time, up to the
    first that does not decode (a damaged chunk ends there: its caller counts the frames)."""
    with contextlib.suppress(av.FFmpegError):
        for frame in container.decode(video=0):
            yield frame.to_ndarray(format="rgb24")
