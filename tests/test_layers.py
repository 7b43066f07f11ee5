"""The package's imports only go down the rooms' ranks: cli -> studio -> batch -> export and
video -> algorithm and plot -> formats and style -> strokes and run -> base and errors.

Read from the source with ``ast``, so a new upward import fails here before it makes a cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).parents[1] / "painterly_vec"
# Higher ranks may import lower ones; rooms of one rank never import each other. The rest
# (base/, errors, pens/) has rank 0: every room may import it, and it imports only itself.
RANKS = {"cli": 7, "studio": 6, "batch": 5, "export": 4, "video": 4, "algorithm": 3,
         "plot": 3, "formats": 2, "style": 2, "strokes": 1, "run": 1}


def room(module: str) -> str:
    """The first name below painterly_vec: a subpackage or a core module."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else ""


def imported_modules(module: str, source: str, *, is_package: bool = False) -> set[str]:
    """The painterly_vec modules (or names) that ``source``, the text of ``module``, imports."""
    package = module if is_package else module.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            target = node.module or ""
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            names = [target] if node.module else [f"{target}.{a.name}" for a in node.names]
            found.update(n for n in names if n.startswith("painterly_vec."))
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("painterly_vec."))
    return found


def upward_imports(module: str, source: str, *, is_package: bool = False) -> list[str]:
    here = room(module)
    rank = RANKS.get(here, 0)
    return [target for target in sorted(imported_modules(module, source, is_package=is_package))
            if room(target) != here and RANKS.get(room(target), 0) >= max(rank, 1)]


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if path.name == "__init__.py" else parts)


MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.parent != PACKAGE
                 or p.name not in ("__init__.py", "__main__.py"))  # the top ones load lazily


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_only_go_down(path):
    source = path.read_text(encoding="utf-8")
    wrong = upward_imports(module_name(path), source, is_package=path.name == "__init__.py")
    assert not wrong, f"{path.relative_to(PACKAGE)} imports {', '.join(wrong)} (up or across)"


@pytest.mark.parametrize(("module", "source"), [
    ("painterly_vec.strokes.model", "from ..plot.pens import Pen"),
    ("painterly_vec.strokes.model", "from .. import export"),
    ("painterly_vec.plot.svg", "from ..video import painter"),
    ("painterly_vec.export.outputs", "    from ..cli.common import UsageError"),
    ("painterly_vec.video.job", "import painterly_vec.cli.main"),
])
def test_the_check_sees_an_upward_import(module, source):
    assert upward_imports(module, source.strip())


def test_downward_imports_pass():
    assert not upward_imports("painterly_vec.cli.main", "from ..export import Export")
    source = "from ..strokes.svg import fmt\nfrom .groups import PlotGroup"
    assert not upward_imports("painterly_vec.plot.svg", source)


def runtime_imports(module: str, path: Path, modules: set[str]) -> set[str]:
    """The painterly_vec modules (of ``modules``) that ``module`` imports when it runs, at its
    top or inside a function, leaving out those under ``if TYPE_CHECKING`` (type names
    only)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            node.body = [ast.Pass()]
    names = imported_modules(module, ast.unparse(tree), is_package=path.name == "__init__.py")
    return {n if n in modules else n.rsplit(".", 1)[0] for n in names} & modules


def test_no_module_imports_itself_through_others():
    paths = {module_name(p): p for p in PACKAGE.rglob("*.py")}
    graph = {name: runtime_imports(name, path, set(paths)) - {name}
             for name, path in paths.items()}
    done: set[str] = set()

    def visit(name: str, trail: tuple[str, ...]) -> None:
        assert name not in trail, "import cycle: " + " -> ".join((*trail, name))
        if name in done:
            return
        for other in sorted(graph.get(name, ())):
            visit(other, (*trail, name))
        done.add(name)

    for name in sorted(graph):
        visit(name, ())
