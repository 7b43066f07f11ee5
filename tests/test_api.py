"""The public API: every name in __all__ resolves, and importing the package stays light."""

from __future__ import annotations

import subprocess
import sys

import pytest

import painterly_vec


def test_every_public_name_resolves():
    for name in painterly_vec.__all__:
        assert getattr(painterly_vec, name) is not None
    assert callable(painterly_vec.paint)


def test_dir_lists_each_public_name_once_and_no_helper():
    public = [name for name in dir(painterly_vec) if not name.startswith("_")]
    assert public == sorted(painterly_vec.__all__)  # loaded above, listed once
    assert "__version__" in dir(painterly_vec)


def test_listing_styles_does_not_import_opencv_or_cairo():
    code = ("import sys; from painterly_vec.cli import main; main(['styles']); "
            "print('cv2' in sys.modules, 'cairocffi' in sys.modules "
            "or 'painterly_vec.strokes.cairo_lib' in sys.modules)")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip().splitlines()[-1] == "False False"


@pytest.mark.parametrize("module", ["painterly_vec", "painterly_vec.batch",
                                    "painterly_vec.export", "painterly_vec.style",
                                    "painterly_vec.studio"])
def test_every_public_function_and_value_class_has_its_numpydoc_sections(module):
    import importlib
    import inspect

    package = importlib.import_module(module)
    for name in package.__all__:
        value = getattr(package, name)
        if not (inspect.isfunction(value) or isinstance(value, type)):
            continue  # constants: their comment is their documentation
        if isinstance(value, type) and issubclass(value, Exception):
            continue  # errors: their message is their documentation
        doc = inspect.getdoc(value) or ""
        sections = ["Parameters", "Examples"] + ([] if isinstance(value, type) else ["Returns"])
        missing = [section for section in sections if f"{section}\n---" not in doc]
        assert not missing, (module, name, missing)
