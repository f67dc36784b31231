"""The ``amos`` command line: documents stay generated, commands write what they promise."""

from __future__ import annotations

import matplotlib.image as mpimg
import numpy as np
import pytest

from amos_gym.cli import main
from amos_gym.commands.params import SOURCES, parameter_table
from amos_gym.neural import ParameterSet
from tests import REPO


def test_parameter_doc_is_the_generated_table():
    assert (REPO / "docs" / "parameters.md").read_text() == parameter_table()


def test_every_parameter_has_a_source_and_reason():
    for p in ParameterSet().specs:
        assert p.source in SOURCES, p.name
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


BAD_ARGS = [
    (["run", "--seconds", "-5"], "--seconds", "must be > 0"),
    (["run", "--seconds", "0"], "--seconds", "must be > 0"),
    (["run", "--seconds", "0.001"], "--seconds", "control step"),
    (["run", "--seconds", "nan"], "--seconds", "finite"),
    (["run", "--pattern", "forward,moonwalk", "--seconds", "1"], "--pattern", "valid patterns"),
    (["run", "--robot", "wd99"], "--robot", "valid robots: wd06, wd08"),
    (["run", "--leg", "Z9"], "--leg", "valid legs"),
    (["run", "--robot", "wd06", "--leg", "L4"], "--leg", "not a leg of wd06"),
    (["run", "--seed", "-1"], "--seed", "must be >= 0"),
    (["run", "--pattern", "lar,lal", "--seconds", "0.04"], "--seconds", "per pattern"),
    (["demo", "--seconds", "0"], "--seconds", "must be > 0"),
    (["demo", "--arena", "-1"], "--arena", "must be >= 0"),
    (["demo", "--robot", "wd07"], "--robot", "valid robots"),
    (["demo", "--sensor-noise", "-0.1"], "--sensor-noise", "must be >= 0"),
    (["table", "--seconds", "-1"], "--seconds", "must be > 0"),
    (["table", "--settle", "-1"], "--settle", "must be >= 0"),
    (["table", "--plane-grid", "1"], "--plane-grid", "must be >= 2"),
    (["table", "--robot", "x"], "--robot", "valid robots"),
    (["train-np3", "--epochs", "0"], "--epochs", "must be > 0"),
    (["train-np3", "--lr", "-0.7"], "--lr", "must be > 0"),
    (["train-np3", "--lr", "fast"], "--lr", "must be a number"),
    (["train-np3", "--seed", "-3"], "--seed", "must be >= 0"),
    (["params", "--json", "a.json", "--markdown"], "--markdown", "not allowed"),
    (["evolve", "--workers", "0"], "--workers", "must be > 0"),
    (["evolve", "--seed", "-1"], "--seed", "must be >= 0"),
    (["evolve", "--backend", "cluster"], "--backend", "invalid choice"),
    (["run", "--params", "no-such-file.json"], "--params", "No such file"),
]


@pytest.mark.parametrize(
    ("argv", "arg", "reason"), BAD_ARGS, ids=[" ".join(a) for a, *_ in BAD_ARGS]
)
def test_bad_argument_is_a_one_line_error_with_status_2(argv, arg, reason, capsys):
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    errors = [line for line in captured.err.splitlines() if "error:" in line]
    assert len(errors) == 1, captured.err
    assert errors[0].startswith(f"amos {argv[0]}: error: ")
    assert arg in errors[0] and reason in errors[0], errors[0]
    assert "Traceback" not in captured.err


def test_run_help_lists_choices_and_defaults(capsys):
    from amos_gym.neural.patterns import PATTERNS

    with pytest.raises(SystemExit) as exc:
        main(["run", "--help"])
    assert exc.value.code == 0
    out = " ".join(capsys.readouterr().out.split())  # undo the help's line wrapping
    for name in PATTERNS:
        assert name in out, name
    assert "wd06, wd08" in out and "L4" in out
    assert "(default: forward)" in out and "(default: 20.0)" in out
    assert "--seconds SECONDS simulated seconds" in out


def test_every_command_help_shows_defaults(capsys):
    for command in ("run", "demo", "table", "figures", "params", "train-np3", "evolve"):
        with pytest.raises(SystemExit):
            main([command, "--help"])
        assert "(default:" in capsys.readouterr().out, command


def test_train_np3_says_how_many_passes_it_trained(capsys):
    assert main(["train-np3", "--epochs", "50"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("passes: 50 requested, ") and "trained" in first
    with pytest.raises(SystemExit):
        main(["train-np3", "--help"])
    assert "until it is" in " ".join(capsys.readouterr().out.split())


def test_demo_writes_figures(tmp_path, capsys):
    assert main(["demo", "--seconds", "3", "--no-video", "--out", str(tmp_path)]) == 0
    for name in ("demo_signals.png", "demo_path.png"):
        assert mpimg.imread(tmp_path / name).std() > 0.02
    assert "signals:" in capsys.readouterr().out
