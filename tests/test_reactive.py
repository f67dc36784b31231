"""The paper's reactive behaviours in the loop (Sect. 7, Figs. 21-25).

Fast tests run by default (about a minute on 2 cores); the full 10-arena x 120 s comparisons are
marked ``slow`` (``pytest -m slow tests/test_reactive.py``).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from amos_gym.control import persistence
from amos_gym.experiments import reactive as rx
from amos_gym.experiments import reactive_obstacles as ro

# ----------------------------------------------------------------------------- levels


@pytest.fixture(scope="module")
def levels() -> tuple[ro.SwitchLevels, ro.SwitchLevels]:
    return ro.switch_levels(), ro.switch_levels(ro.threshold_ablation())


def test_switch_levels_match_the_paper(levels):
    paper, _ = levels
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
    paper, abl = levels
    assert abs(abl.np3_on - paper.np3_on) < 0.02
    assert abs(abl.np4_on - paper.np4_on) < 0.02
    assert abl.np3_on - abl.np3_off < 0.01
    assert abl.np4_on - abl.np4_off < 0.01
    # NP1 and NP2 are untouched
    assert abl.np2_on == paper.np2_on and abl.np2_off == paper.np2_off
    ps = ro.threshold_ablation()
    assert ps["np4.w_self"] == 0.0 and ps["np4.w_mutual"] == 0.0 and ps["np3.hyst_w"] == 0.0


def test_count_switches_counts_sign_changes_and_crossings():
    tr = {
        "NP4.o1": [-1, -0.5, 0.5, 0.9, -0.9, 0.2],  # 3 sign changes
        "NP4.o2": [-1, -1, -1, -1, -1, -1],
        "NP3": [0.9, 0.1, 0.2, 0.9, 0.9, 0.9],  # 2 crossings
        "NP3.L2": [0.0] * 6,
        "NP3.R2": [0.0, 1.0, 1.0, 1.0, 1.0, 1.0],
    }
    sw = ro.count_switches(tr)
    assert sw["NP4"] == 3 and sw["NP3"] == 2 and sw["NP3.R2"] == 1


# ----------------------------------------------------------------------------- reflex


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_reflex_posture_latency_hold_and_walk_on(robot):
    r = rx.reflex_trial(robot, seed=0)
    assert r.latency <= 1.0, r
    assert r.hold_after_reached >= 0.99
    assert r.max_error_held <= rx.POSTURE_TOL
    assert r.speed_upside < 1.0  # it stands still in the posture (Sect. 7.1)
    # UD -> NP1 -> I1 -> motor: the network's own delay is a few steps
    assert 1 <= r.chain_np1 < r.chain_i1 < r.chain_motor <= 5
    assert r.latency >= r.chain_motor * rx.DT - 1e-9  # the servos add to the network delay
    assert r.release_steps >= 1  # NP1 lets go of I1 once upright again
    assert r.speed_before > 2.0
    assert r.speed_after > 0.5 * r.speed_before
    assert r.displacement_after > 0.2


# ----------------------------------------------------------------------------- escape


@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_escape_speed_up_and_fixed_action_pattern(robot):
    e = rx.escape_trial(robot, seed=0)
    assert 3.0 < e.normal_speed < 12.0
    assert e.ratio >= rx.ESCAPE_RATIO_TARGET, (e.normal_speed, e.escape_speed)
    # ordering: the stimulus crosses the switch-on level, NP2 switches on, the stimulus drops
    # below the switch-on level, and only later NP2 switches off (the action outlasts it)
    assert e.stimulus_time <= e.np2_on_time < e.stimulus_drop_time < e.np2_off_time
    assert e.persistence >= 0.2
    assert e.reading_at_off <= e.np2_off_level


def test_escape_trace_shows_persistence_below_switch_on_level():
    e = rx.escape_trial("wd06", seed=0, keep_trace=True)
    t, rp, np2 = (np.asarray(e.trace[k]) for k in ("t", "IR_RP", "NP2"))
    window = (t > e.stimulus_drop_time) & (t < e.np2_off_time)
    assert window.sum() >= 5
    assert np.all(rp[window] < e.np2_on_level)  # the stimulus is below the switch-on level...
    assert np.all(np2[window] > 0.5)  # ...and fast walking goes on


# ----------------------------------------------------------------------------- scenes


@pytest.fixture(scope="module")
def scenes() -> dict[str, ro.SceneResult]:
    return {k: ro.scene_trial(k) for k in ro.SCENES}


def test_fig23_obstacle_beside_gives_forward_diagonal_right(scenes):
    m = scenes["side"].summary
    assert m["steps"] >= 10
    assert m["IR_L2"] > 0.3
    assert m["I2"] < 0.2 and m["I3"] < 0.2  # NP3 low: lateral walking, to the right
    assert m["lateral_velocity"] < -1.0  # rightwards (+ = left)
    assert m["forward_velocity"] > 1.0
    assert m["returned_forward"] == 1.0


def test_fig24_obstacle_front_left_gives_right_turn(scenes):
    m = scenes["front_left"].summary
    assert m["steps"] >= 10
    assert m["I5"] > 0.5 and m["I4"] < -0.5
    assert m["yaw_rate"] < -5.0  # clockwise: a right turn


def test_fig25_wall_head_on_gives_backward_then_turn(scenes):
    m = scenes["head_on"].summary
    assert m["backward_steps"] >= 5
    assert m["I4_backward"] > 0.5 and m["I5_backward"] > 0.5
    assert m["forward_velocity_backward"] < -1.0
    assert m["turn_steps"] >= 10
    assert abs(m["yaw_rate_turn"]) > 5.0
    assert (m["yaw_rate_turn"] < 0) == (m["turn_right"] > 0.5)


def test_scene_claims_all_pass(scenes):
    claims = rx.scene_claims(scenes)
    assert len(claims) == 3
    assert all(ok for _, ok, _ in claims), claims


# ----------------------------------------------------------------------------- obstacles


def test_reduced_obstacle_comparison_paper_vs_ablation():
    seeds, secs = (0, 1, 2), 60.0
    runs = ro.obstacle_table(("paper", "ablation"), seeds, seconds=secs)
    by = {s.controller: s for s in ro.summarise(runs)}
    p, a = by["paper"], by["ablation"]
    assert p.stuck_arenas <= 1
    assert a.stuck_time > 0.0
    assert p.stuck_time <= 0.25 * a.stuck_time
    assert p.coverage > a.coverage
    for r in runs:
        assert r.path_length > 0.0 and math.isfinite(r.stuck_time)


def test_noise_hysteresis_switches_less_than_thresholds_on_same_sensors():
    r = ro.arena_run(2, "paper", seconds=60.0, sensor_noise=ro.NOISE_LEVEL)
    assert r.shadow_switches["NP4"] > 0
    assert r.switches["NP4"] < r.shadow_switches["NP4"]
    assert r.switches["NP3"] < r.shadow_switches["NP3"]


def test_persistent_policy_disabled_equals_paper():
    env = ro.make_obstacle_env("wd06", 10.0, arena_seed=3)
    a = ro.make_policy(env, "paper")
    b = persistence.PersistentTurnPolicy.from_env(env, enabled=False)
    obs, _ = env.reset(seed=3)
    for _ in range(200):
        ua, _ = a.predict(obs)
        ub, _ = b.predict(obs)
        np.testing.assert_array_equal(ua, ub)
        obs, *_ = env.step(ua)
    env.close()


def test_turn_persistence_escapes_the_gap_trap():
    paper = ro.gap_trial("paper", seconds=40.0)
    pers = ro.gap_trial("persistent", seconds=40.0)
    assert paper.longest_still >= 20.0  # the paper's NP4 ping-pongs in the gap
    assert paper.np4_switches >= 10
    assert pers.longest_still < 20.0
    assert pers.net_displacement > 1.0 > paper.net_displacement
    assert pers.turn_locks >= 1


# ----------------------------------------------------------------------------- slow


@pytest.fixture(scope="module")
def full_runs() -> list[ro.ArenaRun]:
    runs = []
    for nz in (0.0, ro.NOISE_LEVEL):
        runs += ro.obstacle_table(ro.CONTROLLERS, ro.ARENA_SEEDS, sensor_noise=nz)
    return runs


@pytest.mark.slow
def test_full_obstacle_comparison(full_runs):
    summ = ro.summarise(full_runs)
    by = {(s.controller, s.sensor_noise): s for s in summ}
    for nz in (0.0, ro.NOISE_LEVEL):
        p, a = by[("paper", nz)], by[("ablation", nz)]
        assert p.arenas == a.arenas == len(ro.ARENA_SEEDS)
        assert p.stuck_arenas <= 2
        assert p.stuck_time <= 0.25 * a.stuck_time
        assert p.coverage > a.coverage
        # distance of the trunk sampled once a second; the env's per-step path_length also
        # counts gait sway and spinning in place, so it is reported but not asserted
        assert p.distance_1s > a.distance_1s


@pytest.mark.slow
def test_full_noise_switch_counts(full_runs):
    by = {(s.controller, s.sensor_noise): s for s in ro.summarise(full_runs)}
    p = by[("paper", ro.NOISE_LEVEL)]
    assert p.np4_switches <= 0.5 * p.shadow_np4_switches
    assert p.np3_switches <= 0.5 * p.shadow_np3_switches
    a = by[("ablation", ro.NOISE_LEVEL)]
    assert a.shadow_np4_switches <= 0.5 * a.np4_switches


@pytest.mark.slow
def test_full_persistence_does_not_break_avoidance(full_runs):
    by = {(s.controller, s.sensor_noise): s for s in ro.summarise(full_runs)}
    for nz in (0.0, ro.NOISE_LEVEL):
        q, a = by[("persistent", nz)], by[("ablation", nz)]
        assert q.stuck_arenas <= 2
        assert q.stuck_time <= 0.25 * a.stuck_time


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["wd06", "wd08"])
def test_reflex_and_escape_with_noise(robot):
    r = rx.reflex_trial(robot, seed=1, sensor_noise=ro.NOISE_LEVEL)
    assert all(r.passed().values()), r
    e = rx.escape_trial(robot, seed=1, sensor_noise=ro.NOISE_LEVEL)
    assert all(e.passed().values()), e


@pytest.mark.slow
def test_markdown_report_quick():
    rep = rx.run_all(seeds=(0,), seconds=30.0, trial_seeds=(0,))
    text = rx.markdown(rep)
    assert "| claim | result | numbers |" in text
    assert "Fig. 25" in text
