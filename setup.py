"""The compiled part of the build: the raster core (painterly_vec/strokes/_core_build.py).

Everything else is declared in pyproject.toml. Without a C compiler the install stops with
one line saying so.
"""

from setuptools import setup
from setuptools.command.build_ext import build_ext


class BuildCore(build_ext):
    """build_ext whose failure to compile says what is missing, in one line."""

    def run(self) -> None:
        try:
            super().run()
        except Exception as error:  # CompileError, or no compiler found at all
            raise SystemExit(f"painterly-vec needs a C compiler (gcc, clang or MSVC) to build "
                             f"its raster core: install one and run pip again ({error})") from None


setup(cffi_modules=["painterly_vec/strokes/_core_build.py:ffibuilder"],
      cmdclass={"build_ext": BuildCore})
