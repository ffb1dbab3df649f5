"""Units a reader can hold: no module of ``src/pushplan`` over 600 lines, no function over 100
(from its ``def`` to its last line, docstring included). A unit that grows past these is split
along the concepts it holds (``docs/architecture.md``)."""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src" / "pushplan"
MODULE_LINES = 600
FUNCTION_LINES = 100


def _modules() -> list[Path]:
    return sorted(SRC.rglob("*.py"))


def _span(node: ast.FunctionDef | ast.AsyncFunctionDef) -> int:
    """A function's lines, from its first decorator (or ``def``) to its last line."""
    first = min([node.lineno] + [d.lineno for d in node.decorator_list])
    return node.end_lineno - first + 1


def test_no_module_over_600_lines():
    long = [f"{p.relative_to(SRC)}: {n} lines" for p in _modules()
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MODULE_LINES]
    assert not long, "\n".join(long)


def test_no_function_over_100_lines():
    long = []
    for p in _modules():
        for node in ast.walk(ast.parse(p.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                if (n := _span(node)) > FUNCTION_LINES:
                    long.append(f"{p.relative_to(SRC)}:{node.lineno} {node.name}: {n} lines")
    assert not long, "\n".join(long)


def test_the_count_sees_a_long_function():
    """The count flags a 102-line function (decorator included) and passes a 100-line one."""
    body = "\n".join(f"    x{i} = {i}" for i in range(99))
    ok = ast.parse(f"def f():\n{body}\n")
    long = ast.parse(f"@decorator\ndef f():\n{body}\n    return 0\n")
    spans = [_span(n) for tree in (ok, long) for n in ast.walk(tree)
             if isinstance(n, ast.FunctionDef)]
    assert spans == [100, 102]
