"""bench.stats on hand-made score matrices and records with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.bench import stats

pytest.importorskip("rliable", reason="the benchmark statistics need amos-gym[rl]")


def test_iqm_of_a_known_array() -> None:
    # sorted: -50, 1, 2, 3, 4, 5, 6, 100; the middle half: 2, 3, 4, 5
    assert stats.iqm(np.array([[1.0, 100.0], [2.0, 3.0], [4.0, 5.0], [6.0, -50.0]])) == 3.5
    assert stats.iqm(np.arange(1.0, 9.0).reshape(4, 2)) == 4.5


def test_mean_std_uses_ddof_1() -> None:
    m, s, n = stats.mean_std([1.0, 2.0, 3.0, 4.0, float("nan")])
    assert (m, n) == (2.5, 4)
    assert s == pytest.approx(np.std([1, 2, 3, 4], ddof=1)) and s != np.std([1, 2, 3, 4])
    assert np.isnan(stats.mean_std([5.0])[1])


def test_normalisation_maps_stand_to_0_and_paper_to_1() -> None:
    norm = {"stand": 180.0, "paper": 290.0}
    assert stats.normalise(180.0, norm) == 0.0
    assert stats.normalise(290.0, norm) == 1.0
    assert stats.normalise(345.0, norm) == pytest.approx(1.5)


def test_ci_contains_the_point_and_the_same_seed_gives_the_same_ci() -> None:
    x = np.random.default_rng(1).normal(0.8, 0.2, (5, 3))
    a = stats.iqm_ci(x, reps=300, seed=7)
    b = stats.iqm_ci(x, reps=300, seed=7)
    c = stats.iqm_ci(x, reps=300, seed=8)
    assert a == b and a["ci"] != c["ci"]
    assert a["ci"][0] <= a["iqm"] <= a["ci"][1] and a["ci"][0] < a["ci"][1]
    assert a["iqm"] == pytest.approx(stats.iqm(x))
    one = stats.iqm_ci(x[:1], reps=300)  # one run: no bootstrap
    assert one["ci"] == [one["iqm"], one["iqm"]]


def test_improvement_equals_rliable_and_handles_the_single_paper_run() -> None:
    from rliable import metrics

    rng = np.random.default_rng(2)
    x, y = rng.normal(1, 0.3, (5, 3)), rng.normal(1, 0.3, (4, 3))
    assert stats.improvement(x, y) == pytest.approx(metrics.probability_of_improvement(x, y))
    paper = np.ones((1, 2))
    x = np.array([[0.5, 2.0], [1.5, 2.0], [0.2, 0.9], [1.0, 1.2]])
    # task 0: 1 of 4 above, one tie (0.5); task 1: 3 of 4 above
    assert stats.improvement(x, paper) == pytest.approx((1.5 / 4 + 3 / 4) / 2)
    assert stats.improvement(x, paper) == pytest.approx(
        metrics.probability_of_improvement(x, paper))  # fmt: skip
    e = stats.improvement_ci(x, paper, reps=300, seed=0)
    assert e["ci"][0] <= e["p"] <= e["ci"][1]
    assert stats.improvement_ci(np.full((5, 2), 3.0), paper, reps=100)["ci"] == [1.0, 1.0]


def test_profile_is_the_fraction_above_tau() -> None:
    x = np.array([[0.0, 1.0], [2.0, 3.0]])
    p = stats.profile(x, tau=[-1.0, 0.5, 2.5, 4.0], reps=100)
    assert p["profile"] == [1.0, 0.75, 0.25, 0.0]
    lo, hi = np.array(p["ci"])
    assert np.all(lo <= np.array(p["profile"]) + 1e-12) and np.all(
        np.array(p["profile"]) <= hi + 1e-12
    )


def _rec(task, contender, seed, returns, kind):
    return {"task": task, "contender": contender, "seed": seed, "kind": kind,
            "training": {"env_steps": 10, "wall_time": 1.0, "budget": 10},
            "conditions": {"nominal": {"metrics": {"episode_return": returns}}}}  # fmt: skip


def test_scores_over_the_tasks_a_contender_runs() -> None:
    cfg = {"tasks": {"a": {}, "b": {}}, "train_seeds": [0, 1],
           "contenders": {"stand": {"kind": "stand", "tasks": ["a", "b"]},
                          "paper": {"kind": "paper", "tasks": ["a", "b"]},
                          "cmaes": {"kind": "cmaes", "tasks": ["a"]}}}  # fmt: skip
    recs = [_rec("a", "stand", None, [10.0, 10.0], "stand"),
            _rec("b", "stand", None, [0.0, 0.0], "stand"),
            _rec("a", "paper", None, [20.0, 20.0], "paper"),
            _rec("b", "paper", None, [4.0, 6.0], "paper"),
            _rec("a", "cmaes", 0, [25.0, 25.0], "cmaes"),
            _rec("a", "cmaes", 1, [15.0, 15.0], "cmaes")]  # fmt: skip
    norm = stats.normalisers(cfg, recs)
    assert norm == {"a": {"stand": 10.0, "paper": 20.0}, "b": {"stand": 0.0, "paper": 5.0}}
    sc = stats.scores(cfg, recs, norm)
    assert sc["stand"].values.tolist() == [[0.0, 0.0]]
    assert sc["paper"].values.tolist() == [[1.0, 1.0]]
    assert sc["cmaes"].tasks == ["a"] and not sc["cmaes"].all_tasks
    assert sc["cmaes"].values.tolist() == [[1.5], [0.5]]
    summ = stats.summary(cfg, recs, norm)
    assert summ["b"]["paper"]["over"] == "episodes"
    assert summ["b"]["paper"]["conditions"]["nominal"]["episode_return"]["std"] == pytest.approx(
        np.std([4.0, 6.0], ddof=1))  # fmt: skip
    assert summ["a"]["cmaes"]["conditions"]["nominal"]["episode_return"]["std"] == pytest.approx(
        np.std([25.0, 15.0], ddof=1))  # fmt: skip
