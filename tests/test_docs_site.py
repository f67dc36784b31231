"""The documentation site (``mkdocs.yml``): it builds in strict mode when MkDocs is installed
(``pip install -e ".[docs]"``; skipped otherwise), its API pages hold no raw Sphinx roles and
list every module of their packages, the env ids page is the generated one, the
getting-started page carries the README's two commands as they are, and the Griffe extension
that turns the docstrings' reST into Markdown does what it says."""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
import time

import pytest

from tests import REPO

README_COMMANDS = re.compile(r"```bash\n(.*?)```", re.DOTALL)


def test_getting_started_has_the_readme_commands() -> None:
    readme = README_COMMANDS.search((REPO / "README.md").read_text())
    assert readme is not None
    page = (REPO / "docs" / "getting-started.md").read_text()
    assert f"```bash\n{readme.group(1)}```" in page


#: API reference page -> package; each page renders every public module of its package.
API_PAGES = {
    "envs": "amos_gym.envs",
    "neural": "amos_gym.neural",
    "control": "amos_gym.control",
    "rollout": "amos_gym.rollout",
    "bench": "amos_gym.bench",
    "export": "amos_gym.export",
    "figures": "amos_gym.figures",
    "evolve": "evolve",
}


def test_api_pages_cover_every_module() -> None:
    """A module added to one of the packages needs its line on the package's API page."""
    for page, package in API_PAGES.items():
        text = (REPO / "docs" / "api" / f"{page}.md").read_text()
        listed = set(re.findall(r"^::: (\S+)", text, flags=re.MULTILINE))
        folder = REPO.joinpath(*package.split("."))
        modules = {package} | {
            f"{package}.{p.stem}" for p in folder.glob("*.py") if not p.stem.startswith("_")
        }
        missing = sorted(modules - listed)
        assert not missing, f"docs/api/{page}.md: add " + ", ".join(f"'::: {m}'" for m in missing)
        assert listed <= modules, f"docs/api/{page}.md lists {sorted(listed - modules)}"


def _tool(name: str):
    spec = importlib.util.spec_from_file_location(name, REPO / "docs" / "_tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_envs_page_is_generated() -> None:
    """docs/envs.md is what ``python docs/_tools/envs_page.py`` writes (ids, classes, steps)."""
    expected = _tool("envs_page").render()
    assert (REPO / "docs" / "envs.md").read_text() == expected, (
        "docs/envs.md is stale: python docs/_tools/envs_page.py"
    )


def _rst_roles():
    pytest.importorskip("griffe")
    return _tool("rst_roles")


def test_rst_roles_become_markdown() -> None:
    md = _rst_roles().markdown
    assert md("see :func:`evaluate` and :class:`~amos_gym.neural.graph.Network`") == (
        "see `evaluate` and `Network`"
    )
    assert md("a :meth:`Hyperparams.vector_wrappers` ``x``") == (
        "a `Hyperparams.vector_wrappers` ``x``"
    )
    assert md("A file (``a.yml``)::\n\n    key: 1") == "A file (``a.yml``):\n\n    key: 1"
    table = "x:\n\n===  ===\nid   n\n===  ===\na    1\n===  ===\n\nafter"
    assert md(table) == (
        "x:\n\n\n```text\n===  ===\nid   n\n===  ===\na    1\n===  ===\n```\n\n\nafter"
    )


def test_rst_roles_link_what_the_site_renders() -> None:
    """A role whose target the site renders becomes an autorefs link; others stay code."""
    griffe = pytest.importorskip("griffe")
    roles = _rst_roles()
    loader = griffe.GriffeLoader(search_paths=[str(REPO)])
    rollout = loader.load("amos_gym")["rollout"]
    assert roles.markdown(":func:`evaluate`", rollout) == (
        "[`evaluate`][amos_gym.rollout.evaluate.evaluate]"
    )
    assert roles.markdown(":class:`~amos_gym.neural.graph.Network`", rollout) == (
        "[`Network`][amos_gym.neural.graph.Network]"
    )
    # amos_gym.contract is not in the API reference; a private name is never rendered
    assert roles.markdown(":mod:`amos_gym.contract`", rollout) == "`amos_gym.contract`"
    assert roles.markdown(":func:`_columns`", rollout["evaluate"]) == "`_columns`"


def test_site_builds_in_strict_mode(tmp_path) -> None:
    for module in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers.python"):
        pytest.importorskip(module)
    path = os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")])
    env = dict(os.environ, PYTHONPATH=path, NO_MKDOCS_2_WARNING="1")
    site = tmp_path / "site"
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )
    seconds = time.perf_counter() - t0
    assert proc.returncode == 0, proc.stderr[-4000:]
    assert "WARNING" not in proc.stderr, proc.stderr[-4000:]
    for page in API_PAGES:
        html = (site / "api" / page / "index.html").read_text()
        assert 'class="doc doc-heading"' in html
        assert not re.search(r":(func|class|mod|meth|data|attr):<code>", html), page
    assert (site / "terrain" / "speed_falls.png").is_file()
    print(f"mkdocs build --strict: {seconds:.1f} s")
