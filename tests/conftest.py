"""Test configuration: headless rendering through EGL (set before MuJoCo is imported), and a
fixture that executes a notebook the way a reader would."""

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

from tests import REPO


@pytest.fixture
def run_notebook(monkeypatch):
    """Execute a stored notebook (which must be clean) from the repo root; return its code
    cells (with outputs) and all the text it printed. Any cell error fails the test."""
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    monkeypatch.setenv("MUJOCO_GL", "egl")

    def run(path: Path, timeout: int = 300):
        nb = nbformat.read(path, as_version=4)
        code = [c for c in nb.cells if c.cell_type == "code"]
        assert code and all(not c.outputs and c.execution_count is None for c in code)
        client = nbclient.NotebookClient(
            nb, timeout=timeout, kernel_name="python3", resources={"metadata": {"path": str(REPO)}}
        )
        client.execute()  # raises CellExecutionError on any error
        assert not any(o.output_type == "error" for c in code for o in c.outputs)
        return code, "".join(o.get("text", "") for c in code for o in c.outputs)

    return run
