"""The studio's state: photos and paintings held for a while, and paintings made in threads.

A painting runs in a worker thread and reports each layer through ``paint``'s ``on_layer``;
its cancel flag is checked there, so a cancelled painting stops after the layer it is on.
A session (one page) has one painting at a time: a new one cancels the old. At most
:data:`PAINTERS` paint at once; the photos and paintings held are the last few only.
"""

from __future__ import annotations

import contextlib
import ctypes
import secrets
import threading
import time
import traceback
from collections import OrderedDict, deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..algorithm.settings import PaintSettings
from ..base.text import slug
from ..errors import OptionError, PainterlyError, Setting, shown
from ..export.option_table import LABELS, Option, studio_options
from ..export.pipeline import Photo, paint_photo
from ..strokes.model import Layer, Painting
from ..strokes.svg import canvas_markup, document_head, layer_group
from ..style import Style

PAINTERS = 2  # paintings made at once (each uses a core)
KEPT = 6  # photos, and paintings, held at once: the oldest is let go first


def error_message(error: BaseException) -> str:
    """An error's message as the page shows it: a library error's settings by their labels."""
    return error.text(LABELS) if isinstance(error, PainterlyError) else str(error)


def typed_value(option: Option, value: Any) -> Any:
    """A field's value as the page sent it (text, or a number from an older page), read as the
    command line reads the option; its default when the page sent none."""
    if value is None or value == "":
        return option.default
    try:
        return option.value(str(value).strip())
    except OptionError as error:
        raise OptionError(Setting(option.name), ": ", *error.parts) from None


def release_freed_memory() -> None:
    """Hand the memory a painting freed back to the system: glibc keeps what a thread freed
    in that thread's arena, so a server that painted in many threads would hold the peak of
    each for good. Nothing where the C library is not glibc."""
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL("libc.so.6").malloc_trim(0)


class Cancelled(Exception):
    """Raised in ``on_layer`` to stop a painting that nobody waits for any more."""


@dataclass(frozen=True)
class Settings:
    """What a painting is made of: a photo, a style, a seed, a working size and an emphasis
    ("auto" or None: the page holds no map of its own)."""

    photo_id: str
    paint: PaintSettings = PaintSettings()

    @classmethod
    def from_json(cls, data: Any) -> Settings:
        """Settings as the page sends them; :class:`OptionError` names what is wrong."""
        if not isinstance(data, dict):
            raise OptionError("the settings must be a JSON object")
        values = data.get("style")
        if not isinstance(values, dict):
            raise OptionError("the settings hold no style")
        style = Style().with_overrides(values)
        typed = {option.name: typed_value(option, data.get(option.name))
                 for option in studio_options("paint")}
        emphasis = data.get("emphasis")
        if emphasis not in (None, "auto"):
            raise OptionError(f"emphasis = {shown(emphasis)} must be null or 'auto'")
        return cls(str(data.get("photo", "")), PaintSettings(style, **typed, emphasis=emphasis))


@dataclass(eq=False)
class Done:
    """A finished painting and what it was made of."""

    painting: Painting
    settings: Settings
    photo: Photo
    max_pixels: int  # the PNG's budget

    @property
    def stem(self) -> str:
        """The downloads' file name without its suffix: the photo's and the style's names."""
        photo = slug(self.photo.name.rsplit(".", 1)[0]) or "photo"
        return f"{photo}-{slug(self.settings.paint.style.name) or 'style'}"


class Held:
    """The last :data:`KEPT` values put in, by a random id (put in from worker threads, read
    from the server's)."""

    def __init__(self) -> None:
        self._values: OrderedDict[str, Any] = OrderedDict()
        self._lock = threading.Lock()

    def add(self, value: Any) -> str:
        key = secrets.token_hex(8)
        with self._lock:
            self._values[key] = value
            while len(self._values) > KEPT:
                self._values.popitem(last=False)
        return key

    def get(self, key: str) -> Any:
        with self._lock:
            return self._values.get(key)


@dataclass(eq=False)
class Job:
    """One painting: its id, settings and cancel flag."""

    id: str
    session: str
    settings: Settings
    photo: Photo
    cancel: threading.Event = field(default_factory=threading.Event)


class Studio:
    """Photos, paintings and the painting jobs of every page."""

    def __init__(self, max_pixels: int) -> None:
        self.max_pixels = max_pixels
        self.photos: Held = Held()
        self.paintings: Held = Held()
        self.pen_files: Held = Held()  # pens read from pen files the page sent
        self.running: dict[str, Job] = {}  # by session
        self.outcomes: deque[dict] = deque(maxlen=50)  # the last jobs' ends, for /api/status
        self.lock = threading.Lock()
        self.painters = threading.BoundedSemaphore(PAINTERS)

    def photo(self, photo_id: str) -> Photo:
        photo = self.photos.get(photo_id)
        if photo is None:
            raise OptionError("that photo is no longer held; open it again")
        return photo

    def start(self, session: str, settings: Settings) -> Job:
        """A new job for the session, which cancels the session's running one."""
        job = Job(secrets.token_hex(8), session, settings, self.photo(settings.photo_id))
        with self.lock:
            old = self.running.get(session)
            if old is not None:
                old.cancel.set()
            self.running[session] = job
        return job

    def cancel_all(self) -> None:
        with self.lock:
            for job in self.running.values():
                job.cancel.set()

    def run(self, job: Job, put: Callable[[dict], None]) -> None:
        """Paint, calling ``put`` with each event: start, a layer at a time (then, refining,
        refining and refined, with the refined layers), then done, cancelled or error. Runs in
        a worker thread."""
        started = time.perf_counter()
        arrived = [0]  # the layers the page was sent
        try:
            while not self.painters.acquire(timeout=0.1):
                if job.cancel.is_set():
                    raise Cancelled
            try:
                painting = self._paint(job, put, started, arrived)
            finally:
                self.painters.release()
                release_freed_memory()
            done = Done(painting, job.settings, job.photo, self.max_pixels)
            painting_id = self.paintings.add(done)
            self._end(job, "done", arrived[0])
            put({"type": "done", "job": job.id, "painting": painting_id,
                 "stem": done.stem,
                 "strokes": painting.stroke_count,
                 "seconds": round(time.perf_counter() - started, 3)})
        except Cancelled:
            self._end(job, "cancelled", arrived[0])
            put({"type": "cancelled", "job": job.id})
        except PainterlyError as error:
            self._end(job, "error", arrived[0])
            put({"type": "error", "job": job.id, "message": error_message(error)})
        except MemoryError:
            self._end(job, "error", arrived[0])
            put({"type": "error", "job": job.id,
                 "message": "out of memory; try a smaller working size"})
        except Exception as error:  # a fault of ours: the page hears of it, the server goes on
            traceback.print_exc()
            self._end(job, "error", arrived[0])
            put({"type": "error", "job": job.id,
                 "message": f"the painting failed: {type(error).__name__}: {error}"})

    def _paint(self, job: Job, put: Callable[[dict], None], started: float,
               arrived: list[int]) -> Painting:
        """The painting, its events put as it is made (``arrived[0]``: the layers sent)."""
        put(self._head(job))

        def on_layer(number: int, layer: Layer, reference: object) -> None:
            if job.cancel.is_set():
                raise Cancelled
            arrived[0] = number
            put({"type": "layer", "job": job.id, "number": number,
                 "radius": layer.radius, "strokes": len(layer),
                 "seconds": round(time.perf_counter() - started, 3),
                 "markup": layer_group(layer, number)})

        refining = [False]

        def on_step(what: str, done: int, total: int) -> None:
            if job.cancel.is_set():
                raise Cancelled
            if what == "refine" and not refining[0]:
                refining[0] = True
                put({"type": "refining", "job": job.id, "moves": total})

        settings = job.settings.paint
        painting = paint_photo(job.photo, settings, on_layer=on_layer,
                               on_step=on_step).painting
        if settings.refine:  # the page shows the layers painted: these replace them
            put({"type": "refined", "job": job.id,
                 "markup": [layer_group(layer, number) for number, layer
                            in enumerate(painting.layers, start=1)],
                 "strokes": [len(layer) for layer in painting.layers]})
        return painting

    def _head(self, job: Job) -> dict:
        """The SVG's root and canvas, which the layers go into as they come."""
        photo, style = job.photo, job.settings.paint.style
        markup = [*document_head(photo.width, photo.height)[1:],
                  *canvas_markup(photo.width, photo.height, style.canvas), "</svg>"]
        return {"type": "start", "job": job.id, "width": photo.width, "height": photo.height,
                "layers": len(style.radii), "markup": "\n".join(markup)}

    def _end(self, job: Job, outcome: str, layers: int) -> None:
        with self.lock:
            if self.running.get(job.session) is job:
                del self.running[job.session]
            self.outcomes.append({"job": job.id, "outcome": outcome, "layers": layers,
                                  "of": len(job.settings.paint.style.radii)})

    def status(self) -> dict:
        with self.lock:
            return {"running": len(self.running), "recent": list(self.outcomes)}
