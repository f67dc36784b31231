"""The paper's reactive behaviours in the loop (Sect. 7, Figs. 21-25), with and without noise.

Fast tests run by default; the full 10-arena x 120 s comparisons are marked ``slow``
(``pytest -m slow tests/experiments/test_reactive.py``). Under the envs' noise model a ray that
sees nothing reads max(N(0, sigma^2), 0), above the paper's NP4 switch-off level: the paper's
NP4, once on, stays on (its knife edge); the ``np4_bias`` preset (a deviation from the paper)
unlocks it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from amos_gym.control import persistence
from amos_gym.envs.sensing import clear_ray_mean_std
from amos_gym.experiments import presets
from amos_gym.experiments import reactive as rx
from amos_gym.experiments import reactive_claims as rc
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.experiments import reactive_scenes as rs
from amos_gym.experiments import signals as sg
from amos_gym.experiments.reactive_escape import ESCAPE_RATIO_TARGET, escape_trial
from amos_gym.experiments.reactive_reflex import POSTURE_TOL, reflex_trial
from amos_gym.neural import ParameterSet
from amos_gym.rollout import run_episode

NOISE = ro.NOISE_LEVEL

# ----------------------------------------------------------------------------- levels, presets


@pytest.fixture(scope="module")
def levels() -> dict[str, ro.SwitchLevels]:
    return {v: ro.switch_levels(presets.variant(v)) for v in presets.VARIANTS}


def test_switch_levels_match_the_paper(levels):
    paper = levels["paper"]
    # Fig. 18f: NP2 on above ~0.49, off below ~0.06
    assert 0.47 <= paper.np2_on <= 0.52
    assert 0.04 <= paper.np2_off <= 0.09
    # NP3 input units are hysteresis elements like NP2 (Fig. 19)
    assert abs(paper.np3_on - paper.np2_on) < 0.01
    assert abs(paper.np3_off - paper.np2_off) < 0.01
    # NP4 switches on near a side mean of 0.49 and has a wide hysteresis (Fig. 20c)
    assert 0.45 <= paper.np4_on <= 0.52
    assert paper.np4_off < 0.1


def test_ablation_keeps_switch_on_levels_without_hysteresis(levels):
    paper, abl = levels["paper"], levels["ablation"]
    assert abs(abl.np3_on - paper.np3_on) < 0.02
    assert abs(abl.np4_on - paper.np4_on) < 0.02
    assert abl.np3_on - abl.np3_off < 0.01
    assert abl.np4_on - abl.np4_off < 0.01
    assert abl.np2_on == paper.np2_on and abl.np2_off == paper.np2_off  # NP1, NP2 untouched
    ps = presets.ablation()
    assert ps["np4.w_self"] == 0.0 and ps["np4.w_mutual"] == 0.0 and ps["np3.hyst_w"] == 0.0


def test_np4_knife_edge_and_the_bias_preset(levels):
    """The paper's NP4 switch-off level lies below the mean reading of a clear, noisy ray; the
    bias preset moves it above, and keeps a hysteresis."""
    floor, _ = clear_ray_mean_std(NOISE)
    paper, biased = levels["paper"], levels["np4_bias"]
    assert paper.np4_off < floor < biased.np4_off < biased.np4_on
    assert biased.np4_on - biased.np4_off > 0.3
    ps = presets.np4_unlocked()
    assert ps["np4.bias"] == presets.NP4_BIAS
    changed = [n for n, a, b in zip(ps.names, ps.values, ParameterSet().values, strict=True)
               if a != b]  # fmt: skip
    assert changed == ["np4.bias"]
    assert ParameterSet()["np4.bias"] == 0.0  # the paper's default is untouched
    with pytest.raises(ValueError, match="unknown variant"):
        presets.variant("nope")


def test_signal_helpers():
    tr = {
        "NP4.o1": [-1, -0.5, 0.5, 0.9, -0.9, 0.2],  # 3 sign changes
        "NP4.o2": [-1, -1, -1, -1, -1, -1],
        "NP3": [0.9, 0.1, 0.2, 0.9, 0.9, 0.9],  # 2 crossings
        "NP3.L2": [0.0] * 6,
        "NP3.R2": [0.0, 1.0, 1.0, 1.0, 1.0, 1.0],
    }
    sw = sg.count_switches(tr)
    assert sw["NP4"] == 3 and sw["NP3"] == 2 and sw["NP3.R2"] == 1
    assert sg.intervals(np.array([0, 1, 1, 0, 1]), 0.5) == [(1, 3), (4, 5)]
    assert sg.intervals(np.array([1.0, 0.2, 0.1]), 0.5, above=False) == [(1, 3)]
    assert sg.first(np.array([0, 0, 1, 1]), 3) == 3 and sg.first(np.zeros(3)) == -1
    assert sg.segments(["a", "a", "b"]) == [("a", 0, 2), ("b", 2, 3)]
    assert ro.np4_held({"NP4.o1": np.array([-1, 1, 1, -1]), "NP4.o2": -np.ones(4)}) == 2 / 3
    assert math.isnan(ro.np4_held({"NP4.o1": -np.ones(3), "NP4.o2": -np.ones(3)}))


# ----------------------------------------------------------------------------- reflex


@pytest.mark.parametrize(("robot", "noise"), [("wd06", 0.0), ("wd08", 0.0), ("wd06", NOISE)])
def test_reflex_posture_latency_hold_and_walk_on(robot, noise):
    r = reflex_trial(robot, seed=0, sensor_noise=noise)
    assert all(r.passed().values()), r
    assert r.max_error_held <= POSTURE_TOL
    # UD -> NP1 -> I1 -> motor: the network's own delay is a few steps
    assert 1 <= r.chain_np1 < r.chain_i1 < r.chain_motor <= 5
    assert r.latency >= r.chain_motor * r.trace.dt - 1e-9  # the servos add to the network delay
    assert r.release_steps >= 1  # NP1 lets go of I1 once upright again
    assert r.speed_before > 2.0
    assert r.displacement_after > 0.2
    assert r.trace.signals["NP1"].shape == (r.trace.steps,)


# ----------------------------------------------------------------------------- escape


@pytest.mark.parametrize(("robot", "noise"), [("wd06", 0.0), ("wd08", 0.0), ("wd06", NOISE)])
def test_escape_speed_up_and_fixed_action_pattern(robot, noise):
    e = escape_trial(robot, seed=0, sensor_noise=noise)
    assert 3.0 < e.normal_speed < 12.0
    assert e.ratio >= ESCAPE_RATIO_TARGET, (e.normal_speed, e.escape_speed)
    assert e.escape_frequency > 2.0 * e.normal_frequency  # NP2 speeds the CPG up (Eqs. 5-7)
    # the stimulus crosses the switch-on level, NP2 switches on, the stimulus drops below the
    # switch-on level, and only later NP2 switches off (the action outlasts it)
    assert e.stimulus_time <= e.np2_on_time < e.stimulus_drop_time < e.np2_off_time
    assert e.persistence >= 0.2
    assert e.reading_at_off <= e.np2_off_level
    t, rp = e.trace.t, sg.ir(e.trace, "RP", taken=True)
    window = (t > e.stimulus_drop_time) & (t < e.np2_off_time)
    assert window.sum() >= 5
    assert np.all(rp[window] < e.np2_on_level)  # the stimulus is below the switch-on level...
    assert np.all(e.trace.signals["NP2"][window] > 0.5)  # ...and fast walking goes on


# ----------------------------------------------------------------------------- scenes


def test_place_obstacles_wrapper_puts_the_obstacle_down_at_its_step():
    env = rs.scene_env(rs.SCENES["side"]["obstacles"], 5, 12)
    from amos_gym.control import SensorDrivenPolicy

    tr = run_episode(env, SensorDrivenPolicy.from_env(env), 0)
    env.close()
    l2 = sg.ir(tr, "L2")  # IR_L2 after each step: the wall is there from step 5 on
    assert tr.steps == 12 and l2[:5].max() < 0.05 and l2[5:].min() > 0.5
    with pytest.raises(ValueError, match="unknown scene"):
        rs.scene_trial("nowhere")


@pytest.fixture(scope="module")
def scenes() -> dict[tuple[str, str, float], rs.SceneResult]:
    runs = [("paper", 0.0), ("paper", NOISE), ("np4_bias", NOISE)]
    return {
        (k, v, nz): rs.scene_trial(k, sensor_noise=nz, variant=v)
        for v, nz in runs
        for k in rs.SCENES
    }


def test_fig23_obstacle_beside_gives_forward_diagonal_right(scenes):
    for nz in (0.0, NOISE):  # NP3 has no knife edge: the same with noise
        m = scenes[("side", "paper", nz)].summary
        assert m["steps"] >= 10
        assert m["IR_L2"] > 0.3
        assert m["I2"] < 0.2 and m["I3"] < 0.2  # NP3 low: lateral walking, to the right
        assert m["lateral_velocity"] < -1.0  # rightwards (+ = left)
        assert m["forward_velocity"] > 1.0
        assert m["returned_forward"] == 1.0


def test_fig24_obstacle_front_left_gives_right_turn(scenes):
    m = scenes[("front_left", "paper", 0.0)].summary
    assert m["steps"] >= 10
    assert m["I5"] > 0.5 and m["I4"] < -0.5
    assert m["yaw_rate"] < -5.0  # clockwise: a right turn
    assert m["released"] == 1.0 and m["off"] < rs.SCENES["front_left"]["steps"]


def test_fig25_wall_head_on_gives_backward_then_turn(scenes):
    m = scenes[("head_on", "paper", 0.0)].summary
    assert m["backward_steps"] >= 5
    assert m["I4_backward"] > 0.5 and m["I5_backward"] > 0.5
    assert m["forward_velocity_backward"] < -1.0
    assert m["turn_steps"] >= 10
    assert abs(m["yaw_rate_turn"]) > 5.0
    assert (m["yaw_rate_turn"] < 0) == (m["turn_right"] > 0.5)
    assert m["released"] == 1.0


def test_under_noise_the_papers_np4_turn_never_ends_and_the_bias_preset_ends_it(scenes):
    for k in ("front_left", "head_on"):
        paper = scenes[(k, "paper", NOISE)]
        # the reaction starts as without noise ...
        claims = rc.scene_claims([paper])
        assert claims[0].holds, claims[0]
        # ... but NP4 stays on to the end of the run: the robot spins in place
        assert paper.summary["released"] == 0.0
        assert paper.summary["off"] == paper.trace.steps
        assert scenes[(k, "np4_bias", NOISE)].summary["released"] == 1.0
    m = scenes[("front_left", "np4_bias", NOISE)].summary
    assert m["steps"] >= 10 and m["yaw_rate"] < -5.0  # still a right turn


def test_scene_claims_without_noise_all_hold(scenes):
    claims = rc.scene_claims([r for (_, v, nz), r in scenes.items() if nz == 0.0])
    assert len(claims) == 5
    assert all(c.holds for c in claims), claims


# ----------------------------------------------------------------------------- obstacles


def test_evaluate_table_equals_run_episode():
    """The arena table (batched evaluate) and run_episode measure the same episode alike."""
    a = ro.arena_table(("np4_bias",), (4,), seconds=30.0, sensor_noise=NOISE)[0]
    b, tr = ro.arena_run(4, "np4_bias", seconds=30.0, sensor_noise=NOISE, shadow=False)
    assert tr.steps == round(30.0 / tr.dt)
    for k in ("stuck_time", "ground_covered", "collision_events", "path_length", "distance"):
        assert getattr(a, k) == getattr(b, k), k


def test_reduced_obstacle_comparison_without_noise():
    runs = ro.arena_table(("paper", "ablation"), (0, 1, 2), seconds=60.0)
    by = {s.variant: s for s in ro.summarise(runs)}
    p, a = by["paper"], by["ablation"]
    assert p.arenas == a.arenas == 3
    assert p.stuck_arenas <= 1
    assert a.stuck_time > 0.0
    assert p.stuck_time <= 0.25 * a.stuck_time
    assert p.ground_covered > a.ground_covered
    for r in runs:
        assert r.path_length > 0.0 and math.isfinite(r.stuck_time)


def test_under_noise_the_papers_np4_locks_and_the_bias_preset_unlocks_it():
    runs = ro.arena_table(("paper", "np4_bias"), (0, 1, 2), seconds=60.0, sensor_noise=NOISE)
    by = {s.variant: s for s in ro.summarise(runs)}
    p, b = by["paper"], by["np4_bias"]
    assert p.stuck_arenas >= 2  # stuck in most arenas: NP4 stays on, the robot spins
    assert b.stuck_arenas < p.stuck_arenas
    assert b.ground_covered > p.ground_covered


def test_noise_locks_np4_and_hysteresis_switches_less_than_thresholds():
    p, _ = ro.arena_run(2, "paper", seconds=60.0, sensor_noise=NOISE)
    b, _ = ro.arena_run(2, "np4_bias", seconds=60.0, sensor_noise=NOISE)
    assert p.np4_held >= rc.LOCK_FRACTION  # once on, the paper's NP4 stays on
    assert b.np4_held < rc.LOCK_FRACTION
    assert b.shadow_switches["NP4"] > 0
    assert b.switches["NP4"] < b.shadow_switches["NP4"]
    assert b.switches["NP3"] < b.shadow_switches["NP3"]
    claims = rc.switch_claims([p, b])
    assert [c.holds for c in claims if c.claim.startswith("NP4 switches off")] == [False, True]


def test_persistent_policy_disabled_equals_paper():
    env = ro.make_obstacle_env("wd06", 8.0, arena_seed=3)
    a = run_episode(env, ro.make_policy(env, "paper"), 3)
    b = run_episode(env, persistence.PersistentTurnPolicy.from_env(env, enabled=False), 3)
    env.close()
    np.testing.assert_array_equal(a.actions, b.actions)
    assert a.steps == b.steps == 200


def test_turn_persistence_escapes_the_gap_trap():
    paper = rs.gap_trial("paper")
    pers = rs.gap_trial("persistent")
    assert paper.stuck  # the paper's NP4 ping-pongs in the gap
    assert paper.np4_switches >= 10
    assert not pers.stuck
    assert pers.distance > 1.0 > paper.distance
    assert pers.turn_locks >= 1
    assert all(c.holds for c in rc.gap_claims([paper, pers]))


# ----------------------------------------------------------------------------- slow


@pytest.fixture(scope="module")
def full_runs() -> list[ro.ArenaRun]:
    return [r for nz in (0.0, NOISE) for r in ro.arena_table(ro.VARIANTS, ro.ARENA_SEEDS,
                                                             sensor_noise=nz)]  # fmt: skip


@pytest.mark.slow
def test_full_obstacle_comparison_without_noise(full_runs):
    by = {(s.variant, s.sensor_noise): s for s in ro.summarise(full_runs)}
    p, a = by[("paper", 0.0)], by[("ablation", 0.0)]
    assert p.arenas == a.arenas == len(ro.ARENA_SEEDS)
    assert p.stuck_arenas <= rc.MAX_STUCK_ARENAS
    assert p.stuck_time <= 0.25 * a.stuck_time
    assert p.ground_covered > a.ground_covered
    assert p.path_length > a.path_length


@pytest.mark.slow
def test_full_obstacle_comparison_under_noise(full_runs):
    by = {(s.variant, s.sensor_noise): s for s in ro.summarise(full_runs)}
    p, b, a = by[("paper", NOISE)], by[("np4_bias", NOISE)], by[("ablation", NOISE)]
    assert p.stuck_arenas > p.arenas // 2  # the knife edge: stuck in most arenas
    assert b.stuck_arenas < p.stuck_arenas and b.stuck_arenas <= b.arenas // 2
    assert b.stuck_time < a.stuck_time and b.ground_covered > a.ground_covered


@pytest.mark.slow
def test_full_noise_switch_counts():
    runs = [ro.arena_run(s, "np4_bias", sensor_noise=NOISE)[0] for s in ro.ARENA_SEEDS]
    s = ro.summarise(runs)[0]
    assert s.np4_switches <= 0.5 * s.shadow_np4_switches
    assert s.np3_switches <= 0.5 * s.shadow_np3_switches


@pytest.mark.slow
def test_full_persistence_does_not_break_avoidance(full_runs):
    runs = [ro.arena_run(s, ro.PERSISTENT)[0] for s in ro.ARENA_SEEDS]
    claims = rc.persistence_claims(runs, full_runs)
    assert len(claims) == 1 and claims[0].holds, claims


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_reflex_and_escape_over_seeds_with_noise(robot):
    for seed in (1, 2):
        r = reflex_trial(robot, seed=seed, sensor_noise=NOISE)
        assert all(r.passed().values()), r
        e = escape_trial(robot, seed=seed, sensor_noise=NOISE)
        assert all(e.passed().values()), e


@pytest.mark.slow
def test_markdown_report_quick():
    from amos_gym.experiments.reactive_report import markdown

    rep = rx.run_all(seeds=(0,), heldout=(100,), seconds=30.0, trial_seeds=(0,))
    text = markdown(rep)
    assert text.startswith("# Reactive behaviours")
    assert "`python -m amos_gym.experiments.reactive --markdown" in text
    assert "| claim | result | numbers |" in text and "Fig. 25" in text
    assert "held-out arenas 100-100" in text
