"""The import graph of ``src/pushplan``: layers that only point down, and no cycles.

Read with :mod:`ast` alone (nothing of pushplan is imported): every ``import`` and
``from ... import`` anywhere in a file counts, inside functions and ``if TYPE_CHECKING:``
blocks too. An import of a package (``pushplan.sim``) is an edge to its ``__init__``; a
package ``__init__`` importing its own submodules is an edge like any other. The layers are
those of ``docs/architecture.md``.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

SRC = Path(__file__).resolve().parent.parent / "src"

#: The layer of each module of pushplan, lowest first (names relative to the package; ``""``
#: is the package façade, ``"sim.*"`` every module of the package ``sim`` but its
#: ``__init__``). A module may import only from its own layer or a lower one.
LAYERS: dict[int, tuple[str, ...]] = {
    0: ("errors", "geometry", "polygon", "roots", "_serialize", "output", "progress",
        "_version", "_display", "reference"),
    1: ("corner", "tool", "part", "io", "cad", "cad.*"),
    2: ("mechanics", "mechanics.*"),
    3: ("planning", "plan_result", "push_distance", "placement", "capture_set", "plan_io",
        "plan_candidate", "rest_rotation"),
    4: ("path", "path.*"),
    5: ("sim", "sim.*"),
    6: ("plotting", "plotting.*", "report", "figures", "explore", "explore.*", "design",
        "design.*", "sweep", "sweep.*"),
    7: ("cli", "cli.*", "__main__", ""),
}


def module_name(path: Path, src: Path) -> str:
    """``src/pushplan/sim/scene.py`` -> ``pushplan.sim.scene``; a package's ``__init__.py``
    -> the package."""
    parts = list(path.relative_to(src).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _targets(node: ast.Import | ast.ImportFrom, module: str, is_package: bool,
             modules: set[str]) -> Iterator[str]:
    """The modules that one import statement loads (absolute names, any package)."""
    if isinstance(node, ast.Import):
        yield from (alias.name for alias in node.names)
        return
    if node.level:
        package = module.split(".") if is_package else module.split(".")[:-1]
        base_parts = package[:len(package) - node.level + 1]
        base = ".".join(base_parts + ([node.module] if node.module else []))
    else:
        base = node.module or ""
    owner = False
    for alias in node.names:
        sub = f"{base}.{alias.name}"
        if sub in modules:  # ``from pkg import submodule``
            yield sub
        else:  # a name defined in ``base`` (its ``__init__`` if a package)
            owner = True
    if owner:
        yield base


def import_graph(src: Path, package: str) -> dict[str, list[tuple[int, str]]]:
    """For each module of ``package`` under ``src``, its imports of the package's modules as
    (line, imported module); imports of other packages are left out."""
    files = {module_name(p, src): p for p in sorted((src / package).rglob("*.py"))}
    modules = set(files)
    graph: dict[str, list[tuple[int, str]]] = {}
    for module, path in files.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        is_package = path.name == "__init__.py"
        edges = graph.setdefault(module, [])
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                for target in _targets(node, module, is_package, modules):
                    if target == package or target.startswith(package + "."):
                        edges.append((node.lineno, target))
        edges.sort()
    return graph


def layer_of(module: str, package: str, layers: dict[int, tuple[str, ...]]) -> int | None:
    """The layer of ``module`` in the table, None if it has none."""
    name = module[len(package) + 1:] if module != package else ""
    for layer, names in layers.items():
        for entry in names:
            if entry == name or (entry.endswith(".*") and name.startswith(entry[:-1])):
                return layer
    return None


def layer_problems(graph: dict[str, list[tuple[int, str]]], package: str,
                   layers: dict[int, tuple[str, ...]]) -> list[str]:
    """Each module without a layer, each import of an unknown module and each upward
    import, one line each."""
    out = []
    for module in sorted(graph):
        if layer_of(module, package, layers) is None:
            out.append(f"{module}: no layer; add it to LAYERS in tests/test_import_graph.py "
                       "and to docs/architecture.md")
    for module in sorted(graph):
        own = layer_of(module, package, layers)
        for line, target in graph[module]:
            if target not in graph:
                out.append(f"{module}, line {line}: imports {target}, which is no module")
                continue
            theirs = layer_of(target, package, layers)
            if own is not None and theirs is not None and theirs > own:
                out.append(f"{module} (layer {own}), line {line}: imports {target} "
                           f"(layer {theirs}), upward")
    return out


def cycles(graph: dict[str, list[tuple[int, str]]]) -> list[list[str]]:
    """The import cycles: each strongly connected component of more than one module, and
    each module that imports itself (Tarjan's algorithm), as sorted module lists."""
    succ = {m: sorted({t for _, t in edges if t in graph}) for m, edges in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in succ[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in succ[v]:
                found.append(sorted(component))

    for v in sorted(succ):
        if v not in index:
            visit(v)
    return sorted(found)


def _cycle_lines(graph: dict[str, list[tuple[int, str]]]) -> list[str]:
    out = []
    for component in cycles(graph):
        members = set(component)
        edges = [f"{m}:{line} -> {t}" for m in component for line, t in graph[m]
                 if t in members]
        out.append("cycle of " + ", ".join(component) + " (" + "; ".join(edges) + ")")
    return out


def test_every_import_points_down():
    graph = import_graph(SRC, "pushplan")
    assert len(graph) > 40, sorted(graph)  # the walk found the package
    problems = layer_problems(graph, "pushplan", LAYERS)
    assert not problems, "\n".join(problems)


def test_the_import_graph_has_no_cycle():
    lines = _cycle_lines(import_graph(SRC, "pushplan"))
    assert not lines, "\n".join(lines)


def test_the_check_finds_upward_imports_cycles_and_modules_without_a_layer(tmp_path):
    # A package of four modules: ``low`` imports ``high`` inside a function (upward, and the
    # cycle low -> high -> low), ``high`` imports ``low`` under TYPE_CHECKING, the
    # ``__init__`` imports ``low`` and ``high`` (down), and ``new`` has no layer.
    pkg = tmp_path / "fake"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("from . import low\nfrom .sub import high\n")
    (pkg / "low.py").write_text("def f():\n    from .sub.high import g\n    return g\n")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "sub" / "high.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .. import low\n"
        "def g():\n    return 1\n")
    (pkg / "new.py").write_text("import fake.low\nimport os\n")
    layers = {0: ("low",), 1: ("sub", "sub.*"), 2: ("",)}
    graph = import_graph(tmp_path, "fake")
    assert graph == {"fake": [(1, "fake.low"), (2, "fake.sub.high")],
                     "fake.low": [(2, "fake.sub.high")],
                     "fake.new": [(1, "fake.low")],
                     "fake.sub": [],
                     "fake.sub.high": [(3, "fake.low")]}
    problems = layer_problems(graph, "fake", layers)
    assert problems == [
        "fake.new: no layer; add it to LAYERS in tests/test_import_graph.py and to "
        "docs/architecture.md",
        "fake.low (layer 0), line 2: imports fake.sub.high (layer 1), upward"]
    assert cycles(graph) == [["fake.low", "fake.sub.high"]]
    # A name taken from the façade is an edge to it; a module importing itself is a cycle.
    (pkg / "new.py").write_text("from . import VERSION\nfrom .new import x\nx = 1\n")
    (pkg / "__init__.py").write_text("VERSION = 1\n")
    graph = import_graph(tmp_path, "fake")
    assert graph["fake.new"] == [(1, "fake"), (2, "fake.new")]
    assert ["fake.new"] in cycles(graph)
    layers = {0: ("low", "new"), 1: ("sub", "sub.*"), 2: ("",)}
    assert "fake.new (layer 0), line 1: imports fake (layer 2), upward" in \
        layer_problems(graph, "fake", layers)
