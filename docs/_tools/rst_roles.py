"""A Griffe extension for the docs site: the docstrings' reStructuredText bits as Markdown.

The docstrings are written for reading in the source: Sphinx roles (``:func:`evaluate```,
``:class:`~amos_gym.neural.graph.Network```), double-backtick literals, ``::`` before an
indented literal block and reST simple tables (``====  ====``). Markdown renders double
backticks as code already; this extension turns

- a role into a link to the object's entry in the API reference when the target resolves to an
  object that the site renders (``[`Network`][amos_gym.neural.graph.Network]``), else into a
  code span of the target: a link that mkdocstrings cannot resolve would fail
  ``mkdocs build --strict``, so only what is sure to be rendered is linked;
- a trailing ``::`` into ``:`` (the indented block after it is then a Markdown code block);
- a simple table into a fenced text block,

so that nothing is left half-rendered. Names are resolved as Sphinx does for the common cases:
absolute (``amos_gym.rollout.evaluate``), relative to the module's package (``.config``), or a
name in the enclosing class or module (``evaluate``); ``~`` shows only the last part.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(func|class|mod|data|meth|attr|obj|exc|const):`(~?)([^`]+)`")
TABLE_RULE = re.compile(r"^\s*=+( +=+)+\s*$")

#: The packages of the API reference (docs/api/*.md renders every public module of each).
DOCUMENTED = (
    "amos_gym.envs",
    "amos_gym.neural",
    "amos_gym.control",
    "amos_gym.rollout",
    "amos_gym.bench",
    "amos_gym.export",
    "amos_gym.figures",
    "evolve",
)
#: Members of a package's ``__init__`` that its page renders (the others show no members).
PACKAGE_MEMBERS = {
    "amos_gym.envs": {"TASKS", "ROBOTS", "env_ids", "register_envs"},
}
#: Modules whose page shows members without a docstring too (``show_if_no_docstring``).
SHOW_UNDOCUMENTED = {"amos_gym.envs.vector"}


def _lookup(collection: Any, path: str) -> griffe.Object | None:
    try:
        found = collection.get_member(path)
        return found.final_target if found.is_alias else found
    except Exception:  # KeyError, alias resolution errors, ...: not resolvable
        return None


def _rendered(obj: griffe.Object) -> bool:
    """Whether the site has an entry (an autorefs anchor) for ``obj``."""
    path = obj.path
    if not any(path == p or path.startswith(p + ".") for p in DOCUMENTED):
        return False
    if any(part.startswith("_") for part in path.split(".")):
        return False
    if obj.is_module:
        return True
    parent = obj.parent
    if parent is None:
        return False
    if parent.is_module and parent.is_init_module:
        return obj.name in PACKAGE_MEMBERS.get(parent.path, set())
    if obj.docstring is None and obj.module.path not in SHOW_UNDOCUMENTED:
        return False
    return parent.is_module or _rendered(parent)


def _resolve(context: griffe.Object, target: str) -> griffe.Object | None:
    collection = context.modules_collection
    module = context if context.is_module else context.module
    package = module if module.is_init_module else module.parent
    candidates = []
    if target.startswith("."):
        if package is not None:
            candidates.append(package.path + target)
        candidates.append(module.path + target)
    else:
        scope: griffe.Object | None = context
        while scope is not None:
            candidates.append(f"{scope.path}.{target}")
            scope = scope.parent
        candidates.append(target)
    for path in candidates:
        found = _lookup(collection, path)
        if found is not None:
            return found
    return None


def markdown(text: str, context: griffe.Object | None = None) -> str:
    text = _tables(text)

    def role(match: re.Match[str]) -> str:
        kind, tilde, target = match.groups()
        target = target.strip()
        shown = target.split(".")[-1] if tilde else target.lstrip(".")
        found = _resolve(context, target) if context is not None else None
        name = target.split(".")[-1]
        if found is not None and found.is_module and kind != "mod" and name in found.members:
            # a package's submodule shadows the function it re-exports (rollout.evaluate)
            found = _lookup(found.modules_collection, f"{found.path}.{name}")
        if found is not None and _rendered(found):
            return f"[`{shown}`][{found.path}]"
        return f"`{shown}`"

    text = ROLE.sub(role, text)
    return re.sub(r"(\S)::[ \t]*$", r"\1:", text, flags=re.MULTILINE)


def _tables(text: str) -> str:
    """Fence every reST simple table (top rule, header rule, bottom rule) as a text block."""
    lines = text.split("\n")
    out: list[str] = []
    i = 0
    while i < len(lines):
        if TABLE_RULE.match(lines[i]):
            rules = [j for j in range(i, len(lines)) if TABLE_RULE.match(lines[j])]
            if len(rules) >= 3:
                end = rules[2]
                indent = lines[i][: len(lines[i]) - len(lines[i].lstrip())]
                out += ["", f"{indent}```text", *lines[i : end + 1], f"{indent}```", ""]
                i = end + 1
                continue
        out.append(lines[i])
        i += 1
    return "\n".join(out)


def _walk(obj: griffe.Object) -> None:
    if obj.docstring is not None:
        obj.docstring.value = markdown(obj.docstring.value, obj)
    for member in obj.members.values():
        if not member.is_alias:
            _walk(member)


class RstRoles(griffe.Extension):
    """Rewrite every docstring of the documented packages once, with all of them loaded (so
    that a role in ``amos_gym`` can link into ``evolve`` and back)."""

    def __init__(self) -> None:
        self.done: set[str] = set()

    def on_package(self, *, pkg: griffe.Module, loader: griffe.GriffeLoader, **kwargs: Any) -> None:
        tops = {p.split(".")[0] for p in DOCUMENTED}
        if pkg.name not in tops:
            return
        for name in sorted(tops - set(loader.modules_collection.members)):
            loader.load(name)  # fires on_package for it (and walks it there)
        if pkg.name not in self.done:
            self.done.add(pkg.name)
            _walk(pkg)
