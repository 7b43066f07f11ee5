"""Video clips made with PyAV for the tests: a pan over the astronaut in H.264 with a chirp
as AAC sound, at a constant or a variable frame rate; and their frames, times and sound."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import av
import cv2
import numpy as np
import skimage.data

SAMPLE_RATE = 48000


def chirp(seconds: float) -> np.ndarray:
    """A tone rising from 300 Hz, ``seconds`` long, float32 samples at :data:`SAMPLE_RATE`:
    no two stretches of it alike, so a correlation finds where a cut of it sits."""
    t = np.arange(round(seconds * SAMPLE_RATE)) / SAMPLE_RATE
    return (0.4 * np.sin(2 * np.pi * (300 * t + 400 * t * t))).astype(np.float32)


def make_clip(path: Path, frames: int = 30, size: tuple[int, int] = (96, 64), *,
              durations_ms: tuple[int, ...] = (40,), sound: bool = True,
              audio: tuple[str, int, str] = ("aac", SAMPLE_RATE, "stereo"),
              sound_seconds: float | None = None) -> Path:
    """A pan over the astronaut, ``frames`` long, each frame lasting the next of
    ``durations_ms`` in turn (one value: a constant rate), with the chirp as sound: stereo
    AAC unless ``audio`` (codec, rate, layout) says otherwise, as long as the picture unless
    ``sound_seconds`` does."""
    width, height = size
    photo = cv2.resize(skimage.data.astronaut(), (width + frames, height + 8),
                       interpolation=cv2.INTER_AREA)
    with av.open(str(path), "w") as container:
        video = container.add_stream("libx264", rate=round(1000 / np.mean(durations_ms)),
                                     options={"crf": "16"})
        video.width, video.height, video.pix_fmt = width, height, "yuv420p"
        video.codec_context.time_base = Fraction(1, 1000)
        codec, rate, layout = audio
        stream = container.add_stream(codec, rate=rate, layout=layout) if sound else None
        time = 0
        for n in range(frames):
            rgb = np.ascontiguousarray(photo[4 : 4 + height, n : n + width])
            frame = av.VideoFrame.from_ndarray(rgb, format="rgb24").reformat(format="yuv420p")
            frame.pts, frame.time_base = time, Fraction(1, 1000)
            container.mux(video.encode(frame))
            time += durations_ms[n % len(durations_ms)]
        container.mux(video.encode(None))
        if stream is not None:
            _add_sound(container, stream, chirp(sound_seconds or time / 1000))
    return path


def _add_sound(container, stream, samples: np.ndarray) -> None:
    """The samples (at :data:`SAMPLE_RATE`) on every channel, converted to the stream's own
    rate and format."""
    channels = len(stream.layout.channels)
    resampler = av.AudioResampler(format=stream.format.name, layout=stream.layout.name,
                                  rate=stream.rate, frame_size=stream.frame_size or 1024)
    for start in range(0, len(samples), 1024):
        block = samples[start : start + 1024]
        frame = av.AudioFrame.from_ndarray(np.stack([block] * channels), format="fltp",
                                           layout=stream.layout.name)
        frame.sample_rate, frame.pts = SAMPLE_RATE, start
        for ready in resampler.resample(frame):
            container.mux(stream.encode(ready))
    for ready in resampler.resample(None):
        container.mux(stream.encode(ready))
    container.mux(stream.encode(None))


def streams(path: Path) -> list[tuple[str, str]]:
    """Each stream's kind and codec: [("video", "h264"), ("audio", "aac")]."""
    with av.open(str(path)) as container:
        return [(s.type, s.codec_context.name) for s in container.streams]


def frame_times(path: Path) -> list[float]:
    """The times of a video's frames, in seconds from its first."""
    with av.open(str(path)) as container:
        times = [float(frame.time) for frame in container.decode(video=0)]
    return [t - times[0] for t in times]


def decoded_frames(path: Path) -> list[np.ndarray]:
    """A video's frames as RGB, converted with the matrix its stream is tagged with."""
    with av.open(str(path)) as container:
        return [frame.to_ndarray(format="rgb24") for frame in container.decode(video=0)]


def sound(path: Path) -> np.ndarray:
    """The first audio stream's samples, the channels averaged, from the file's time 0
    (leading silence where the stream starts later)."""
    with av.open(str(path)) as container:
        stream = container.streams.audio[0]
        resampler = av.AudioResampler(format="flt", layout="mono", rate=SAMPLE_RATE)
        blocks, first = [], None
        for frame in container.decode(stream):
            if first is None:
                first = float(frame.time or 0.0)
            blocks += [f.to_ndarray().reshape(-1) for f in resampler.resample(frame)]
        blocks += [f.to_ndarray().reshape(-1) for f in resampler.resample(None)]
    lead = np.zeros(max(0, round((first or 0.0) * SAMPLE_RATE)), np.float32)
    return np.concatenate([lead, *blocks])


def video_seconds(path: Path) -> float:
    """How long a video's picture lasts: its last frame's time plus that frame's length."""
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        frames = list(container.decode(stream))
    last = frames[-1]
    length = last.duration * last.time_base if last.duration else 1 / stream.average_rate
    return float(last.time - frames[0].time + length)
