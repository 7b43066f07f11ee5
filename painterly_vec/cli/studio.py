"""The studio subcommand: a local web app to tune, watch and download a painting."""

from __future__ import annotations

import argparse
import contextlib
import sys
from dataclasses import replace
from pathlib import Path

from ..errors import PainterlyError
from .common import PROG, add_max_pixels

INSTALL = 'the studio needs its web stack: pip install "painterly-vec[studio]"'


def add_studio_parser(commands) -> None:
    studio = commands.add_parser("studio", help="tune a painting in the browser, watch it "
                                 "paint and download it in every format")
    studio.add_argument("photo", nargs="?", type=Path, help="a photograph to open first")
    studio.add_argument("--port", type=int, default=8765,
                        help="the port to listen on (default 8765; 0: any free port)")
    studio.add_argument("--host", default="127.0.0.1",
                        help="the address to listen on (default 127.0.0.1: this machine only)")
    studio.add_argument("--no-browser", action="store_true",
                        help="do not open the page in the default browser")
    add_max_pixels(studio)


def cmd_studio(args: argparse.Namespace) -> int:
    try:
        import starlette  # noqa: F401
        import uvicorn  # noqa: F401
    except ImportError:
        raise PainterlyError(INSTALL) from None
    from ..export.pipeline import read_photo
    from ..formats.images import read_image_bytes
    from ..studio import is_loopback, serve
    from .common import UsageError

    if not 0 <= args.port <= 65535:
        raise UsageError(f"--port {args.port} must be in 0..65535")
    if not args.host.strip():  # uvicorn would listen on every address
        raise UsageError("--host '' names no address; give 127.0.0.1 (this machine), or "
                         "0.0.0.0 to listen on every address")
    photo = None
    if args.photo is not None:
        photo = read_photo(read_image_bytes(args.photo, args.max_pixels), str(args.photo),
                           args.max_pixels)
        photo = replace(photo, name=args.photo.name)  # the page shows the file's own name

    def announce(url: str) -> None:
        if not is_loopback(args.host):
            print(f"{PROG}: warning: listening on {args.host}: anyone who can reach this port "
                  "can use the studio", file=sys.stderr)
        print(f"{PROG}: studio at {url} (Ctrl-C stops it)", file=sys.stderr, flush=True)

    with contextlib.suppress(KeyboardInterrupt):  # Ctrl-C is how it stops
        serve(host=args.host, port=args.port, photo=photo, open_browser=not args.no_browser,
              max_pixels=args.max_pixels, announce=announce)
    print(f"{PROG}: studio stopped", file=sys.stderr)
    return 0
