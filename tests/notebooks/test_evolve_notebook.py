"""notebooks/03_evolution.ipynb runs a tiny evolution from a config and plots its progress."""

from pathlib import Path

from tests import REPO


def test_evolution_notebook_runs(run_notebook) -> None:
    _, text = run_notebook(REPO / "notebooks" / "03_evolution.ipynb", timeout=300)
    assert "best fitness (forward velocity, m/s)" in text
    assert "cpg.w11: paper +1.500" in text
