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
    assert {t: (v["stand"], v["paper"]) for t, v in norm.items()} == {
        "a": (10.0, 20.0),
        "b": (0.0, 5.0),
    }
    assert norm["b"]["se"] == pytest.approx(1.0) and norm["a"]["se"] == 0.0
    assert norm["a"]["resolved"] and norm["b"]["resolved"]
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


def _unresolved_case(paper_b: list[float]) -> tuple[dict, list[dict]]:
    """Task ``a`` clear (paper 10 above stand, no spread); on ``b`` the paper's episodes are
    ``paper_b`` against a stand at 0."""
    cfg = {"tasks": {"a": {}, "b": {}}, "train_seeds": [0, 1, 2],
           "contenders": {"stand": {"kind": "stand", "tasks": ["a", "b"]},
                          "paper": {"kind": "paper", "tasks": ["a", "b"]},
                          "walker": {"kind": "paper", "tasks": ["b"]},
                          "cmaes": {"kind": "cmaes", "tasks": ["a", "b"]}}}  # fmt: skip
    recs = [_rec("a", "stand", None, [10.0, 10.0], "stand"),
            _rec("b", "stand", None, [0.0, 0.0, 0.0, 0.0], "stand"),
            _rec("a", "paper", None, [20.0, 20.0], "paper"),
            _rec("b", "paper", None, paper_b, "paper"),
            _rec("b", "walker", None, [500.0, 500.0], "paper")]  # fmt: skip
    for seed, (ra, rb) in enumerate([(25.0, 900.0), (15.0, -300.0), (22.0, 40.0)]):
        recs += [_rec("a", "cmaes", seed, [ra, ra], "cmaes"),
                 _rec("b", "cmaes", seed, [rb, rb], "cmaes")]  # fmt: skip
    return cfg, recs


def test_the_resolution_rule_flips_at_two_standard_errors() -> None:
    """gap > 2 SE, SE = std(ddof 1) / sqrt(n) (here of [m - d, m + d]: d), stand's own in
    quadrature; just above resolves, just below (and at) does not."""
    assert stats.RESOLVE_SE == 2.0
    for mean, want in ((2.02, True), (2.0, False), (1.98, False)):
        _, recs = _unresolved_case([mean - 1.0, mean + 1.0])
        norm = stats.normalisers(_unresolved_case([0.0])[0], recs)["b"]
        assert norm["se"] == pytest.approx(1.0) and norm["gap"] == pytest.approx(mean)
        assert norm["resolved"] is want, mean
    # stand's SE counts: the same gap with a spread stand (SE 1 each: sqrt 2 together)
    cfg, recs = _unresolved_case([1.5, 3.5])  # gap 2.5, paper's SE 1: resolved alone
    assert stats.normalisers(cfg, recs)["b"]["resolved"]
    recs[1] = _rec("b", "stand", None, [-1.0, 1.0], "stand")  # stand's SE 1
    norm = stats.normalisers(cfg, recs)["b"]
    assert norm["se"] == pytest.approx(np.sqrt(2.0)) and norm["gap"] == pytest.approx(2.5)
    assert not norm["resolved"]  # 2.5 < 2 sqrt(2)
    assert stats.resolved(2.5, 1.0) and not stats.resolved(2.5, np.sqrt(2.0))
    assert not stats.resolved(5.0, float("nan"))  # one episode: no SE, nothing resolved


def test_an_unresolved_task_gets_no_score_and_no_aggregate_counts_it() -> None:
    cfg, recs = _unresolved_case([-1.0, 4.0])  # gap 1.5, SE 2.5: barely above stand
    norm = stats.normalisers(cfg, recs)
    assert norm["a"]["resolved"] and not norm["b"]["resolved"]
    assert stats.aggregated(cfg, norm) == ["a"]
    sc = stats.scores(cfg, recs, norm)
    assert sc["cmaes"].tasks == ["a"] and sc["cmaes"].all_tasks
    assert sc["cmaes"].excluded == ["b"] and "b: normaliser not resolved" in sc["cmaes"].missing
    assert "walker" not in sc  # it runs b only
    summ = stats.summary(cfg, recs, norm)
    assert "score" not in summ["b"]["cmaes"]["conditions"]["nominal"]
    assert summ["b"]["walker"]["conditions"]["nominal"]["episode_return"]["mean"] == 500.0
    assert summ["a"]["cmaes"]["conditions"]["nominal"]["score"]["mean"] == pytest.approx(
        np.mean([1.5, 0.5, 1.2]))  # fmt: skip
    res = stats.compute(cfg, recs, reps=100)
    alone = stats.iqm_ci(np.array([[1.5], [0.5], [1.2]]), reps=100)  # task a's scores alone
    assert res["iqm"]["nominal"]["cmaes"] == {**alone, "task_names": ["a"], "all_tasks": True}
    # the probability of improvement is rank-based per task: it needs no normaliser and counts
    # b on raw returns (paper: 20 on a, 1.5 on b; cmaes above it in 2 of 3 runs on each), and
    # walker, which runs b only, gets one too
    poi = res["improvement"]["nominal"]
    assert poi["cmaes"]["task_names"] == ["a", "b"] and poi["walker"]["task_names"] == ["b"]
    assert poi["cmaes"]["p"] == pytest.approx(2 / 3) and poi["walker"]["p"] == 1.0
    assert res["profiles"]["contenders"]["cmaes"]["task_names"] == ["a"]
    assert set(res["per_task"]["nominal"]["b"]) == set() and "b" not in res["per_task_snapshots"]
    n = res["normalisation"]
    assert n["unresolved"] == ["b"] and n["aggregated"] == ["a"] and n["no_aggregate"] == ["walker"]
    assert n["resolve_se"] == stats.RESOLVE_SE and n["tasks"]["b"]["gap"] == pytest.approx(1.5)
    # the same records with b clear: b counts again (the test can fail)
    cfg, recs = _unresolved_case([400.0, 420.0])
    res = stats.compute(cfg, recs, reps=100)
    assert res["iqm"]["nominal"]["cmaes"]["task_names"] == ["a", "b"]
