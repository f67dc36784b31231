"""The ``amos`` command line: documents stay generated, commands write what they promise."""

from __future__ import annotations

from pathlib import Path

import matplotlib.image as mpimg
import numpy as np
import pytest

from amos_gym.cli import main
from amos_gym.commands.params import parameter_table
from amos_gym.neural import ParameterSet

ROOT = Path(__file__).resolve().parent.parent


def test_parameter_doc_is_the_generated_table():
    assert (ROOT / "docs" / "parameters.md").read_text() == parameter_table()


def test_every_parameter_has_a_source_and_reason():
    for p in ParameterSet().specs:
        assert p.source in ("paper", "lineage", "trained", "chosen"), p.name
        assert p.doc, p.name
        assert p.low <= p.default <= p.high, p.name


def test_params_json_roundtrip(tmp_path):
    path = tmp_path / "defaults.json"
    assert main(["params", "--json", str(path)]) == 0
    np.testing.assert_array_equal(ParameterSet.from_json(path).values, ParameterSet().values)


def test_train_np3_command_reproduces_the_shipped_record(tmp_path):
    import json

    from amos_gym.neural.np3_train import shipped_record

    out = tmp_path / "np3.json"
    assert main(["train-np3", "--out", str(out)]) == 0
    assert json.loads(out.read_text())["weights"] == pytest.approx(shipped_record()["weights"])


def test_run_writes_video_and_gait_plot(tmp_path, capsys):
    video, plot = tmp_path / "run.mp4", tmp_path / "run.png"
    args = ["run", "--robot", "wd08", "--pattern", "marching,forward", "--seconds", "2"]
    assert main([*args, "--video", str(video), "--plot", str(plot)]) == 0
    assert video.stat().st_size > 10_000
    img = mpimg.imread(plot)
    assert img.ndim == 3 and img.shape[0] > 400 and img.std() > 0.05
    assert "displacement" in capsys.readouterr().out


def test_run_rejects_unknown_pattern():
    with pytest.raises(ValueError, match="valid patterns"):
        main(["run", "--pattern", "forward,moonwalk", "--seconds", "1"])


def test_demo_writes_figures(tmp_path, capsys):
    assert main(["demo", "--seconds", "3", "--no-video", "--out", str(tmp_path)]) == 0
    for name in ("demo_signals.png", "demo_path.png"):
        assert mpimg.imread(tmp_path / name).std() > 0.02
    assert "signals:" in capsys.readouterr().out
