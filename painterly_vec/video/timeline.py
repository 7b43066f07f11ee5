"""When each painted frame of a job shows, and the span of the input's sound it covers."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Timeline:
    """The painted frames' times: ``times[i]`` is frame i's time in ``time_base`` units from
    the first painted frame (the input's own timestamps, so a variable frame rate is kept);
    ``start`` the first painted frame's time in the input's timeline, in seconds."""

    rate: Fraction
    time_base: Fraction
    times: tuple[int, ...]
    start: float

    @classmethod
    def of(cls, rate: Fraction, time_base: Fraction, origin: float,
           times: Sequence[int]) -> Timeline:
        """The timeline of frames at input ``times`` (in ``time_base`` from ``origin``, the
        seconds the input's timeline starts at). A frame timed no later than the one before
        it (an input's repeated or backward timestamp) shows one tick after that one: every
        muxer but Matroska's refuses such times, and only once the painting is done."""
        first = times[0] if times else 0
        ticks = np.arange(len(times), dtype=np.int64)
        rising = np.maximum.accumulate(np.asarray(times, np.int64) - first - ticks) + ticks
        return cls(rate, time_base, tuple(int(t) for t in rising),
                   origin + float(first * time_base))

    @property
    def end(self) -> float:
        """The input time the last painted frame ends at: its start plus one frame."""
        last = self.times[-1] if self.times else 0
        return self.start + float(last * self.time_base + 1 / self.rate)

    def as_dict(self) -> dict[str, Any]:
        return {"rate": str(self.rate), "time_base": str(self.time_base),
                "times": list(self.times), "start": self.start}

    @classmethod
    def from_dict(cls, plan: dict[str, Any]) -> Timeline:
        """The timeline :meth:`as_dict` wrote; a ValueError naming what is out of range (a
        rate of 0, times that go back) in one that was not."""
        timeline = cls(Fraction(plan["rate"]), Fraction(plan["time_base"]),
                       tuple(int(t) for t in plan["times"]), float(plan["start"]))
        if timeline.rate <= 0 or timeline.time_base <= 0:
            raise ValueError(f"its rate is {timeline.rate} and its time base "
                             f"{timeline.time_base}; both must be above 0")
        # FFmpeg holds each as a fraction of 32-bit integers (a plan says so of its input's).
        if max(abs(part) for value in (timeline.rate, timeline.time_base)
               for part in value.as_integer_ratio()) >= 1 << 31:
            raise ValueError(f"its rate {str(timeline.rate)[:20]} or time base "
                             f"{str(timeline.time_base)[:20]} is beyond FFmpeg's fractions")
        times = np.asarray(timeline.times, np.int64)
        if (len(times) and times[0] != 0) or np.any(np.diff(times) < 0) or not math.isfinite(
                timeline.start):
            raise ValueError("its frames' times are not in order from 0")
        return timeline
