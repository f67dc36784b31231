"""The documentation site (``mkdocs.yml``): it builds in strict mode when MkDocs is installed
(``pip install -e ".[docs]"``; skipped otherwise), its API pages hold no raw Sphinx roles, the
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


def _rst_roles():
    pytest.importorskip("griffe")
    spec = importlib.util.spec_from_file_location(
        "rst_roles", REPO / "docs" / "_griffe" / "rst_roles.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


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
    for page in ("envs", "neural", "control", "rollout", "bench", "evolve"):
        html = (site / "api" / page / "index.html").read_text()
        assert 'class="doc doc-heading"' in html
        assert not re.search(r":(func|class|mod|meth|data|attr):<code>", html), page
    assert (site / "terrain" / "speed_falls.png").is_file()
    print(f"mkdocs build --strict: {seconds:.1f} s")
