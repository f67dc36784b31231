"""The terrain sweep: the climb criterion, the CI rule of the findings, the results record."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from amos_gym.envs import terrain as tr
from amos_gym.experiments import terrain as T
from amos_gym.experiments import terrain_report as R
from amos_gym.records import write_json
from amos_gym.rollout import Trace
from amos_gym.rollout.trace import STEP_INFO


def _trace(x: np.ndarray, y: float = 0.0, fall_at: int | None = None) -> Trace:
    n = len(x)
    info = {k: np.zeros(n) for k in STEP_INFO}
    if fall_at is not None:
        info["ud"][fall_at:] = 1.0
    return Trace(
        robot="wd06",
        dt=0.04,
        mass=4.2,
        gravity=9.81,
        action_names=(),
        leg_names=(),
        start_position=np.zeros(3),
        start_yaw=0.0,
        position=np.column_stack([x, np.full(n, y), np.full(n, 0.1)]),
        yaw=np.zeros(n),
        reward=np.zeros(n),
        info=info,
        foot_contacts=np.zeros((n, 6)),
        terminated=fall_at is not None or abs(y) > tr.LANE / 2,
    )


def test_climbed_needs_the_trunk_past_the_far_edge_plus_margin_before_a_fall() -> None:
    x = np.linspace(0.0, 1.0, 101)
    edge = 0.5
    assert T.climbed(_trace(x), edge)
    assert not T.climbed(_trace(np.minimum(x, edge + T.CLIMB_MARGIN - 0.01)), edge)
    assert not T.climbed(_trace(x, fall_at=50), edge)  # fell at x = 0.5, before the margin
    assert T.climbed(_trace(x, fall_at=90), edge)  # fell after it had climbed
    assert not T.climbed(_trace(x, y=0.31), edge)  # beside the lane
    assert T.off_track(_trace(x, y=0.31)) and not T.off_track(_trace(x, fall_at=50))


def test_climbed_on_a_real_episode_and_the_obstacle_comes_from_the_terrain() -> None:
    p = T.run_point("wd06", T.Controller("paper"), "obstacle", 0.05, 20.0, T.SEEDS[:1], 0.05)
    terrain = tr.make_terrain("obstacle", T.terrain_id(T.SEEDS[0]), 0.05 * 0.148)
    assert terrain.n == 2 * tr.N_ROWS and T.obstacle_far_edge(terrain) > terrain.start
    assert p["per_seed"]["climbed"] == [1.0]  # the forward gait climbs 0.05 leg lengths
    assert p["per_seed"]["x_position"][0] > T.obstacle_far_edge(terrain) + T.CLIMB_MARGIN


def _point(robot, name, kind, level, speed, ci, falls=(0.0, 0.0, 0.0)):
    return {
        "robot": robot,
        "controller": name,
        "kind": kind,
        "level": level,
        "unit": "m",
        "seeds": [1, 2],
        "progress": {"mean": speed, "ci": list(ci)},
        "speed": {"mean": speed, "ci": list(ci)},
        "failures": {"fraction": falls[0], "ci": list(falls[1:]), "count": 0},
        "falls": {"fraction": falls[0], "ci": list(falls[1:]), "count": 0},
        "stuck_time": 0.0,
        "cost_of_transport": 1.0,
        "off_track": 0.0,
    }


def _results() -> dict:
    pts = [
        _point("wd06", "paper", "blocks", 0.01, 0.05, (0.04, 0.06)),
        _point("wd06", "reflexes", "blocks", 0.01, 0.055, (0.05, 0.07)),  # overlaps
        _point("wd06", "paper", "blocks", 0.02, 0.04, (0.035, 0.045)),
        _point("wd06", "reflexes", "blocks", 0.02, 0.06, (0.05, 0.07)),  # above: help
        _point("wd06", "paper", "blocks", 0.03, 0.04, (0.035, 0.045), (0.0, 0.0, 0.0)),
        _point("wd06", "reflexes", "blocks", 0.03, 0.02, (0.01, 0.03), (0.75, 0.5, 1.0)),
    ]
    return {
        "conditions": {"levels": {"blocks": [0.01, 0.02, 0.03]}},
        "controllers": {"wd06": [{"name": "paper"}, {"name": "reflexes"}]},
        "points": pts,
    }


def test_findings_claim_only_what_non_overlapping_intervals_show() -> None:
    assert R.verdict((0.05, 0.07), (0.04, 0.06)) == "no difference"
    assert R.verdict((0.05, 0.07), (0.035, 0.045)) == "help"
    assert R.verdict((0.01, 0.03), (0.035, 0.045)) == "hurt"
    assert R.verdict((0.5, 1.0), (0.0, 0.0), higher_is_better=False) == "hurt"
    progress, failures = R.findings(_results())
    assert progress == (
        "WD06, random blocks, progress: reflexes help (more progress) at 2 cm: 6.00 [5.00, 7.00] "
        "vs 4.00 [3.50, 4.50] cm/s; hurt (less progress) at 3 cm: 2.00 [1.00, 3.00] vs "
        "4.00 [3.50, 4.50] cm/s; no difference at 1 cm."
    )
    assert failures == (
        "WD06, random blocks, failures: reflexes hurt (more falls and exits) at 3 cm: "
        "0.75 [0.50, 1.00] vs 0.00 [0.00, 0.00]; no difference at 1 cm, 2 cm."
    )


def test_mean_ci_is_seeded_and_contains_the_mean() -> None:
    v = [0.01, 0.03, 0.02, 0.05, 0.04, 0.02, 0.03, 0.06]
    a, b = T.mean_ci(v), T.mean_ci(v)
    assert a == b and a[1] <= a[0] <= a[2] and a[1] < a[2]
    assert T.mean_ci([0.2, 0.2]) == (0.2, 0.2, 0.2)
    assert (
        T.climbable(
            [
                {"level": 0.1, "per_seed": {"climbed": [1.0, 0.0]}},
                {"level": 0.2, "per_seed": {"climbed": [0.0, 0.0]}},
            ]
        )
        == 0.1
    )


def test_a_tiny_sweep_round_trips_through_json_and_renders(tmp_path: Path) -> None:
    tiny = T.Profile("tiny", 2.0, T.SEEDS[:2], {"blocks": (0.02,)}, (0.1,), 2.0, T.SEEDS[:2])
    res = T.run_sweep(tiny, ("wd08",), log=False)
    write_json(tmp_path / "results.json", res)
    back = R.load(tmp_path / "results.json")
    assert back == json.loads(json.dumps(res))
    assert back["format"] == T.FORMAT and back["wall_time"] > 0 and back["started"]
    assert [c["name"] for c in back["controllers"]["wd08"]] == ["paper", "reflexes"]
    assert math.isclose(back["conditions"]["leg_lengths"]["wd08"], 0.121, abs_tol=5e-4)
    text = R.markdown(back, ".")
    assert text.startswith("# Rough terrain") and "`python -m amos_gym.experiments.terrain" in text
    for p in back["points"]:
        assert R.point_row(p) in text
    assert "75%" in text and "85%" in text and "WD08, random blocks, progress: reflexes" in text
    R.speed_falls_figure(back, tmp_path / "f.png")
    assert (tmp_path / "f.png").stat().st_size > 0


def test_controllers_take_extra_env_kwargs_per_controller(tmp_path: Path) -> None:
    extra = T.parse_controller_kwargs(["reflexes:sensor_noise=0.1", "reflexes:x=[1, 2]"])
    assert extra == {"reflexes": {"sensor_noise": 0.1, "x": [1, 2]}}
    paper, refl = T.controllers("wd06", tmp_path, {"reflexes": {"servo_latency": 0.0}})
    assert paper.env_kwargs == {} and paper.reflexes is False
    assert refl.reflexes == "all" and refl.env_kwargs == {
        "drive_backbone": True,
        "servo_latency": 0.0,
    }
    task = T.make_task("wd06", refl, "steps", 0.02, 1.0, 0.0)
    assert task.env_kwargs["terrain_split"] == "eval" and task.env_kwargs["drive_backbone"]
    assert [c.name for c in T.controllers("wd08")] == ["paper", "reflexes"]
