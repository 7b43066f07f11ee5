"""The package's shape: no module over 400 lines, no function over 60 without a reason.

A function may be longer when a comment starting ``# long:`` gives the reason, on the line
just above its ``def`` (or its first decorator) or as the first line of its body. A function's
lines are its body's, counted with ``ast`` from the first statement after the docstring to
the last line: a long docstring (a reference, with examples) is no reason to split code.
A module's lines are counted the same way: its lines but those of its docstrings (the module's,
its classes' and its functions', found with ``ast``).
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

PACKAGE = Path(__file__).parents[1] / "painterly_vec"
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60
REASON = "# long:"

Function = ast.FunctionDef | ast.AsyncFunctionDef


def modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def module_name(path: Path) -> str:
    return path.relative_to(PACKAGE).as_posix()


def functions(tree: ast.AST, prefix: str = "") -> Iterator[tuple[str, Function]]:
    """Every function and method under ``tree``, nested ones too, with its qualified name."""
    for node in ast.iter_child_nodes(tree):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            yield prefix + node.name, node
            yield from functions(node, f"{prefix}{node.name}.")
        elif isinstance(node, ast.ClassDef):
            yield from functions(node, f"{prefix}{node.name}.")
        else:
            yield from functions(node, prefix)


def docstring(node: ast.AST) -> ast.Expr | None:
    """The docstring statement of a module, class or function, if it has one."""
    body = getattr(node, "body", None)
    if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
            and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
        return body[0]
    return None


def length(node: Function) -> int:
    """The lines of a function's body, its docstring left out."""
    assert node.end_lineno is not None
    body = node.body[1:] if docstring(node) is not None else node.body
    return node.end_lineno - body[0].lineno + 1 if body else 0


def module_length(text: str) -> int:
    """A module's lines, those of its docstrings (the module's, its classes' and its
    functions', nested ones too) left out."""
    documented = set()
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            found = docstring(node)
            if found is not None:
                assert found.end_lineno is not None
                documented.update(range(found.lineno, found.end_lineno + 1))
    return len(text.splitlines()) - len(documented)


def has_reason(node: Function, lines: list[str]) -> bool:
    """Whether a ``# long:`` comment with a reason sits above the function or opens its body."""
    top = min([node.lineno] + [d.lineno for d in node.decorator_list])
    candidates = [lines[line - 2] for line in {top, node.lineno} if line >= 2]
    # The comment lines between the signature and the first statement; the first of them.
    above_body = []
    index = node.body[0].lineno - 2
    while index >= node.lineno and lines[index].strip().startswith("#"):
        above_body.insert(0, lines[index])
        index -= 1
    candidates += above_body[:1]
    return any(line.strip().startswith(REASON) and line.strip()[len(REASON):].strip()
               for line in candidates)


def long_functions() -> dict[str, tuple[int, bool]]:
    """Every function over the limit: its length and whether it gives a reason."""
    found = {}
    for path in modules():
        text = path.read_text(encoding="utf-8")
        lines = text.splitlines()
        for name, node in functions(ast.parse(text)):
            if length(node) > MAX_FUNCTION_LINES:
                key = f"{module_name(path)}::{name}"
                found[key] = (length(node), has_reason(node, lines))
    return found


def long_modules() -> dict[str, int]:
    found = {}
    for path in modules():
        count = module_length(path.read_text(encoding="utf-8"))
        if count > MAX_MODULE_LINES:
            found[module_name(path)] = count
    return found


def test_no_function_is_long_without_a_reason():
    unexplained = {key: count for key, (count, reason) in long_functions().items()
                   if not reason}
    assert not unexplained, (
        f"over {MAX_FUNCTION_LINES} lines with no {REASON!r} comment: split them, or give "
        f"the reason above the def: {unexplained}")


def test_no_module_is_long():
    assert not long_modules(), (f"over {MAX_MODULE_LINES} lines, docstrings left out: "
                                f"{long_modules()}")


SAMPLE = '''\
def short():
    return 1


# long: a table that reads best whole
def above():
{body}


def first_line(a,
               b):
    # long: a table that reads best whole
    """Docstring."""
{body}


# long: a table that reads best whole
@decorated
def decorated():
{body}


def bare():
    # long:
{body}


def plain():
{body}
'''


@pytest.mark.parametrize("name, expected", [
    ("above", True), ("first_line", True), ("decorated", True), ("bare", False),
    ("plain", False),
])
def test_reason_is_read_where_it_is_meant(name, expected):
    text = SAMPLE.format(body="\n".join(["    x = 1"] * (MAX_FUNCTION_LINES + 1)))
    lines = text.splitlines()
    nodes = dict(functions(ast.parse(text)))
    assert length(nodes[name]) > MAX_FUNCTION_LINES
    assert has_reason(nodes[name], lines) is expected


def test_a_docstring_is_not_counted_and_the_code_is():
    docstring = '    """' + "\n".join(["    A reference line."] * 80) + '"""'
    text = f"def documented():\n{docstring}\n    return 1\n\n\ndef bare():\n    return 1\n"
    nodes = dict(functions(ast.parse(text)))
    assert length(nodes["documented"]) == 1 == length(nodes["bare"])
    code = "def coded():\n" + "\n".join(["    x = 1"] * 61) + "\n"
    assert length(dict(functions(ast.parse(code)))["coded"]) == 61


def test_a_module_is_counted_without_its_docstrings():
    text = ('"""A module,\nat length."""\n\nX = 1\n\n\nclass Documented:\n    """A class,\n\n'
            '    at length.\n    """\n\n    def method(self):\n        """One line."""\n'
            '        return "a string, no docstring"\n')
    assert len(text.splitlines()) == 15
    assert module_length(text) == 15 - 2 - 4 - 1
    assert module_length("X = 1\n'not a docstring'\n") == 2
