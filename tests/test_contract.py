"""The robot-controller contract and the import boundaries around it.

``amos_gym.contract`` is the ground: ``amos_gym.neural`` and ``amos_gym.robots`` import it, the
robots never import the neural controllers, and the controllers run with NumPy alone.
"""

from __future__ import annotations

import ast
import subprocess
import sys
import textwrap
from pathlib import Path

import amos_gym
from amos_gym import contract
from amos_gym.neural import SENSOR_NAMES
from amos_gym.robots import WD06, WD08

PKG = Path(amos_gym.__file__).resolve().parent

#: A meta-path finder that makes the named modules (and their submodules) missing.
BLOCKER = """
import sys

class Block:
    def __init__(self, *names):
        self.names = names

    def find_spec(self, fullname, path=None, target=None):
        if any(fullname == n or fullname.startswith(n + ".") for n in self.names):
            raise ModuleNotFoundError(f"No module named {fullname!r} (blocked)", name=fullname)
        return None

sys.meta_path.insert(0, Block(*BLOCKED))
"""


def _run(blocked: tuple[str, ...], body: str) -> subprocess.CompletedProcess:
    code = f"BLOCKED = {blocked!r}\n{BLOCKER}\n{textwrap.dedent(body)}"
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=False
    )


def test_contract_values():
    assert contract.CONTROL_HZ == 25 and contract.CONTROL_DT == 1 / 25
    assert SENSOR_NAMES is contract.SENSOR_NAMES
    assert all(n.removeprefix("IR_") in contract.IR_NAMES for n in SENSOR_NAMES[1:])
    assert WD06.ir_names == WD08.ir_names == contract.IR_NAMES
    assert tuple(leg.name for leg in WD08.legs) == tuple(leg.name for leg in contract.leg_layout(8))
    assert WD06.motor_names == contract.motor_names(6)


def test_neural_runs_without_gymnasium_and_mujoco():
    r = _run(
        ("gymnasium", "mujoco"),
        """
        import numpy as np
        import amos_gym.neural
        from amos_gym.neural import SensorDrivenController
        c = SensorDrivenController(6)
        for _ in range(20):
            m = c.step(np.full(8, 0.3))
        assert m.shape == (1, 18) and np.all(np.abs(m) <= 1.0)
        import amos_gym.robots, amos_gym.contract
        bad = [k for k in sys.modules if k.split(".")[0] in ("gymnasium", "mujoco", "matplotlib")]
        assert not bad, bad
        print("ok")
        """,
    )
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr


def test_other_missing_modules_are_not_swallowed():
    """Only a missing Gymnasium or MuJoCo skips the env registration; anything else (here a
    broken Gymnasium that lacks a submodule) is raised."""
    r = _run(("gymnasium.envs",), "import amos_gym")
    assert r.returncode != 0 and "gymnasium.envs" in r.stderr


def _imports(path: Path) -> set[str]:
    """Every module that ``path`` imports, anywhere in the file (also inside functions)."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            out |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module)
            out |= {f"{node.module}.{a.name}" for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level:
            out.add("<relative>")
    return out


def test_robots_do_not_import_neural():
    # in the source, anywhere (a lazy import inside a function counts)
    for path in sorted((PKG / "robots").glob("*.py")):
        bad = {m for m in _imports(path) if m.startswith("amos_gym.neural") or m == "<relative>"}
        assert not bad, (path.name, bad)
    # and at run time, with amos_gym.neural made unimportable
    r = _run(
        ("gymnasium", "mujoco", "amos_gym.neural"),
        """
        import amos_gym.robots as R
        spec = R.get_robot("wd08")
        assert spec.motor_names[:3] == ("TR1", "CR1", "FR1") and R.make_leg("L4").group == 1
        assert not [k for k in sys.modules if k.startswith("amos_gym.neural")]
        print("ok")
        """,
    )
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stderr


def test_contract_and_neural_import_boundaries():
    assert not {m for m in _imports(PKG / "contract.py") if m.startswith("amos_gym")}
    assert not {m for m in _imports(PKG / "contract.py") if m.split(".")[0] == "numpy"}
    heavy = ("gymnasium", "mujoco", "matplotlib", "amos_gym.envs", "amos_gym.robots")
    for path in sorted((PKG / "neural").glob("*.py")):
        bad = {m for m in _imports(path) if m.split(".")[0] in heavy or m.startswith(heavy)}
        assert not bad, (path.name, bad)
