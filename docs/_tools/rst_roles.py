"""A Griffe extension for the docs site: the docstrings' reStructuredText bits as Markdown.

The docstrings are written for reading in the source: Sphinx roles (``:func:`evaluate```,
``:class:`~amos_gym.neural.graph.Network```), double-backtick literals, ``::`` before an
indented literal block and reST simple tables (``====  ====``). Markdown renders double
backticks as code already; this extension turns a role into a code span of its target (the
last dotted part when written with ``~``), a trailing ``::`` into ``:`` (the indented block
after it is then a Markdown code block) and a simple table into a fenced text block, so that
nothing is left half-rendered. Roles become code, not links: a link whose target mkdocstrings
cannot resolve would fail ``mkdocs build --strict``.
"""

from __future__ import annotations

import re
from typing import Any

import griffe

ROLE = re.compile(r":(?:py:)?(?:func|class|mod|data|meth|attr|obj|exc|const)?:`(~?)([^`]+)`")
TABLE_RULE = re.compile(r"^\s*=+( +=+)+\s*$")


def _role(match: re.Match[str]) -> str:
    tilde, target = match.groups()
    target = target.strip()
    if tilde:
        target = target.split(".")[-1]
    return f"`{target}`"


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


def markdown(text: str) -> str:
    text = _tables(text)
    text = ROLE.sub(_role, text)
    return re.sub(r"(\S)::[ \t]*$", r"\1:", text, flags=re.MULTILINE)


def _walk(obj: griffe.Object) -> None:
    if obj.docstring is not None:
        obj.docstring.value = markdown(obj.docstring.value)
    for member in obj.members.values():
        if not member.is_alias:
            _walk(member)


class RstRoles(griffe.Extension):
    """Rewrite every docstring of a package once, when the package is loaded."""

    def on_package(self, *, pkg: griffe.Module, **kwargs: Any) -> None:
        _walk(pkg)
