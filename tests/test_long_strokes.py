"""Work per stroke is linear in its length: a 10,000-point stroke converts and renders fast.

Run in a child process under an address-space and CPU-time limit, so that a regression to a
dense (3 k + 1) x n conversion fails here instead of taking the machine's memory.
"""

from __future__ import annotations

import json
import resource
import subprocess
import sys

CHILD = """
import json, signal
import numpy as np
from painterly_vec.export.outputs import Export
from painterly_vec.strokes.model import Layer, Painting
from painterly_vec.export.options import OutputOptions

n = 10_000
t = np.linspace(0, 20 * np.pi, n)
spiral = 100 + 80 * t[:, None] / t[-1] * np.stack([np.cos(t), np.sin(t)], axis=1)
layer = Layer(radius=2.0, opacity=1.0, points=spiral, offsets=[0, n], colors=[[10, 20, 30]])
painting = Painting(width=200, height=200, canvas=(255, 255, 255), layers=(layer,))
signal.setitimer(signal.ITIMER_REAL, 5.0)  # the work's budget: over it, SIGALRM ends the child
svg = painting.to_svg()
image = painting.render()
options = OutputOptions.parse(size="100mm", pens="1", plot_order=True, fill_pen="0.5mm")
plot = Export.prepare(options, 200, 200).build(painting).to_svg()
curves = svg.split(' d="')[1].count("C")  # in the stroke's path, not the canvas image
print(json.dumps({"curves": curves,
                  "inked": int((image.min(axis=2) < 128).sum()), "plot": len(plot)}))
"""


def _limits() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (1536 << 20, 1536 << 20))
    resource.setrlimit(resource.RLIMIT_CPU, (30, 30))


def test_a_10000_point_stroke_converts_renders_and_plots_within_limits():
    done = subprocess.run([sys.executable, "-c", CHILD], capture_output=True, text=True,
                          preexec_fn=_limits, timeout=60, check=False,
                          env={"OPENBLAS_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
    assert done.returncode == 0, done.stderr[-2000:]
    result = json.loads(done.stdout)
    assert result["curves"] == 10_000 - 3  # one cubic segment per control point past three
    assert result["inked"] > 2000  # the spiral was drawn
    assert result["plot"] > 100_000


def test_max_length_10000_paints_in_a_bounded_time(tmp_path):
    import cv2
    import numpy as np

    from .limited import run_limited

    # Rings: isocontours that strokes follow for hundreds of control points.
    y, x = np.mgrid[0:96, 0:128]
    rings = np.hypot(x - 64, y - 48)
    image = np.stack([rings * 2.5, 255 - rings * 2, (x * 2) % 256], axis=-1)
    cv2.imwrite(str(tmp_path / "rings.png"), image.clip(0, 255).astype(np.uint8))
    svg = tmp_path / "a.svg"
    command = ["paint", str(tmp_path / "rings.png"), "-o", str(svg), "--png",
               str(tmp_path / "a.png"), "-q", "--set", "min_length=10000",
               "--set", "max_length=10000"]
    (result,) = run_limited([command], tmp_path, budget=3.0)
    assert result["code"] == 0, result
    assert max(line.count("C") for line in svg.read_text().splitlines()) > 200
