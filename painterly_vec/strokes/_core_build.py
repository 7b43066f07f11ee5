"""The raster core's cffi build (API mode): ``setup.py`` names ``ffibuilder`` in its
``cffi_modules``, and ``pip install .`` compiles ``_core.c`` into ``painterly_vec.strokes._core``.

Built without fast-math and with floating-point contraction off (no fused multiply-adds), so
that the core's doubles round alike on every compiler and platform: the same bytes
everywhere. A call into the compiled module releases the GIL (cffi's API mode does so for
every call).
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

from cffi import FFI

DECLARATIONS = """
int pv_draw_strokes(uint8_t *rgb, int width, int rows, const double *points,
                    const int64_t *starts, const int64_t *ends, int64_t count,
                    const uint8_t *colors,
                    const double *blocks, const double *transform, double radius,
                    double disc_radius, double dot, int alpha, double tolerance);
"""

FLAGS = ["/O2", "/fp:precise"] if sys.platform == "win32" else [
    "-O3", "-fno-fast-math", "-ffp-contract=off", "-fno-math-errno", "-std=c99"]

ffibuilder = FFI()
ffibuilder.cdef(DECLARATIONS)
ffibuilder.set_source("painterly_vec.strokes._core",
                      (Path(__file__).with_name("_core.c")).read_text(encoding="utf-8"),
                      extra_compile_args=FLAGS)

if __name__ == "__main__":
    # Built in a directory of its own: the wrapper cffi writes is named as the module,
    # painterly_vec/strokes/_core.c, so built in the checkout it would overwrite the source
    # (and setuptools would read the checkout's pyproject.toml). The module is copied beside it.
    with tempfile.TemporaryDirectory() as directory:
        built = Path(ffibuilder.compile(tmpdir=directory))
        shutil.copy(built, Path(__file__).with_name(built.name))
