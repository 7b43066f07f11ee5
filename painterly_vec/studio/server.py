"""The studio's web app (Starlette): the page, its description of the styles, uploads, the
painting streamed a layer at a time, the plot estimate and the downloads.

The page never names a file of this machine: photos and paintings are held in memory under
random ids, examples and built-in styles are chosen by name from the library's own lists.
Uploads are bounded before they are read: a photo by the command line's budgets (bytes from
:func:`~painterly_vec.base.limits.max_file_bytes`, pixels from the header, before decoding;
:data:`UPLOADS` decoded at once, each once its whole body has arrived: see
:mod:`~painterly_vec.studio.bodies`), a style file and the settings by :data:`TEXT_BYTES`.
"""

from __future__ import annotations

import asyncio
import contextlib
import json
import threading
import time
from collections.abc import AsyncIterator
from importlib import resources
from typing import IO

from starlette.applications import Starlette
from starlette.requests import Request
from starlette.responses import JSONResponse, Response, StreamingResponse
from starlette.routing import Route
from starlette.types import ASGIApp

from ..base.hexcolors import hex_color
from ..base.limits import max_file_bytes
from ..errors import InputError, OptionError, PainterlyError
from ..export.option_table import described, studio_options
from ..export.pipeline import Photo, read_photo
from ..formats.images import EXAMPLES, encode_png, example_image
from ..plot.pen_sets import builtin_pen_set_names
from ..plot.pens import pens_from_toml
from ..style import builtin_style_names, load_style, parse_style, style_fields, style_values
from .bodies import Arriving, Busy, NoRoom, TooLarge, TooSlow, read_body, received
from .jobs import Settings, Studio, error_message
from .outputs import DOWNLOADS, download, plot_estimate
from .safety import HostRule, SameOrigin

TEXT_BYTES = 256 * 1024  # a style file, or the settings of a painting
UPLOADS = 2  # photos decoded at once: each may hold max_file_bytes while it is decoded
ARRIVING = 2  # photos' byte budgets the uploads still arriving may hold, in temporary files
PLOTS = 2  # plot estimates and plot downloads made at once: one may take a gigabyte
# A painting's events waiting for a page that does not read them: past this many bytes, or
# once one has waited STREAM_SECONDS, the painting is cancelled and its events dropped.
STREAM_BYTES = 8 * 1024 * 1024
STREAM_SECONDS = 60.0
ENDS = ("done", "cancelled", "error")  # the events that end a painting's stream
BEAT = 2.0  # seconds a stream may be silent before it says it is still working
STATIC = {"studio.js": "text/javascript", "studio.css": "text/css"}
# The page loads nothing from elsewhere, runs no inline script and is shown in no frame.
HEADERS = {"Content-Security-Policy": "default-src 'self'; img-src 'self' data: blob:; "
                                      "frame-ancestors 'none'; base-uri 'none'",
           "X-Content-Type-Options": "nosniff", "Referrer-Policy": "no-referrer",
           "Cache-Control": "no-store"}


def _failure(error: BaseException) -> JSONResponse:
    """The response to a request whose work failed in a way the page should hear of."""
    if isinstance(error, TooLarge):
        return _error(error, 413)
    if isinstance(error, TooSlow):
        return _error(error, 408)
    if isinstance(error, Busy):
        return _error(error, 503)
    if isinstance(error, NoRoom):
        return _error(error, 507)
    if isinstance(error, MemoryError):
        return _error(InputError("the studio has not the memory for that now; try a smaller "
                                 "photo or working size"), 507)
    return _error(error)


def _error(error: BaseException, status: int = 400) -> JSONResponse:
    return JSONResponse({"error": error_message(error)}, status_code=status, headers=HEADERS)


async def read_text(request: Request, what: str) -> str:
    """The request's body as UTF-8 text of at most :data:`TEXT_BYTES`."""
    data = await read_body(request, TEXT_BYTES, what)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        raise OptionError(f"{what} is not UTF-8 text") from None


def _file_name(request: Request) -> str:
    """The uploaded file's name, only for messages and download names."""
    name = request.query_params.get("name", "").replace("\\", "/").rsplit("/", 1)[-1]
    return "".join(c for c in name if c.isprintable())[:120] or "photo"


def _page(name: str) -> bytes:
    return resources.files("painterly_vec.studio").joinpath("static", name).read_bytes()


def create_app(studio: Studio, allowed: HostRule, initial: Photo | None = None
               ) -> ASGIApp:
    """The studio's ASGI app: ``allowed`` judges each request's Host and Origin."""
    api = _Api(studio, initial)

    @contextlib.asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        yield
        studio.cancel_all()  # at shutdown: no painting goes on for nobody

    app = Starlette(routes=api.routes(), lifespan=lifespan)
    return SameOrigin(app, allowed)


class _Api:
    """The app's routes, one method each, over the studio's state: its photos, pen files and
    paintings, the built-in styles described once, the photo it opened with, and the bound
    on photos read at once."""

    def __init__(self, studio: Studio, initial: Photo | None) -> None:
        self.studio = studio
        self.styles = [{"key": key, "values": style_values(load_style(key))}
                       for key in builtin_style_names()]
        self.first = None if initial is None else studio.photos.add(initial)
        self.uploads = asyncio.Semaphore(UPLOADS)
        self.arriving = Arriving(ARRIVING * max_file_bytes(studio.max_pixels))
        self.plots = asyncio.Semaphore(PLOTS)

    def routes(self) -> list[Route]:
        """Every route the page uses."""
        return [Route("/", self.index), Route("/static/{name}", self.static),
                Route("/api/setup", self.setup),
                Route("/api/photo", self.upload_photo, methods=["POST"]),
                Route("/api/example/{name}", self.open_example, methods=["POST"]),
                Route("/api/photo/{photo}.png", self.photo_png),
                Route("/api/style", self.upload_style, methods=["POST"]),
                Route("/api/pens", self.upload_pens, methods=["POST"]),
                Route("/api/paint", self.start_painting, methods=["POST"]),
                Route("/api/plot/{painting}", self.plot),
                Route("/api/download/{painting}/{kind}", self.take),
                Route("/api/status", self.status)]

    async def index(self, request: Request) -> Response:
        """The page."""
        return Response(_page("index.html"), media_type="text/html", headers=HEADERS)

    async def static(self, request: Request) -> Response:
        """The page's script or style sheet."""
        name = request.path_params["name"]
        if name not in STATIC:
            return Response("not found", status_code=404)
        return Response(_page(name), media_type=STATIC[name], headers=HEADERS)

    async def setup(self, request: Request) -> Response:
        """What the page is built from: the style fields, the options' fields (from the
        option table), the built-in choices and limits, and the photo the studio opened
        with."""
        held = None if self.first is None else self.studio.photos.get(self.first)
        photo = None if held is None else {"id": self.first, **_photo_info(held)}
        return JSONResponse({
            "fields": style_fields(), "styles": self.styles, "examples": list(EXAMPLES),
            "pen_sets": builtin_pen_set_names(),
            "options": [described(option) for option in studio_options()],
            "photo": photo, "max_pixels": self.studio.max_pixels}, headers=HEADERS)

    async def upload_photo(self, request: Request) -> Response:
        """An uploaded photo, bounded and decoded, held under a new id."""
        name = _file_name(request)
        try:
            # The body first, to a temporary file: a slow sender holds no decoder's slot.
            budget = max_file_bytes(self.studio.max_pixels)
            async with (received(request, budget, f"input {name!r}", self.arriving) as body,
                        _slot(self.uploads, f"the studio is reading {UPLOADS} photos")):
                photo = await asyncio.to_thread(_read_spooled, body, name,
                                                self.studio.max_pixels)
        except (PainterlyError, MemoryError) as error:
            return _failure(error)
        return JSONResponse({"id": self.studio.photos.add(photo), **_photo_info(photo)},
                            headers=HEADERS)

    async def open_example(self, request: Request) -> Response:
        """One of the library's example photos, held under a new id."""
        name = request.path_params["name"]
        if name not in EXAMPLES:
            return _error(InputError(f"unknown example {name!r}"), 404)
        photo = Photo(await asyncio.to_thread(example_image, name), f"{name}.png")
        return JSONResponse({"id": self.studio.photos.add(photo), **_photo_info(photo),
                             "example": name}, headers=HEADERS)

    async def photo_png(self, request: Request) -> Response:
        """A held photo as PNG."""
        photo = self.studio.photos.get(request.path_params["photo"])
        if photo is None:
            return _error(InputError("that photo is no longer held"), 404)
        return Response(await asyncio.to_thread(encode_png, photo.image),
                        media_type="image/png", headers=HEADERS)

    async def upload_style(self, request: Request) -> Response:
        """An uploaded style file's values, checked as the command line checks one."""
        name = _file_name(request)
        try:
            text = await read_text(request, f"style file {name!r}")
            return JSONResponse(style_values(parse_style(text, source=name)), headers=HEADERS)
        except PainterlyError as error:
            return _failure(error)

    async def upload_pens(self, request: Request) -> Response:
        """An uploaded pen file's pens, held under a new id."""
        name = _file_name(request)
        try:
            pens = pens_from_toml(await read_text(request, f"pen file {name!r}"),
                                  f"pen file {name!r}")
        except PainterlyError as error:
            return _failure(error)
        return JSONResponse({"id": self.studio.pen_files.add(pens), "name": name, "pens": [
            {"name": pen.name, "color": hex_color(pen.color), "width_mm": pen.width_mm}
            for pen in pens]}, headers=HEADERS)

    async def start_painting(self, request: Request) -> Response:
        """A painting of the settings, started and streamed as lines of JSON."""
        try:
            data = json.loads(await read_body(request, TEXT_BYTES, "the settings"))
            settings = Settings.from_json(data)
            job = self.studio.start(str(data.get("session", "")), settings)
        except (PainterlyError, ValueError, RecursionError) as error:
            return _failure(error)
        return StreamingResponse(_events(self.studio, job, request),
                                 media_type="application/x-ndjson", headers=HEADERS)

    async def plot(self, request: Request) -> Response:
        """A held painting's plot estimate for the pens and options asked."""
        done = self.studio.paintings.get(request.path_params["painting"])
        if done is None:
            return _error(InputError("that painting is no longer held; paint it again"), 404)
        try:
            async with _slot(self.plots, f"the studio is making {PLOTS} plots"):
                estimate = await asyncio.to_thread(plot_estimate, done, request.query_params,
                                                   self.studio.pen_files)
        except (PainterlyError, MemoryError) as error:
            return _failure(error)
        return JSONResponse(estimate, headers=HEADERS)

    async def take(self, request: Request) -> Response:
        """A held painting as a file of the kind asked, to download."""
        done = self.studio.paintings.get(request.path_params["painting"])
        kind = request.path_params["kind"]
        if done is None or kind not in DOWNLOADS:
            return _error(InputError("that painting is no longer held; paint it again"), 404)
        try:
            async with _slot(self.plots, f"the studio is making {PLOTS} files"):
                data, name, media = await asyncio.to_thread(
                    download, done, kind, request.query_params, self.studio.pen_files)
        except (PainterlyError, MemoryError) as error:
            return _failure(error)
        return Response(data, media_type=media, headers={
            **HEADERS, "Content-Disposition": f'attachment; filename="{name}"'})

    async def status(self, request: Request) -> Response:
        """How many paintings run now, and how the latest ended."""
        return JSONResponse(self.studio.status(), headers=HEADERS)


@contextlib.asynccontextmanager
async def _slot(slots: asyncio.Semaphore, busy: str) -> AsyncIterator[None]:
    """One of ``slots`` for the work, or :class:`Busy` at once when all are taken: a request
    is answered promptly, never left to wait behind others."""
    if slots.locked():
        raise Busy(f"{busy} now; try again in a moment")
    async with slots:
        yield


def _read_spooled(body: IO[bytes], name: str, max_pixels: int) -> Photo:
    """A photo decoded from a received body (in a worker thread: its bytes may be on disk)."""
    return read_photo(body.read(), name, max_pixels)


def _photo_info(photo: Photo) -> dict:
    return {"name": photo.name, "width": photo.width, "height": photo.height,
            "note": photo.note}


async def _events(studio: Studio, job, request: Request) -> AsyncIterator[str]:
    """The painting's events as lines of JSON, while the page listens, with a ``working``
    line after every :data:`BEAT` seconds without one, so that the page can tell a long layer
    from a stream that stopped; a page that went away (a closed tab, a newer painting)
    cancels the job."""
    loop = asyncio.get_running_loop()
    queue: asyncio.Queue[dict] = asyncio.Queue()
    waiting = Backlog(job)

    def put(event: dict) -> None:
        if not waiting.add(event):  # the page does not read: its painting is cancelled
            with contextlib.suppress(RuntimeError):
                loop.call_soon_threadsafe(_empty, queue)
            return
        with contextlib.suppress(RuntimeError):  # the loop closed: the server is stopping
            loop.call_soon_threadsafe(queue.put_nowait, event)

    threading.Thread(target=studio.run, args=(job, put), daemon=True,
                     name=f"painting {job.id}").start()
    started = last = loop.time()
    try:
        while True:
            try:
                event = await asyncio.wait_for(queue.get(), 0.2)
            except TimeoutError:
                if await request.is_disconnected():
                    return
                if loop.time() - last >= BEAT:
                    last = loop.time()
                    yield json.dumps({"type": "working", "job": job.id,
                                      "seconds": round(last - started, 1)}) + "\n"
                continue
            line = json.dumps(event) + "\n"
            kind = event["type"]
            del event  # the markup is held once, in the line
            waiting.sent(len(line))
            yield line
            last = loop.time()
            if kind in ENDS:
                return
    finally:
        job.cancel.set()
        waiting.drop()


def _empty(queue: asyncio.Queue) -> None:
    """Drop the events a page that does not read has not taken."""
    while not queue.empty():
        queue.get_nowait()


class Backlog:
    """A painting's events not yet taken by its page, in bytes: once more than
    :data:`STREAM_BYTES` would wait (one event of any size may), or the oldest has waited
    :data:`STREAM_SECONDS`, the page is taken not to read: its painting is cancelled and
    its events dropped. The event that ends a stream is never refused: it is small, comes
    once, and without it the page would wait for ever."""

    def __init__(self, job) -> None:
        self.job = job
        self.lock = threading.Lock()
        self.bytes = 0
        self.since: float | None = None  # when the events waiting last moved
        self.given_up = False

    def add(self, event: dict) -> bool:
        """Whether the event is to be queued; False once the page is given up, but for the
        stream's last event."""
        size = len(event.get("markup", "")) + 256
        now = time.monotonic()
        with self.lock:
            stalled = self.since is not None and now - self.since > STREAM_SECONDS
            last = event["type"] in ENDS
            if not last and self.bytes and (self.bytes + size > STREAM_BYTES or stalled):
                self.given_up = True
                self.job.cancel.set()
            if self.given_up and not last:
                return False
            self.bytes += size
            self.since = now if self.since is None else self.since
            return True

    def sent(self, size: int) -> None:
        """``size`` bytes taken by the page."""
        with self.lock:
            self.bytes = max(0, self.bytes - size)
            self.since = None if self.bytes == 0 else time.monotonic()

    def drop(self) -> None:
        """The stream is over: nothing more is queued."""
        with self.lock:
            self.given_up = True
