"""notebooks/04_benchmark.ipynb loads the committed quick results folder and draws its plots."""

from pathlib import Path

from tests import REPO


def test_benchmark_notebook_runs_on_the_committed_results(run_notebook) -> None:
    _, text = run_notebook(REPO / "notebooks" / "04_benchmark.ipynb", timeout=300)
    assert "bench_quick (profile quick)" in text
    assert "| paper |" in text and "### Robustness" in text
    assert "mean change" in text
