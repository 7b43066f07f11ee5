"""Fuzzing every reader: seeded hostile files through the command, in a limited child process.

Each reader (image, style TOML, pen TOML, stroke JSON, SVG) gets mutations of a valid file
(flipped, dropped, repeated and inserted bytes, cut short), deep nesting and huge declared
sizes. Every run must end with exit code 0, 1 or 2, a refusal in one line and no traceback,
within a few seconds and the child's memory and CPU limits (tests/limited.py).
"""

from __future__ import annotations

import re
import struct
from pathlib import Path

import cv2
import numpy as np
import pytest
from PIL import Image

from painterly_vec.cli import main
from painterly_vec.style import builtin_style_text

from .limited import run_limited

CASES_PER_READER = 24


def mutate(data: bytes, rng: np.random.Generator) -> bytes:
    """One to four random edits of ``data``."""
    out = bytearray(data)
    for _ in range(int(rng.integers(1, 5))):
        if not out:
            break
        at = int(rng.integers(0, len(out)))
        kind = int(rng.integers(0, 5))
        if kind == 0:
            out[at] = int(rng.integers(0, 256))
        elif kind == 1:
            del out[at : at + int(rng.integers(1, 16))]
        elif kind == 2:
            out[at:at] = out[at : at + int(rng.integers(1, 64))] * int(rng.integers(2, 50))
        elif kind == 3:
            noise = rng.integers(0, 256, size=int(rng.integers(1, 16)))
            out[at:at] = noise.astype(np.uint8).tobytes()
        else:
            del out[at:]
    return bytes(out)


def mutate_text(text: str, rng: np.random.Generator, pieces: list[str]) -> str:
    """Edits that keep the text readable: a hostile piece put in place of a value or a line."""
    lines = text.splitlines()
    for _ in range(int(rng.integers(1, 3))):
        at = int(rng.integers(0, len(lines)))
        piece = pieces[int(rng.integers(0, len(pieces)))]
        key = lines[at].split("=")[0].strip() if "=" in lines[at] else "radii"
        lines[at] = f"{key} = {piece}" if rng.random() < 0.7 else piece
    return "\n".join(lines) + "\n"


VALUES = ["[" * 600 + "]" * 600, "{a = " * 300 + "1" + "}" * 300, "1e308", "-1e308", "nan",
          "inf", '"\\u0000"', "[[1, 2], [3]]", "99999999999999999999999", "true", '"8"',
          "[8, 4, -2]", "0", "1e-320", '"' + "x" * 100_000 + '"', "[]", "{}", "2026-01-01",
          '"#zzzzzz"', "[1e308, 1e308]"]


def image_cases(folder: Path, rng: np.random.Generator) -> list[Path]:
    y, x = np.mgrid[0:16, 0:20]
    rgb = np.stack([x * 12, y * 15, (x * y) % 255], axis=-1).astype(np.uint8)
    valid = []
    for suffix in (".png", ".jpg", ".tif", ".webp", ".gif", ".bmp"):
        path = folder / f"valid{suffix}"
        Image.fromarray(rgb).save(path)
        valid.append(path.read_bytes())
    cases = []
    for i in range(CASES_PER_READER):
        data = valid[i % len(valid)]
        if i % 12 == 6:  # a PNG whose header claims a huge size
            data = data[:16] + struct.pack(">II", 40000, 40000) + data[24:]
        else:
            data = mutate(data, rng)
        path = folder / f"image{i}{['.png', '.jpg', '.tif', '.webp', '.gif', '.bmp'][i % 6]}"
        path.write_bytes(data)
        cases.append(path)
    return cases


def toml_cases(folder: Path, rng: np.random.Generator, text: str, stem: str) -> list[Path]:
    cases = []
    for i in range(CASES_PER_READER):
        mutated = mutate_text(text, rng, VALUES) if i % 3 else \
            mutate(text.encode(), rng).decode("utf-8", "replace")
        path = folder / f"{stem}{i}.toml"
        path.write_text(mutated, encoding="utf-8")
        cases.append(path)
    return cases


def json_cases(folder: Path, rng: np.random.Generator, text: str) -> list[Path]:
    numbers = ["1e308", '"1"', "-0", "1e400", "NaN", "Infinity", "[" * 5000 + "]" * 5000,
               "null", "true", "123456789012345678901234567890", '"#fff"', "{}"]
    cases = []
    for i in range(CASES_PER_READER):
        if i % 3 == 0:
            mutated = mutate(text.encode(), rng).decode("utf-8", "replace")
        else:
            spots = [m.start() for m in re.finditer(r"-?\d+(\.\d+)?", text)]
            at = spots[int(rng.integers(0, len(spots)))]
            end = re.match(r"-?\d+(\.\d+)?", text[at:]).end() + at
            mutated = text[:at] + numbers[int(rng.integers(0, len(numbers)))] + text[end:]
        path = folder / f"strokes{i}.json"
        path.write_text(mutated, encoding="utf-8")
        cases.append(path)
    return cases


def svg_cases(folder: Path, rng: np.random.Generator, text: str) -> list[Path]:
    pieces = ['<g>' * 5000 + '</g>' * 5000, '<use href="#s-1-0"/>', '<image href="/etc/passwd"/>',
              '<!ENTITY a "b">', '<style>*{fill:red}</style>', 'width="99999999"',
              'viewBox="0 0 0 0"', 'd="M1e400 0"', '<circle r="-1"/>', '&amp;', "\x00"]
    cases = []
    for i in range(CASES_PER_READER):
        if i % 2:
            mutated = mutate(text.encode(), rng).decode("utf-8", "replace")
        else:
            at = int(rng.integers(0, len(text)))
            at = text.find(">", at) + 1 or len(text) // 2
            mutated = text[:at] + pieces[int(rng.integers(0, len(pieces)))] + text[at:]
        path = folder / f"painting{i}.svg"
        path.write_text(mutated, encoding="utf-8")
        cases.append(path)
    return cases


@pytest.fixture(scope="module")
def originals(tmp_path_factory) -> dict[str, str]:
    """A valid stroke file, SVG and pen file to mutate, from a small painting."""
    folder = tmp_path_factory.mktemp("originals")
    source = folder / "in.png"
    y, x = np.mgrid[0:24, 0:32]
    cv2.imwrite(str(source), np.stack([x * 8, y * 10, x * y % 200], axis=-1).astype(np.uint8))
    svg, data = folder / "p.svg", folder / "p.json"
    assert main(["paint", str(source), "-o", str(svg), "--json", str(data), "-q"]) == 0
    pens = '[[pen]]\nname = "black"\ncolor = "#000000"\nwidth = "0.3mm"\n' \
           '[[pen]]\nname = "red"\ncolor = "#cc2200"\n'
    return {"svg": svg.read_text(), "json": data.read_text(), "pens": pens,
            "source": str(source)}


def test_every_reader_survives_hostile_files(tmp_path, originals):
    rng = np.random.default_rng(11)
    out = str(tmp_path / "out")
    source = originals["source"]
    commands = [["paint", str(p), "-o", f"{out}.svg", "-q"] for p in image_cases(tmp_path, rng)]
    commands += [["style", "show", str(p)] for p in
                 toml_cases(tmp_path, rng, builtin_style_text("expressionist"), "style")]
    commands += [["paint", source, "-o", f"{out}.svg", "-q", "--pens", str(p)]
                 for p in toml_cases(tmp_path, rng, originals["pens"], "pens")]
    commands += [["render", str(p), "-o", f"{out}{'.png' if i % 2 else '.svg'}"]
                 for i, p in enumerate(json_cases(tmp_path, rng, originals["json"]))]
    commands += [["render", str(p), "-o", f"{out}{'.png' if i % 2 else '.pdf'}"]
                 for i, p in enumerate(svg_cases(tmp_path, rng, originals["svg"]))]
    # Each reading within 5 s, and all of them within the child's 40 (its imports too).
    results = run_limited(commands, tmp_path, timeout=40, budget=5)
    codes = {}
    for command, result in zip(commands, results, strict=True):
        err = result["stderr"]
        assert result["code"] in (0, 1, 2), (command, result)
        assert "Traceback" not in err, (command, err)
        if result["code"]:
            assert err.count("\n") == 1 and err.startswith("painterly-vec: error: "), \
                (command, err)
            assert len(err) < 600, (command, err)  # quoted values are cut short
        codes[result["code"]] = codes.get(result["code"], 0) + 1
    # The mutations reach both refusals and files that are still fine.
    assert codes.get(1, 0) > 10 and codes.get(2, 0) > 10 and codes.get(0, 0) > 5, codes
