"""The input's sound carried into the painted video, cut to the span of frames painted.

Each audio stream is copied packet by packet where the output's container takes its codec
(AAC into MP4: a cut falls on a packet, about 21 ms), else decoded and encoded again with the
container's codec (Opus into WebM), cut to the sample. Its packets are muxed as the video's
frames pass their time, so the file is interleaved as players expect. Sound that cannot be
decoded is left out with a note; the video is kept.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import av
import numpy as np

from .codecs import ENCODER_THREADS, Container

# The sample rates an encoder takes, where it does not take the input's.
ENCODER_RATES = {"libopus": 48000}
# Channel layouts an encoder takes; other layouts are mixed down to stereo.
PLAIN_LAYOUTS = ("mono", "stereo")
# The rate sound is encoded at where the encoder refuses the input's (AAC at 192 kHz, say).
FALLBACK_RATE = 48000
# A packet that ends this long before the span is passed over undecoded (a decoder needs
# only the packet before the first it gives out).
LEAD_SECONDS = 0.1


@dataclass
class _Track:
    """One audio stream of the input and what it becomes in the output."""

    source: Any  # PyAV's input stream
    output: Any = None  # and its output stream
    copy: bool = True
    resampler: av.AudioResampler | None = None
    written: int = 0  # samples encoded so far (when transcoding)
    offset: int = 0  # the span's start in the source's time base (when copying)


class Soundtrack:
    """The audio streams of the video at ``location`` between input times ``start`` and
    ``end`` (seconds, as the input's timestamps count them), to be muxed into an output.
    ``notes`` gathers what a person should hear of (sound left out, and why)."""

    def __init__(self, location: str, start: float, end: float,
                 notes: list[str] | None = None) -> None:
        self.start, self.end = start, end
        self.notes = [] if notes is None else notes
        self._tracks: list[_Track] = []
        self._packets: Iterator[Any] | None = None
        self._next: Any = None  # the packet read and not yet muxed
        self._input: Any = None
        try:
            self._input = av.open(location)
        except (av.FFmpegError, OSError):
            return  # not a file FFmpeg reads: no sound
        for stream in self._input.streams.audio:
            if stream.codec_context is None or stream.time_base is None:
                self.notes.append(f"audio stream {stream.index} cannot be decoded; it is "
                                  "left out")
                continue
            self._tracks.append(_Track(stream))

    def attach(self, output: av.container.OutputContainer, container: Container) -> None:
        """Add an output stream for each audio stream (before any packet is muxed)."""
        for track in self._tracks:
            name = track.source.codec_context.name
            if container.audio_copied is None or name in container.audio_copied:
                track.output = output.add_stream_from_template(track.source)
                track.offset = round(self.start / track.source.time_base)
            elif not self._add_encoder(track, output, container.audio_encoder):
                self.notes.append(f"audio stream {track.source.index} ({name}) cannot be "
                                  f"encoded as {container.audio_encoder}; it is left out")
        self._tracks = [t for t in self._tracks if t.output is not None]
        if self._tracks:
            self._packets = self._input.demux(*(t.source for t in self._tracks))

    def _add_encoder(self, track: _Track, output: av.container.OutputContainer,
                     encoder: str) -> bool:
        """Add a stream that encodes the track with ``encoder``; False if it cannot."""
        source = track.source.codec_context
        layout = source.layout.name if source.layout.name in PLAIN_LAYOUTS else "stereo"
        rates = (ENCODER_RATES.get(encoder, source.sample_rate), FALLBACK_RATE)
        rate = next((r for r in rates if _opens(encoder, r, layout)), None)
        if rate is None:
            return False
        stream: Any = output.add_stream(encoder, rate=rate, layout=layout)
        stream.codec_context.thread_count = ENCODER_THREADS
        stream.time_base = stream.codec_context.time_base = Fraction(1, rate)
        stream.codec_context.open()
        track.output, track.copy = stream, False
        track.resampler = av.AudioResampler(format=stream.codec_context.format.name,
                                            layout=layout, rate=rate,
                                            frame_size=stream.codec_context.frame_size or None)
        return True

    def mux_until(self, seconds: float, output: av.container.OutputContainer) -> None:
        """Mux the sound up to ``seconds`` of the output's time."""
        self._carry(self.start + seconds, output)

    def finish(self, output: av.container.OutputContainer) -> None:
        """Mux the rest of the span and flush the encoders; close the input."""
        self._carry(self.end, output)
        for track in self._tracks:
            if not track.copy and track.output is not None:
                self._encode(track, None, output)
        self.close()

    def close(self) -> None:
        if self._input is not None:
            self._input.close()
            self._input = None

    def _carry(self, until: float, output: av.container.OutputContainer) -> None:
        while self._packets is not None:
            if self._next is None:
                self._next = next(self._packets, None)
                if self._next is None:
                    self._packets = None
                    return
            packet = self._next
            if packet.pts is not None and packet.pts * packet.time_base >= until:
                return
            self._next = None
            track = next(t for t in self._tracks if t.source is packet.stream)
            if track.output is not None and packet.pts is not None:
                self._packet(track, packet, output)

    def _packet(self, track: _Track, packet: Any,
                output: av.container.OutputContainer) -> None:
        if track.copy:
            start = packet.pts * packet.time_base
            if start < self.start - 1e-3 or start >= self.end:
                return
            dts_shift = packet.dts - packet.pts if packet.dts is not None else 0
            packet.pts -= track.offset
            packet.dts = packet.pts + dts_shift
            packet.stream = track.output
            output.mux(packet)
            return
        if packet.duration and (packet.pts + packet.duration) * packet.time_base \
                < self.start - LEAD_SECONDS:
            return
        try:
            frames = packet.decode()
        except av.FFmpegError:
            self.notes.append(f"a packet of audio stream {track.source.index} could not be "
                              "decoded; its sound is left out")
            return
        for frame in frames:
            kept = self._trimmed(frame)
            if kept is not None:
                self._encode(track, kept, output)

    def _trimmed(self, frame: Any) -> av.AudioFrame | None:
        """The part of a decoded frame inside the span (None if none is)."""
        if frame.pts is None:
            return frame
        begin = float(frame.pts * frame.time_base)
        rate = frame.sample_rate
        first = max(0, round((self.start - begin) * rate))
        last = min(frame.samples, round((self.end - begin) * rate))
        if first >= last:
            return None
        if (first, last) == (0, frame.samples):
            return frame
        samples = frame.to_ndarray()
        planar = frame.format.is_planar
        cut = samples[:, first:last] if planar else samples[:, first * len(frame.layout.channels)
                                                             : last * len(frame.layout.channels)]
        trimmed = av.AudioFrame.from_ndarray(np.ascontiguousarray(cut), format=frame.format.name,
                                             layout=frame.layout.name)
        trimmed.sample_rate = rate
        return trimmed

    def _encode(self, track: _Track, frame: Any,
                output: av.container.OutputContainer) -> None:
        assert track.resampler is not None and track.output is not None
        if frame is not None:
            frame.pts = None
        for ready in track.resampler.resample(frame):
            ready.pts = track.written
            ready.time_base = track.output.codec_context.time_base
            track.written += ready.samples
            output.mux(track.output.encode(ready))
        if frame is None:
            output.mux(track.output.encode(None))


def _opens(encoder: str, rate: int, layout: str) -> bool:
    """Whether ``encoder`` takes sound at ``rate`` in ``layout``, tried on a codec of its own."""
    try:
        context: Any = av.CodecContext.create(encoder, "w")
        context.sample_rate, context.layout = rate, layout
        context.format = context.codec.audio_formats[0]
        context.time_base = Fraction(1, rate)
        context.open()
    except (av.FFmpegError, ValueError):
        return False
    return True
