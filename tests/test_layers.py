"""The import layers: no circle among the project's modules, and the core never reaches up.

Every ``import`` counts, at module level or inside a function (a function-level import of a
module that imports back is a circle that only hides until the function runs). A module is a
file of ``amos_gym/`` or ``evolve/``; ``import a.b.c`` and ``from a.b import c`` point at the
deepest module that exists.
"""

from __future__ import annotations

import ast
from pathlib import Path

from tests import REPO

PACKAGES = ("amos_gym", "evolve")
#: The core: what every experiment, evolution and benchmark stands on.
CORE = ("amos_gym.neural", "amos_gym.robots", "amos_gym.envs", "amos_gym.control",
        "amos_gym.rollout")  # fmt: skip
#: What the core must never import (the layers above it).
ABOVE_CORE = ("evolve", "amos_gym.bench")


def modules() -> dict[str, Path]:
    """Module name -> file, for every file of the project's packages."""
    out = {}
    for pkg in PACKAGES:
        for path in sorted((REPO / pkg).rglob("*.py")):
            name = ".".join(path.relative_to(REPO).with_suffix("").parts)
            out[name.removesuffix(".__init__")] = path
    return out


def _targets(mods: dict[str, Path], name: str, node: ast.Import | ast.ImportFrom) -> list[str]:
    """The project modules that ``node`` in module ``name`` imports."""
    if isinstance(node, ast.Import):
        wanted = [a.name for a in node.names]
    else:
        base = node.module or ""
        if node.level:
            parts = name.split(".")
            pkg = parts if mods[name].name == "__init__.py" else parts[:-1]
            pkg = pkg[: len(pkg) - (node.level - 1)]
            base = ".".join(pkg + ([base] if base else []))
        wanted = [f"{base}.{a.name}" if f"{base}.{a.name}" in mods else base for a in node.names]
    out = []
    for w in wanted:
        while w and w not in mods:
            w = w.rpartition(".")[0]
        if w and w != name:
            out.append(w)
    return out


def graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports (anywhere in the file)."""
    mods = modules()
    g: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import | ast.ImportFrom):
                g[name].update(_targets(mods, name, node))
    return g


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return found


def test_the_graph_sees_function_level_and_relative_imports() -> None:
    g = graph()
    assert "amos_gym.rollout" in g["amos_gym.bench.suite"]  # inside functions
    assert "amos_gym.experiments.reactive_report" in g["amos_gym.experiments.reactive"]
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_no_import_cycles() -> None:
    found = cycles(graph())
    assert not found, "import cycles:\n" + "\n".join(" <-> ".join(c) for c in found)


def _within(module: str, packages: tuple[str, ...]) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def test_the_core_never_imports_the_layers_above_it() -> None:
    bad = [
        f"{m} -> {t}"
        for m, targets in graph().items()
        if _within(m, CORE)
        for t in sorted(targets)
        if _within(t, ABOVE_CORE)
    ]
    assert not bad, "the core imports what stands on it:\n" + "\n".join(bad)
