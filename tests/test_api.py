"""The public API: every name in __all__ resolves, and importing the package stays light."""

from __future__ import annotations

import importlib
import inspect
import re
import subprocess
import sys
from pathlib import Path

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
def test_every_public_name_has_its_numpydoc_sections_and_an_example(module):
    """The rule of the whole documented API (below), and an Examples section too."""
    package = importlib.import_module(module)
    for name in package.__all__:
        value = getattr(package, name)
        if not (inspect.isfunction(value) or isinstance(value, type)):
            continue  # constants: their comment is their documentation
        if isinstance(value, type) and issubclass(value, Exception):
            continue  # errors: their message is their documentation
        missing = missing_sections(value)
        if section(inspect.getdoc(value) or "", "Examples") is None:
            missing.append("Examples")
        assert not missing, (module, name, missing)


DOCUMENTED_MODULES = ["painterly_vec", "painterly_vec.batch", "painterly_vec.export",
                      "painterly_vec.style", "painterly_vec.studio"]
ROOT = Path(__file__).parents[1]
FENCED = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
DOTTED = re.compile(r"\b(?:pv|painterly_vec)(?:\.[A-Za-z_][A-Za-z_0-9]*)+")


def resolve(dotted: str) -> object | None:
    """The object a dotted name such as ``painterly_vec.export.Export.prepare`` names: its
    longest importable module, then attributes; None if it names nothing."""
    parts = dotted.split(".")
    for end in range(len(parts), 0, -1):
        try:
            found: object = importlib.import_module(".".join(parts[:end]))
        except ImportError:
            continue
        try:
            for attribute in parts[end:]:
                found = getattr(found, attribute)
        except AttributeError:
            return None
        return found
    return None


def cited_names() -> set[str]:
    """Every dotted name (``painterly_vec.x.y`` or ``pv.x``) in a code span or a fenced block
    of README.md and docs/*.md, spelled from ``painterly_vec``."""
    names = set()
    for page in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]:
        text = page.read_text(encoding="utf-8")
        spans = FENCED.findall(text) + re.findall(r"`([^`]*)`", FENCED.sub("", text))
        for span in spans:
            names |= {re.sub(r"^pv\.", "painterly_vec.", name) for name in DOTTED.findall(span)}
    return names


def documented_api() -> dict[str, object]:
    """The documented API by a name of each: the functions and classes of the modules'
    ``__all__`` and those the docs cite, and the public methods (class and static ones too)
    defined on those classes; errors left out (their message is their documentation)."""
    found: dict[str, object] = {}
    for module in DOCUMENTED_MODULES:
        package = importlib.import_module(module)
        found |= {f"{module}.{name}": getattr(package, name) for name in package.__all__}
    for name in cited_names():
        value = resolve(name)
        assert value is not None, f"the docs cite {name}, which names nothing"
        found[name] = value
    api: dict[int, tuple[str, object]] = {}
    for name, value in found.items():
        if not (inspect.isfunction(value) or inspect.ismethod(value)
                or isinstance(value, type)):
            continue  # constants and modules
        if isinstance(value, type) and issubclass(value, Exception):
            continue  # errors: their message is their documentation
        value = getattr(value, "__func__", value)  # a class's method, as the docs cite it
        api[id(value)] = (name, value)
        if isinstance(value, type) and value.__module__.startswith("painterly_vec"):
            for attribute, member in vars(value).items():
                if attribute.startswith("_"):
                    continue
                function = member.__func__ if isinstance(member, classmethod | staticmethod) \
                    else member
                if inspect.isfunction(function):
                    api[id(function)] = (f"{name}.{attribute}", function)
    return dict(api.values())


def section(doc: str, title: str) -> str | None:
    """The text of a numpydoc section (None if the docstring has none)."""
    match = re.search(rf"^{title}\n-+\n(.*?)(?=^\w[\w ]*\n-+\n|\Z)", doc, re.S | re.M)
    return None if match is None else match.group(1)


def missing_sections(value: object) -> list[str]:
    """What a documented function or class lacks: ``Parameters`` (naming every parameter but
    self and cls; a class may group its fields) when it takes any, and ``Returns`` or
    ``Yields`` when its return annotation is not None."""
    doc = inspect.getdoc(value) or ""
    signature = inspect.signature(value)
    parameters = [name for name in signature.parameters if name not in ("self", "cls")]
    listed = section(doc, "Parameters")
    if parameters and listed is None:
        return ["Parameters"]
    missing = []
    if parameters and not isinstance(value, type):
        assert listed is not None
        entries = {name.strip().lstrip("*") for line in listed.splitlines()
                   if line and not line[0].isspace() for name in line.split(" : ")[0].split(",")}
        missing += [f"Parameters: {name}" for name in parameters if name not in entries]
    if not isinstance(value, type) and signature.return_annotation not in (None, "None") \
            and section(doc, "Returns") is None and section(doc, "Yields") is None:
        missing.append("Returns")
    return missing


def test_the_documented_api_is_the_modules_the_docs_and_the_classes_methods():
    api = documented_api()
    names = set(api)
    assert {"painterly_vec.paint", "painterly_vec.export.Export.prepare",  # __all__
            "painterly_vec.algorithm.emphasis.emphasis_map",  # the docs
            "painterly_vec.Painting.render", "painterly_vec.style.Style.with_overrides",
            "painterly_vec.export.PageOptions.parse"} <= names  # a class's methods
    assert not any(name.endswith("Error") for name in names)  # errors and their methods
    assert len(api) > 70


def test_every_function_of_the_documented_api_has_its_numpydoc_sections():
    missing = {name: gaps for name, value in sorted(documented_api().items())
               if (gaps := missing_sections(value))}
    assert not missing, missing


def test_a_missing_section_is_found():
    def documented(a: int, *, b: str = "") -> int:
        """A function.

        Parameters
        ----------
        a : int
            One.
        b : str
            Two.

        Returns
        -------
        int
            Three.
        """
        return a

    def undocumented(a: int, b: str) -> int:
        """A function.

        Parameters
        ----------
        a : int
            One.
        """
        return a

    def quiet() -> None:
        """Nothing to say."""

    assert missing_sections(documented) == missing_sections(quiet) == []
    assert missing_sections(undocumented) == ["Parameters: b", "Returns"]
