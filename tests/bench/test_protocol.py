"""The benchmark's protocol as the shipped configs set it: the field's budgets, snapshots,
disjoint seeds, held-out episodes that differ, the randomized condition and long obstacle
episodes (config level: nothing trains here)."""

from __future__ import annotations

import math

import numpy as np

import amos_gym  # noqa: F401
from amos_gym.bench import zoo
from amos_gym.bench.conditions import RANDOMIZED_CONDITION, conditions
from amos_gym.bench.config import load_config
from amos_gym.bench.contenders import KINDS, SEED_STRIDE, Evolution, env_seeds
from amos_gym.bench.suite import Job, eval_task, heldout, jobs, start_options
from tests import REPO

FULL = load_config(REPO / "configs" / "bench.yaml")
QUICK = load_config(REPO / "configs" / "bench_quick.yaml")
WD06 = ("wd06_walk", "wd06_obstacles", "wd06_rough")


def test_full_profile_budgets_and_snapshots() -> None:
    c = FULL["contenders"]
    assert len(FULL["train_seeds"]) >= 5
    assert FULL["snapshots"] == [100_000, 300_000, 1_000_000]
    for name in ("ppo", "cmaes"):  # the learning-curve study
        assert {t: c[name]["budgets"][t] for t in WD06} == dict.fromkeys(WD06, 1_000_000)
    for name, spec in c.items():
        if KINDS[spec["kind"]].trains and spec["kind"] != "sac":
            assert min(spec["budgets"].values()) >= 300_000, name
    sac = c["sac"]
    assert sac["tasks"] == ["wd06_walk"] and sac["budgets"]["wd06_walk"] >= 100_000
    hp = zoo.load(REPO / "configs" / sac["hyperparams"].removeprefix("configs/"), "sac",
                  "AmosWD06-v1")  # fmt: skip
    per_step = hp.kwargs["gradient_steps"] / (hp.kwargs["train_freq"] * hp.n_envs)
    assert per_step == 1.0  # one gradient step per env step


def test_every_contender_and_task_in_the_quick_profile() -> None:
    assert set(QUICK["tasks"]) == set(FULL["tasks"])
    assert set(QUICK["contenders"]) == set(FULL["contenders"])
    done = {(j.task, j.contender) for j in jobs(QUICK)}
    for name, spec in QUICK["contenders"].items():
        assert {(t, name) for t in spec["tasks"]} <= done


def test_env_seeds_are_disjoint_across_runs_and_from_the_heldout_ones() -> None:
    ev = FULL["evaluation"]
    heldout_seeds = set(range(ev["seed"], ev["seed"] + ev["episodes"]))
    ranges = [env_seeds(s) for s in FULL["train_seeds"]]
    for i, a in enumerate(ranges):
        assert a.start >= SEED_STRIDE > max(heldout_seeds)
        for b in ranges[i + 1 :]:
            assert a.stop <= b.start or b.stop <= a.start
    # evolution: every training and per-generation check seed in its own range
    kind = KINDS["cmaes"]
    assert isinstance(kind, Evolution)
    for s in FULL["train_seeds"]:
        cfg = kind.config(FULL, Job("wd06_walk", "cmaes", s), 250)
        used = cfg["evaluation"]["seeds"] + cfg["evaluation"]["heldout_seeds"]
        assert all(x in env_seeds(s) for x in used) and not set(used) & heldout_seeds
    # RL: rows seeded env_seed + 10_000 * segment + i stay inside the range
    assert 99 * 10_000 + 64 < SEED_STRIDE  # up to 99 resumed segments of 64 rows


def test_walking_episodes_start_at_seeded_headings_and_phases() -> None:
    job = Job("wd06_walk", "paper", None)
    task = eval_task(FULL, job, {}, FULL["tasks"]["wd06_walk"]["eval_seconds"])
    seeds, opts, phases = heldout(FULL, task)
    assert phases == seeds and len(opts) == len(seeds)
    headings = [o["heading"] for o in opts]
    assert len(set(headings)) == len(headings)
    assert all(-math.pi <= h < math.pi for h in headings)
    assert all(max(abs(v) for v in o["position"]) <= FULL["evaluation"]["position"] for o in opts)
    assert start_options(seeds[0], 0.5) == opts[0]  # a pure function of the seed
    obstacles = eval_task(FULL, Job("wd06_obstacles", "paper", None), {}, 120.0)
    _, arenas, _ = heldout(FULL, obstacles)
    assert [a["arena_seed"] for a in arenas] == list(range(20_000, 20_010))


def test_randomized_condition_and_long_obstacle_episodes() -> None:
    t = FULL["tasks"]["wd06_obstacles"]
    assert t["seconds"] >= 60 and t["eval_seconds"] >= 120
    grid = conditions(t["env_kwargs"], FULL["conditions"], FULL["randomized"])
    r = grid[RANDOMIZED_CONDITION]["randomize"]
    assert {"friction", "trunk_mass", "leg_mass", "servo_gain", "servo_force"} <= set(r)
    assert all(lo < hi for lo, hi in r.values())
    rough = FULL["tasks"]["wd06_rough"]
    assert rough["eval_kwargs"] == {"terrain_split": "eval"}
    assert np.isclose(rough["env_kwargs"]["terrain_height"], 0.02)
