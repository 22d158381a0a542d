"""No function of the package over 80 lines, no module over 500 (the project's "one source
for every equation": code a reader can hold in view).

The few still over are listed below with their current size, each with who is splitting
it: the list can only shrink.  An entry fails the test when it grows, and when it is no
longer over the limit (then remove it), so a split is recorded here as it lands.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "cryothermal"
#: most lines of one function or method, its decorators and docstring included
MAX_FUNCTION_LINES = 80
#: most lines of one module
MAX_FILE_LINES = 500

#: functions still over MAX_FUNCTION_LINES: "path::qualified name" -> lines now
ALLOWED_FUNCTIONS = {
    # compiled kernels: still to split
    "wiring_kernel.py::rhs": 122,
    "o2_line_kernel.py::solve": 104,
    "plant/compressor_kernel.py::step": 87,
}
#: modules still over MAX_FILE_LINES: path -> lines now
ALLOWED_FILES = {
    # compiled kernels: still to split
    "properties/kernels.py": 502,
    "wiring_kernel.py": 504,
}


def _functions(tree: ast.Module):
    """``(qualified name, lines)`` of every function and method, nested ones included."""
    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                name = f"{prefix}{child.name}"
                if not isinstance(child, ast.ClassDef):
                    first = min([child.lineno] + [d.lineno for d in child.decorator_list])
                    yield name, child.end_lineno - first + 1
                yield from visit(child, f"{name}.")
            else:
                yield from visit(child, prefix)
    yield from visit(tree, "")


def _sizes() -> tuple[dict[str, int], dict[str, int]]:
    """Lines of every module and of every function over the limits, by the keys of the lists."""
    files, functions = {}, {}
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        text = path.read_text(encoding="utf-8")
        files[rel] = len(text.splitlines())
        for name, n in _functions(ast.parse(text, filename=str(path))):
            functions[f"{rel}::{name}"] = n
    return files, functions


SIZES = _sizes()


def _case(kind: str) -> tuple[dict[str, int], dict[str, int], int]:
    """The sizes, the allow-list and the limit of `kind` ("files" or "functions")."""
    if kind == "files":
        return SIZES[0], ALLOWED_FILES, MAX_FILE_LINES
    return SIZES[1], ALLOWED_FUNCTIONS, MAX_FUNCTION_LINES


@pytest.mark.parametrize("kind", ["files", "functions"])
def test_nothing_new_over_the_limit(kind):
    sizes, allowed, limit = _case(kind)
    over = {k: n for k, n in sizes.items() if n > limit and k not in allowed}
    assert not over, (f"{kind} over {limit} lines (split them into well-named pieces): "
                      + ", ".join(f"{k} ({n})" for k, n in sorted(over.items())))


@pytest.mark.parametrize("kind", ["files", "functions"])
def test_the_allow_list_only_shrinks(kind):
    sizes, allowed, limit = _case(kind)
    grown = {k: (sizes[k], n) for k, n in allowed.items() if k in sizes and sizes[k] > n}
    assert not grown, ("allowed " + kind + " grew (split them instead): "
                       + ", ".join(f"{k} {now} > {n}" for k, (now, n) in sorted(grown.items())))
    done = [k for k in allowed if sizes.get(k, 0) <= limit]
    assert not done, (f"no longer over {limit} lines (or gone): remove from the allow-list in "
                      f"{Path(__file__).name}: " + ", ".join(sorted(done)))
