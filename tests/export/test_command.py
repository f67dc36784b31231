"""``amos export``: what it writes, and bad input as one clear error with exit status 2."""

from __future__ import annotations

import json

import pytest

from amos_gym.cli import main
from amos_gym.neural import ParameterSet
from tests.export.helpers import ENS3, SPEED

onnx = pytest.importorskip("onnx")


def test_export_writes_onnx_and_c(tmp_path, capsys):
    model, src = tmp_path / "m.onnx", tmp_path / "m.c"
    argv = ["export", "paper-sensor", "--robot", "wd08", "--reflexes", "legs"]
    assert main([*argv, "--onnx", str(model), "--c", str(src)]) == 0
    assert model.exists() and src.exists() and (tmp_path / "m.h").exists()
    meta = {p.key: p.value for p in onnx.load(str(model)).metadata_props}
    assert meta["robot"] == "wd08" and meta["reflexes"] == "search,elevate"
    assert json.loads(meta["inputs"])[-1] == "FC.L4"
    out = capsys.readouterr().out
    assert "sensor controller of wd08" in out and f"wrote {model}" in out


def test_export_best_files_and_float32(tmp_path):
    assert main(["export", str(ENS3), "--onnx", str(tmp_path / "e.onnx")]) == 0
    path = tmp_path / "s.onnx"
    argv = ["export", str(SPEED), "--pattern", "forward", "--float32", "--onnx", str(path)]
    assert main(argv) == 0
    model = onnx.load(str(path))
    meta = {p.key: p.value for p in model.metadata_props}
    assert meta["dtype"] == "float32" and meta["controller"] == "locomotion"
    assert json.loads(meta["inputs"]) == ["NP2"]
    assert model.graph.input[0].type.tensor_type.elem_type == onnx.TensorProto.FLOAT


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["nope", "--onnx", "x.onnx"], "neither 'paper' nor 'paper-sensor' nor a file"),
        (["paper-sensor"], "nothing to write"),
        (["paper-sensor", "--pattern", "forward", "--onnx", "x.onnx"], "sensor-driven one"),
        (["paper", "--pattern", "sideways", "--onnx", "x.onnx"], "unknown walking pattern"),
        (["paper", "--pattern", "forward,lar", "--onnx", "x.onnx"], "one pattern"),
        (["paper-sensor", "--robot", "wd07", "--onnx", "x.onnx"], "unknown robot 'wd07'"),
        (
            ["paper-sensor", "--robot", "wd08", "--reflexes", "backbone", "--onnx", "x.onnx"],
            "only AMOS-WD06",
        ),
        (["paper-sensor", "--c", "x.txt"], "must end with .c"),
        (["paper-sensor", "--controller", "locomotion", "--onnx", "x.onnx"], "contradicts"),
        (["paper", "--ctr-reach", "3", "--onnx", "x.onnx"], "ctr_reach"),
        (["PARAMS", "--onnx", "x.onnx"], "give --controller"),
        (["BAD", "--controller", "sensor", "--onnx", "x.onnx"], "not an amos-gym/params-v1"),
        (["paper-sensor", "--onnx", "NODIR/x.onnx"], "cannot write"),
    ],
)
def test_bad_input_exits_2_naming_it(argv, message, tmp_path, capsys):
    ParameterSet().to_json(tmp_path / "p.json")
    (tmp_path / "bad.json").write_text('{"a": 1}')
    subst = {"PARAMS": str(tmp_path / "p.json"), "BAD": str(tmp_path / "bad.json")}
    argv = [subst.get(a, a).replace("NODIR", str(tmp_path / "no" / "dir")) for a in argv]
    argv = [str(tmp_path / a) if a in ("x.onnx", "x.txt") else a for a in argv]
    with pytest.raises(SystemExit) as e:
        main(["export", *argv])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert message in err, err
