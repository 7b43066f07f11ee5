"""The few cairo functions the rasterizer calls, bound with cffi: ``ffi`` and ``lib``.

cairocffi declares all of cairo's API and parses it at every start, and looks the library up
with ``ctypes.util.find_library``, which runs ``ldconfig`` or a compiler: together about 0.1 s
of a 1 s command. These declarations are the few functions used here. The library is opened
by its usual file name; where that fails (a macOS or Windows install that only cairocffi's
search finds), cairocffi's own bindings are used, which declare the same names.

Parsing even these declarations imports pycparser (40 ms at every start), so they ship
compiled by cffi as ``_cairo_decls.py`` (cffi's out-of-line ABI mode: no C compiler involved);
``python -m painterly_vec.strokes.cairo_lib`` writes it again after the declarations change.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

_DECLARATIONS = """
typedef struct _cairo cairo_t;
typedef struct _cairo_surface cairo_surface_t;
typedef enum { CAIRO_STATUS_SUCCESS = 0 } cairo_status_t;
typedef enum { CAIRO_FORMAT_ARGB32 = 0 } cairo_format_t;
typedef enum { CAIRO_ANTIALIAS_DEFAULT = 0, CAIRO_ANTIALIAS_NONE = 1,
               CAIRO_ANTIALIAS_FAST = 4 } cairo_antialias_t;
typedef enum { CAIRO_LINE_CAP_BUTT = 0, CAIRO_LINE_CAP_ROUND = 1 } cairo_line_cap_t;
typedef enum { CAIRO_LINE_JOIN_MITER = 0, CAIRO_LINE_JOIN_ROUND = 1 } cairo_line_join_t;
typedef enum { CAIRO_PATH_MOVE_TO = 0, CAIRO_PATH_LINE_TO = 1, CAIRO_PATH_CURVE_TO = 2,
               CAIRO_PATH_CLOSE_PATH = 3 } cairo_path_data_type_t;
typedef union _cairo_path_data_t {
    struct { cairo_path_data_type_t type; int length; } header;
    struct { double x, y; } point;
} cairo_path_data_t;
typedef struct cairo_path { cairo_status_t status; cairo_path_data_t *data;
                            int num_data; } cairo_path_t;

cairo_surface_t *cairo_image_surface_create(cairo_format_t format, int width, int height);
unsigned char *cairo_image_surface_get_data(cairo_surface_t *surface);
int cairo_image_surface_get_stride(cairo_surface_t *surface);
void cairo_surface_flush(cairo_surface_t *surface);
void cairo_surface_destroy(cairo_surface_t *surface);
cairo_t *cairo_create(cairo_surface_t *target);
void cairo_destroy(cairo_t *cr);
cairo_status_t cairo_status(cairo_t *cr);
void cairo_scale(cairo_t *cr, double sx, double sy);
void cairo_set_line_cap(cairo_t *cr, cairo_line_cap_t line_cap);
void cairo_set_line_join(cairo_t *cr, cairo_line_join_t line_join);
void cairo_set_line_width(cairo_t *cr, double width);
void cairo_set_antialias(cairo_t *cr, cairo_antialias_t antialias);
void cairo_set_tolerance(cairo_t *cr, double tolerance);
void cairo_set_source_rgb(cairo_t *cr, double red, double green, double blue);
void cairo_set_source_rgba(cairo_t *cr, double red, double green, double blue, double alpha);
void cairo_paint(cairo_t *cr);
void cairo_append_path(cairo_t *cr, const cairo_path_t *path);
void cairo_stroke(cairo_t *cr);
void cairo_arc(cairo_t *cr, double xc, double yc, double radius, double angle1, double angle2);
void cairo_fill(cairo_t *cr);
void cairo_translate(cairo_t *cr, double tx, double ty);
void cairo_rectangle(cairo_t *cr, double x, double y, double width, double height);
void cairo_show_page(cairo_t *cr);
void cairo_surface_finish(cairo_surface_t *surface);
typedef cairo_status_t (*cairo_write_func_t)(void *closure, const unsigned char *data,
                                             unsigned int length);
cairo_surface_t *cairo_pdf_surface_create_for_stream(cairo_write_func_t write_func,
                                                     void *closure, double width_in_points,
                                                     double height_in_points);
"""

# The file names cairocffi tries after its search, on Linux, macOS and Windows.
_FILES = ("libcairo.so.2", "libcairo.2.dylib", "libcairo-2.dll")


def parsed() -> Any:
    """An FFI of the declarations, parsed now."""
    from cffi import FFI

    ffi = FFI()
    ffi.cdef(_DECLARATIONS)
    return ffi


def _declared() -> Any:
    try:
        from ._cairo_decls import ffi
    except ImportError:  # written by a cffi this one cannot read
        return parsed()
    return ffi


def _bind() -> tuple[Any, Any]:
    ffi = _declared()
    for name in _FILES:
        try:
            return ffi, ffi.dlopen(name)
        except OSError:
            continue
    from cairocffi import cairo
    from cairocffi import ffi as cairocffi_ffi

    return cairocffi_ffi, cairo


ffi, lib = _bind()


def write_compiled(folder: Path) -> Path:
    """Write the compiled declarations, ``_cairo_decls.py``, into ``folder``."""
    ffi = parsed()
    ffi.set_source("_cairo_decls", None)
    return Path(ffi.compile(tmpdir=str(folder)))


if __name__ == "__main__":
    print(write_compiled(Path(__file__).parent))
