"""The batch backend of :mod:`amos_gym.envs.physics` (``mujoco.batch.Batch``) against the
live-data one (every row its own ``MjData``): the same bits for every task, on 1 or 2 threads,
and divergence detected per row."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
import pytest

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.envs.core import Rows
from amos_gym.envs.escape import EscapeScenario
from amos_gym.envs.obstacles import ObstaclesScenario
from amos_gym.envs.reflex import ReflexScenario
from amos_gym.envs.rough import RoughScenario
from amos_gym.envs.walk import WalkScenario

R = 3


def _episode(rows: Rows, steps: int, poke=None) -> list[tuple]:
    """Reset every row (seeds 0..R-1), then ``steps`` steps of fixed random actions; rows 0 and
    2 are reset again halfway (a partial reset). ``poke(rows, t)`` runs before each step."""
    idx = np.arange(rows.n)
    rng = np.random.default_rng(7)
    out = [rows.reset(idx, [np.random.default_rng(s) for s in range(rows.n)])]
    for t in range(steps):
        if t == steps // 2:
            part = np.array([0, 2])
            out.append(rows.reset(part, [np.random.default_rng(10 + s) for s in part]))
        if poke is not None:
            poke(rows, t)
        act = rng.uniform(-1, 1, (rows.n, rows.actuation.n))
        out.append(rows.step(idx, act))
    return out


def _same(a, b) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        for u, v in zip(x, y, strict=True):
            if isinstance(u, dict):
                assert u.keys() == v.keys()
                for k in u:
                    np.testing.assert_array_equal(u[k], v[k], err_msg=k)
            else:
                np.testing.assert_array_equal(u, v)


SCENARIOS = {
    "walk": lambda: WalkScenario("wd06"),
    "obstacles": lambda: ObstaclesScenario("wd06"),
    "escape": lambda: EscapeScenario("wd08", start_time_range=(0.05, 0.1)),
    "reflex": lambda: ReflexScenario(
        "wd06", flip_time_range=(0.1, 0.2), hold_time_range=(0.1, 0.2)
    ),
    "rough": lambda: RoughScenario("wd06", terrain="mixed"),
}


@pytest.mark.parametrize("name", list(SCENARIOS))
def test_batch_equals_live_data(name: str) -> None:
    """Resets (whole and partial), the task's scripts (mocap, flips, contacts) and steps give
    the same bits on the batch (1 and 2 threads) as on R live MjData."""
    sc = SCENARIOS[name]()
    live = Rows(sc, R, datas=[mujoco.MjData(Rows(sc, 1).model) for _ in range(R)])
    assert live.physics.batch is None
    ref = _episode(live, 40)
    for threads in (1, 2):
        rows = Rows(sc, R, threads=threads)
        assert rows.physics.batch is not None and rows.physics.batch.nthread == threads
        _same(_episode(rows, 40), ref)
        rows.close()


@pytest.mark.parametrize("how", ["qvel", "nan", "bound"])
def test_divergence_of_one_row(how: str) -> None:
    """A row driven to diverge in the batch (huge qvel: MuJoCo's warning; NaN qpos; a qvel
    below MuJoCo's limit but over ``max_qvel``) is truncated with ``diverged``; its neighbours
    step exactly as without it."""

    def poke(rows: Rows, t: int) -> None:
        if t == 5:
            if how == "qvel":
                rows.physics.field(1, "qvel")[:] = 1e10
            elif how == "nan":
                rows.physics.field(1, "qpos")[0] = np.nan
            else:
                rows.physics.field(1, "qvel")[0] = 5e3

    sc = WalkScenario("wd06")
    ref = _episode(Rows(sc, R), 10)
    got = _episode(Rows(sc, R), 10, poke)
    for t, (a, b) in enumerate(zip(ref, got, strict=True)):
        if len(a) == 2:  # a reset
            continue
        obs, reward, _, truncated, info = b
        step = t - 1 - (t > 6)  # the step's number (one reset before, another halfway)
        assert info["diverged"][1] == truncated[1] == (step == 5)
        assert not info["diverged"][[0, 2]].any()
        for row in (0, 2):
            np.testing.assert_array_equal(obs[row], a[0][row])
            assert reward[row] == a[1][row]
        if step == 5:
            assert np.isfinite(obs).all() and reward[1] == 0.0


def test_live_data_contract() -> None:
    """One row (the single env) or ``datas=``: the live MjData; more rows: copies."""
    sc = WalkScenario("wd06")
    one = Rows(sc, 1)
    assert one.physics.batch is None and one.datas[0] is one.physics.open(0)
    many = Rows(sc, 2)
    many.reset(np.arange(2), [np.random.default_rng(0)] * 2)
    d = many.datas[1]
    np.testing.assert_array_equal(d.qpos, many.physics.field(1, "qpos"))
    d.qpos[:] = 0.0  # a copy: the row is untouched
    assert many.physics.field(1, "qpos").any()


def test_unsorted_subset_of_rows() -> None:
    """A step of some rows, in any order (the batch wants sorted ids): as on live MjData."""
    sc = WalkScenario("wd06")
    live = Rows(sc, R, datas=[mujoco.MjData(Rows(sc, 1).model) for _ in range(R)])
    rows = Rows(sc, R, threads=2)
    rng = np.random.default_rng(3)
    for r in (live, rows):
        r.reset(np.arange(R), [np.random.default_rng(s) for s in range(R)])
    for idx in ([2, 0], [1], [0, 2, 1], [2, 0]):
        act = rng.uniform(-1, 1, (len(idx), rows.actuation.n))
        _same([live.step(np.array(idx), act)], [rows.step(np.array(idx), act)])
