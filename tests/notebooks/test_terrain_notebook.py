"""notebooks/05_terrain.ipynb runs the quick terrain sweep and draws its figure."""

from tests import REPO


def test_terrain_notebook_runs_the_quick_sweep(run_notebook) -> None:
    _, text = run_notebook(REPO / "notebooks" / "05_terrain.ipynb", timeout=300)
    assert "profile quick:" in text and "split eval" in text
    assert "| 0 cm | paper |" in text and "| 2 cm | reflexes |" in text
    assert "WD06, paper: " in text and "leg lengths" in text
    assert "WD08, random blocks, progress: reflexes" in text
    assert "figure: 4 panels (robot x kind)" in text
