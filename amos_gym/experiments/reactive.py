"""The paper's sensor-driven controller in the loop, Sect. 7: the claims and the report.

Each experiment drives an amos-gym env with :class:`~amos_gym.control.SensorDrivenPolicy`
(Fig. 28: NP1..NP4 -> I1..I5 and the CPG modulation):

- reflex (Sect. 7.1, Fig. 21): :mod:`amos_gym.experiments.reactive_reflex`;
- escape (Sects. 6.1, 7.2, Fig. 22): :mod:`amos_gym.experiments.reactive_escape`;
- obstacle avoidance (Sects. 6.2, 7.3, Figs. 19-20, 23-25):
  :mod:`amos_gym.experiments.reactive_obstacles`.

This module checks their claims, runs them all (:func:`run_all`) and writes the tables;
``python -m amos_gym.experiments.reactive --markdown`` prints ``docs/reactive_results.md``.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from amos_gym.control.persistence import PERSIST_CLEAR_S, PERSIST_DEG, PERSIST_MAX_S
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.experiments.reactive_escape import (
    ESCAPE_ENV_DEFAULTS,
    ESCAPE_ENV_KW,
    ESCAPE_RATIO_TARGET,
    ESCAPE_SECONDS,
    ESCAPE_SKIP_S,
    PAPER_ESCAPE_SPEED,
    PAPER_NORMAL_SPEED,
    EscapeResult,
    escape_trial,
)
from amos_gym.experiments.reactive_reflex import (
    DT,
    POSTURE_TOL,
    REFLEX_LATENCY_LIMIT,
    ReflexResult,
    reflex_trial,
)

__all__ = [
    "DT",
    "ESCAPE_ENV_DEFAULTS",
    "ESCAPE_ENV_KW",
    "ESCAPE_RATIO_TARGET",
    "ESCAPE_SECONDS",
    "PAPER_ESCAPE_SPEED",
    "PAPER_NORMAL_SPEED",
    "POSTURE_TOL",
    "REFLEX_LATENCY_LIMIT",
    "EscapeResult",
    "ReflexResult",
    "Report",
    "escape_trial",
    "markdown",
    "reflex_trial",
    "run_all",
    "scene_claims",
]
from amos_gym.robots import get_robot


def _pct(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{100.0 * x:.0f} %"


def _f(x: float, nd: int = 2) -> str:
    return "n/a" if not math.isfinite(x) else f"{x:.{nd}f}"


# --------------------------------------------------------------------------- report
def _verdict(ok: bool) -> str:
    return "pass" if ok else "**FAIL**"


def reflex_table(rows: Sequence[ReflexResult]) -> str:
    head = (
        "| robot | seed | noise | flip (s) | back (s) | latency (s) | chain UD->NP1/I1/motor "
        "(steps) | peak joint speed (rad/s) | held (of upside-down time) | held after reached | "
        "max error held | NP1 release (steps) | speed upside down (cm/s) | speed before (cm/s) | "
        "speed after (cm/s) | verdict |\n"
        "|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for r in rows:
        ok = all(r.passed().values())
        fails = [k for k, v in r.passed().items() if not v]
        lines.append(
            f"| {r.robot} | {r.seed} | {r.sensor_noise:g} | {r.flip_time:.2f} | "
            f"{r.unflip_time:.2f} | {_f(r.latency)} | {r.chain_np1}/{r.chain_i1}/{r.chain_motor} | "
            f"{r.peak_joint_speed:.1f} | {_pct(r.hold_fraction)} | {_pct(r.hold_after_reached)} | "
            f"{_f(r.max_error_held, 3)} | {r.release_steps} | {_f(r.speed_upside)} | "
            f"{r.speed_before:.2f} | "
            f"{_f(r.speed_after)} | {'pass' if ok else 'FAIL: ' + '; '.join(fails)} |"
        )
    return "\n".join(lines) + "\n"


def escape_table(rows: Sequence[EscapeResult]) -> str:
    head = (
        "| robot | seed | noise | normal (cm/s) | escape (cm/s) | peak 1 s (cm/s) | ratio | "
        "normal (BL/s) | escape (BL/s) | max IR_RP | stimulus >= on (s) | NP2 on (s) | "
        "last IR_RP >= on (s) | NP2 off (s) | persistence (s) | IR_RP at NP2 off | verdict |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for r in rows:
        fails = [k for k, v in r.passed().items() if not v]
        bl = 100.0 * r.body_length
        lines.append(
            f"| {r.robot} | {r.seed} | {r.sensor_noise:g} | {r.normal_speed:.2f} | "
            f"{_f(r.escape_speed)} | {_f(r.peak_escape_speed)} | {_f(r.ratio)} | "
            f"{r.normal_speed / bl:.3f} | {_f(r.escape_speed / bl, 3)} | {r.max_reading:.2f} | "
            f"{_f(r.stimulus_time)} | {_f(r.np2_on_time)} | {_f(r.stimulus_drop_time)} | "
            f"{_f(r.np2_off_time)} | {_f(r.persistence)} | {_f(r.reading_at_off, 3)} | "
            f"{'pass' if not fails else 'FAIL: ' + '; '.join(fails)} |"
        )
    return "\n".join(lines) + "\n"


def escape_trace_table(e: EscapeResult, step: float = 0.2) -> str:
    """Fig. 22 in numbers: IR_RP, o_NP2 and the forward velocity around the escape."""
    if not e.trace or not math.isfinite(e.np2_on_time):
        return ""
    t = np.asarray(e.trace["t"])
    t_end = e.np2_off_time if math.isfinite(e.np2_off_time) else float(t[-1])
    every = max(1, round(step / DT))
    k0 = max(0, int(np.searchsorted(t, e.np2_on_time - 0.6)))
    k1 = min(len(t), int(np.searchsorted(t, t_end + 0.6)) + 1)
    lines = [
        "| t (s) | IR_RP | o_NP2 | forward velocity (cm/s) | note |",
        "|---:|---:|---:|---:|---|",
    ]
    for k in range(k0, k1, every):
        ks = slice(k, min(k + every, len(t)))
        note = ""
        if e.trace["IR_RP"][k] >= e.np2_on_level:
            note = "stimulus >= switch-on level"
        elif e.trace["NP2"][k] > 0.5:
            note = "fast walking persists"
        lines.append(
            f"| {t[k]:.2f} | {e.trace['IR_RP'][k]:.3f} | {e.trace['NP2'][k]:.3f} | "
            f"{float(np.mean(e.trace['v'][ks])):.1f} | {note} |"
        )
    return "\n".join(lines) + "\n"


def speeds_table(rows: Sequence[EscapeResult]) -> str:
    """Sect. 7.2's speeds against the paper's (AMOS-WD06 hardware: 6.5 and 25.6 cm/s)."""
    head = (
        "| robot | normal (cm/s) | normal (BL/s) | escape (cm/s) | escape (BL/s) | ratio | "
        "paper normal | paper escape | paper ratio |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    )
    lines = [head]
    robots = sorted({r.robot for r in rows})
    wd06 = get_robot("wd06").body_length
    for rb in robots:
        rs = [r for r in rows if r.robot == rb and r.sensor_noise == 0.0]
        if not rs:
            continue
        n = float(np.mean([r.normal_speed for r in rs]))
        e = float(np.nanmean([r.escape_speed for r in rs]))
        bl = 100.0 * rs[0].body_length
        pn, pe = PAPER_NORMAL_SPEED, PAPER_ESCAPE_SPEED
        lines.append(
            f"| {rb} (mean of {len(rs)} seeds) | {n:.2f} | {n / bl:.3f} | {e:.2f} | "
            f"{e / bl:.3f} | {e / n:.2f} | {pn:g} cm/s ({pn / (100 * wd06):.3f} BL/s, WD06) | "
            f"{pe:g} cm/s ({pe / (100 * wd06):.3f} BL/s) | {pe / pn:.2f} |"
        )
    return "\n".join(lines) + "\n"


def arena_table(runs: Sequence[ro.ArenaRun]) -> str:
    head = (
        "| robot | controller | noise | arena | path (m) | distance, 1 s samples (m) | "
        "ground covered (m²) | net displacement (m) | collision events | stuck (s) | "
        "NP4 switches | NP3 switches | "
        "same sensors, other preprocessing: NP4 / NP3 |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for r in runs:
        lines.append(
            f"| {r.robot} | {r.controller} | {r.sensor_noise:g} | {r.arena_seed} | "
            f"{r.path_length:.2f} | "
            f"{r.distance_1s:.2f} | {r.coverage:.2f} | {r.net_displacement:.2f} | "
            f"{r.collision_events} | "
            f"{r.stuck_time:.1f} | {r.switches.get('NP4', 0)} | {r.switches.get('NP3', 0)} | "
            f"{r.shadow_switches.get('NP4', 0)} / {r.shadow_switches.get('NP3', 0)} |"
        )
    return "\n".join(lines) + "\n"


def summary_table(summ: Sequence[ro.ObstacleSummary]) -> str:
    head = (
        "| robot | controller | noise | arenas | stuck arenas | stuck (s, sum) | path (m, sum) | "
        "distance, 1 s samples (m, sum) | ground covered (m², sum) | collision events (sum) | "
        "NP4 switches | NP3 switches | other preprocessing on the same sensors: NP4 / NP3 |\n"
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for s in summ:
        lines.append(
            f"| {s.robot} | {s.controller} | {s.sensor_noise:g} | {s.arenas} | {s.stuck_arenas} | "
            f"{s.stuck_time:.1f} | {s.path_length:.1f} | {s.distance_1s:.1f} | "
            f"{s.coverage:.1f} | "
            f"{s.collision_events} | {s.np4_switches} | {s.np3_switches} | "
            f"{s.shadow_np4_switches} / {s.shadow_np3_switches} |"
        )
    return "\n".join(lines) + "\n"


def obstacle_claims(summ: Sequence[ro.ObstacleSummary]) -> list[tuple[str, bool, str]]:
    """(claim, passed, numbers) for every noise level present."""
    out = []
    for rb, nz in sorted({(s.robot, s.sensor_noise) for s in summ}):
        by = {s.controller: s for s in summ if s.sensor_noise == nz and s.robot == rb}
        p, a, q = by.get("paper"), by.get("ablation"), by.get("persistent")
        tag = f" ({rb}, noise {nz:g})"
        if q is not None and p is not None:
            out.append(
                (
                    "turn persistence (beyond the paper) keeps the arena result: stuck in at "
                    "most 2 arenas, no more stuck time than the paper + 10 s" + tag,
                    q.stuck_arenas <= 2 and q.stuck_time <= p.stuck_time + 10.0,
                    f"{q.stuck_arenas} stuck, {q.stuck_time:.1f} s (paper {p.stuck_time:.1f} s); "
                    f"distance {q.distance_1s:.1f} m (paper {p.distance_1s:.1f} m); collisions "
                    f"{q.collision_events} (paper {p.collision_events})",
                )
            )
        if p is not None:
            out.append(
                (
                    "paper: stuck in at most 2 of the arenas" + tag,
                    p.stuck_arenas <= 2,
                    f"{p.stuck_arenas} of {p.arenas}",
                )
            )
        if p is not None and a is not None:
            out.append(
                (
                    "paper stuck time <= 1/4 of the ablation's" + tag,
                    p.stuck_time <= 0.25 * a.stuck_time,
                    f"{p.stuck_time:.1f} s vs {a.stuck_time:.1f} s",
                )
            )
            out.append(
                (
                    "paper covers more ground (visited 10 cm cells) than the ablation" + tag,
                    p.coverage > a.coverage,
                    f"{p.coverage:.1f} vs {a.coverage:.1f} m²",
                )
            )
            out.append(
                (
                    "paper covers a longer distance (trunk sampled once a second) than the "
                    "ablation" + tag,
                    p.distance_1s > a.distance_1s,
                    f"{p.distance_1s:.1f} vs {a.distance_1s:.1f} m",
                )
            )
            out.append(
                (
                    "paper's env path length (every step) is longer than the ablation's" + tag,
                    p.path_length > a.path_length,
                    f"{p.path_length:.1f} vs {a.path_length:.1f} m",
                )
            )
            if nz > 0:
                out.append(
                    (
                        "hysteresis units switch far less (<= 1/2) than thresholds on the same "
                        "noisy sensors" + tag,
                        p.np4_switches <= 0.5 * p.shadow_np4_switches
                        and p.np3_switches <= 0.5 * p.shadow_np3_switches,
                        f"NP4 {p.np4_switches} vs {p.shadow_np4_switches}, NP3 "
                        f"{p.np3_switches} vs {p.shadow_np3_switches}",
                    )
                )
    return out


def scene_claims(res: dict[str, ro.SceneResult]) -> list[tuple[str, bool, str]]:
    out = []
    s = res.get("side")
    if s is not None:
        m = s.summary
        out.append(
            (
                "Fig. 23: obstacle at the left middle leg -> NP3 low, I2 ~ 0, I3 = 0, forward "
                "diagonal to the right",
                m["steps"] > 0
                and m["I2"] < 0.2
                and m["I3"] < 0.2
                and m["lateral_velocity"] < -1.0
                and m["forward_velocity"] > 1.0,
                f"{m['steps']:.0f} steps, I2 {m['I2']:.2f}, I3 {m['I3']:.2f}, vx "
                f"{m['forward_velocity']:+.1f} cm/s, vy {m['lateral_velocity']:+.1f} cm/s "
                f"(+ = left), yaw {m['yaw_rate']:+.1f} deg/s",
            )
        )
    s = res.get("front_left")
    if s is not None:
        m = s.summary
        out.append(
            (
                "Fig. 24: obstacle at the front left -> o1_NP4 > 0, I5 = 1, I4 = -1, spot turn "
                "to the right",
                m["steps"] > 0 and m["I5"] > 0.5 and m["I4"] < -0.5 and m["yaw_rate"] < -5.0,
                f"{m['steps']:.0f} steps, I4 {m['I4']:+.2f}, I5 {m['I5']:+.2f}, yaw "
                f"{m['yaw_rate']:+.1f} deg/s (- = right), vx {m['forward_velocity']:+.1f} cm/s",
            )
        )
    s = res.get("head_on")
    if s is not None:
        m = s.summary
        yaw_ok = (m["yaw_rate_turn"] < 0) == (m["turn_right"] > 0.5)
        out.append(
            (
                "Fig. 25: wall met head-on -> both NP4 outputs on, I4 = I5 = 1, walking "
                "backward, then a spot turn",
                m["backward_steps"] > 0
                and m["forward_velocity_backward"] < -1.0
                and m["turn_steps"] > 0
                and abs(m["yaw_rate_turn"]) > 5.0
                and yaw_ok,
                f"backward {m['backward_steps']:.0f} steps (I4 {_f(m['I4_backward'])}, I5 "
                f"{_f(m['I5_backward'])}, vx {_f(m['forward_velocity_backward'], 1)} cm/s), then "
                f"turn {'right' if m['turn_right'] > 0.5 else 'left'} "
                f"{m['turn_steps']:.0f} steps at {m['yaw_rate_turn']:+.1f} deg/s",
            )
        )
    return out


def gap_table(rows: Sequence[ro.GapResult]) -> str:
    head = (
        "| controller | min turn (deg) | path (m) | longest inside 10 cm (s) | net displacement "
        "(m) | collision events | NP4 switches | held turns |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|"
    )
    lines = [head]
    for r in rows:
        lines.append(
            f"| {r.controller} | {_f(r.min_turn_deg, 0)} | {r.path_length:.2f} | "
            f"{r.longest_still:.1f} | {r.net_displacement:.2f} | {r.collision_events} | "
            f"{r.np4_switches} | {r.turn_locks} |"
        )
    return "\n".join(lines) + "\n"


@dataclass
class Report:
    """Everything :func:`markdown` prints; built by :func:`run_all`."""

    levels_paper: ro.SwitchLevels
    levels_ablation: ro.SwitchLevels
    reflex: list[ReflexResult]
    escape: list[EscapeResult]
    escape_default: list[EscapeResult]
    arenas: list[ro.ArenaRun]
    scenes: dict[str, ro.SceneResult]
    gap: list[ro.GapResult]
    seconds: float
    seeds: tuple[int, ...]
    noise: float


def run_all(
    seeds: Sequence[int] = ro.ARENA_SEEDS,
    seconds: float = ro.EPISODE_SECONDS,
    noise: float = ro.NOISE_LEVEL,
    trial_seeds: Sequence[int] = (0, 1, 2),
    wd08_arenas: bool = True,
) -> Report:
    """All experiments of this module (about 3 to 4 min on 2 cores for the full set)."""
    reflex = [reflex_trial(rb, s) for rb in ("wd06", "wd08") for s in trial_seeds]
    reflex += [reflex_trial(rb, trial_seeds[0], sensor_noise=noise) for rb in ("wd06", "wd08")]
    escape = [
        escape_trial(rb, s, keep_trace=(k == 0))
        for rb in ("wd06", "wd08")
        for k, s in enumerate(trial_seeds)
    ]
    escape += [escape_trial(rb, trial_seeds[0], sensor_noise=noise) for rb in ("wd06", "wd08")]
    arenas = []
    for nz in (0.0, noise):
        arenas += ro.obstacle_table(ro.CONTROLLERS, seeds, seconds=seconds, sensor_noise=nz)
    if wd08_arenas:
        arenas += ro.obstacle_table(("paper", "ablation"), seeds, robot="wd08", seconds=seconds)
    escape_default = [escape_trial(rb, trial_seeds[0], **ESCAPE_ENV_DEFAULTS) for rb in ("wd06",)]
    scenes = {k: ro.scene_trial(k) for k in ro.SCENES}
    gap = [ro.gap_trial("paper"), ro.gap_trial("persistent", min_turn_deg=PERSIST_DEG)]
    return Report(
        levels_paper=ro.switch_levels(),
        levels_ablation=ro.switch_levels(ro.threshold_ablation()),
        reflex=reflex,
        escape=escape,
        escape_default=escape_default,
        arenas=arenas,
        scenes=scenes,
        gap=gap,
        seconds=float(seconds),
        seeds=tuple(seeds),
        noise=float(noise),
    )


def markdown(rep: Report) -> str:
    """``docs/reactive_results.md``: the measured tables beside the paper's claims."""
    lp, la = rep.levels_paper, rep.levels_ablation
    summ = ro.summarise(rep.arenas)
    claims: list[tuple[str, bool, str]] = []
    for r in rep.reflex:
        for k, v in r.passed().items():
            claims.append(
                (
                    f"reflex {r.robot} seed {r.seed} noise {r.sensor_noise:g}: {k}",
                    v,
                    f"latency {_f(r.latency)} s, held {_pct(r.hold_after_reached)}, after "
                    f"{_f(r.speed_after)} cm/s",
                )
            )
    for r in rep.escape:
        for k, v in r.passed().items():
            claims.append(
                (
                    f"escape {r.robot} seed {r.seed} noise {r.sensor_noise:g}: {k}",
                    v,
                    f"ratio {_f(r.ratio)}, persistence {_f(r.persistence)} s, IR_RP at off "
                    f"{_f(r.reading_at_off, 3)}",
                )
            )
    claims += obstacle_claims(summ)
    claims += scene_claims(rep.scenes)
    if len(rep.gap) >= 2:
        p, q = rep.gap[0], rep.gap[1]
        claims.append(
            (
                "gap trap: turn persistence leaves the gap that traps the paper's NP4",
                p.longest_still >= 20.0 and q.longest_still < 20.0,
                f"longest inside 10 cm: paper {p.longest_still:.1f} s, persistent "
                f"{q.longest_still:.1f} s",
            )
        )
    esc0 = rep.escape[0].pursuer if rep.escape else {}
    n_arena = len(rep.seeds)
    lines = [
        "# Reactive behaviours of the sensor-driven controller (paper Sect. 7)",
        "",
        "Generated by `python -m amos_gym.experiments.reactive --markdown` "
        "(`amos_gym/experiments/reactive.py`, `reactive_obstacles.py`); every number below is "
        "measured in simulation with the paper's parameters (`docs/parameters.md`) unless a row "
        "says otherwise. Tests: `tests/test_reactive.py` (fast) and `pytest -m slow "
        "tests/test_reactive.py` (the full comparison).",
        "",
        "## Set-up",
        "",
        "- Policy: `SensorDrivenPolicy` (Fig. 28), 25 Hz; envs `AmosWD06*/AmosWD08*-v0`; reset "
        "seed = the trial seed or the arena seed.",
        f"- Sensor noise of the noise runs: zero-mean Gaussian, std {rep.noise:g}, on every IR "
        "reading and on UD (env kwarg `sensor_noise`), added before the env clips to [0, 1]. "
        "A ray without a hit reads far below 0 before the clip in the current env, so it stays 0 "
        "(no positive offset reaches NP4's knife-edge switch-off).",
        f"- Pursuer (escape): {esc0.get('approach_speed', 'n/a')} m/s approach (world frame) "
        f"from {esc0.get('start_gap', 'n/a')} m behind the rear IR sensor, starting "
        f"{esc0.get('start_time_range', ('n/a',))[0]} s into the episode, for "
        f"{esc0.get('approach_time', 'n/a')} s; then it falls back at "
        f"{esc0.get('retreat_speed', 'n/a')} m/s for {esc0.get('retreat_time', 'n/a')} s, so "
        "IR_RP decreases gradually; then it is gone. The env's default approach (6 s) ends "
        "before IR_RP reaches NP2's switch-on level at normal walking speed (peak IR_RP 0.25), "
        "hence the longer approach.",
        f"- Obstacles: {n_arena} arenas (`arena_seed` {rep.seeds[0]}..{rep.seeds[-1]}), "
        f"{rep.seconds:g} s each. *Stuck* = the trunk stayed inside a "
        f"{100 * ro.STUCK_RADIUS:.0f} cm disc for {ro.STUCK_TIME:g} s (env kwargs "
        f"`stuck_radius={ro.STUCK_RADIUS}`, `stuck_time={ro.STUCK_TIME}`); the stuck time is "
        "the env's `info['stuck_time']`, the time spent stuck from the 20th second on, so a "
        "~10 s escape turn is not stuck. A run is stuck when that time is > 0. Ground covered = "
        f"number of distinct {100 * ro.COVER_CELL:.0f} cm cells visited by the trunk x cell "
        "area (path length also counts spinning in place).",
        "",
        "## Switching levels (quasi-static sweeps, readings in [0, 1])",
        "",
        "| unit | paper: on | paper: off | ablation: on | ablation: off | paper's text |",
        "|---|---:|---:|---:|---:|---|",
        f"| NP2 (IR_RP) | {lp.np2_on:.3f} | {lp.np2_off:.3f} | {la.np2_on:.3f} | "
        f"{la.np2_off:.3f} | on above 0.49, off below 0.06 (Fig. 18f) |",
        f"| NP3 input (IR_L2) | {lp.np3_on:.3f} | {lp.np3_off:.3f} | {la.np3_on:.3f} | "
        f"{la.np3_off:.3f} | hysteresis like NP2 (Fig. 19) |",
        f"| NP4 (side mean FL, L1) | {lp.np4_on:.3f} | {lp.np4_off:.3f} | {la.np4_on:.3f} | "
        f"{la.np4_off:.3f} | hysteresis (Fig. 20c) |",
        "",
        "The ablation (`threshold_ablation`, gain 30) keeps NP1, NP2 and the trained XNOR layer, "
        "and replaces the NP3 input units by `sigmoid(30 (V - 0.49))` and NP4 by "
        "`tanh(30 (I + 0.02))` (I = side mean mapped to [-1, 1]): the same switch-on levels, no "
        "hysteresis, no mutual inhibition.",
        "",
        "## Reflex (Sect. 7.1, Fig. 21, note 7)",
        "",
        "Posture: every normalised joint angle within 0.2 (10 % of the range) of note 7's "
        "posture (front TC +1, other TC -1, CTr +1, FTi +1). Latency from the flip (the env "
        "turns the robot over before the physics of a step) to the posture. Chain: network "
        "steps from the first observation with UD high to NP1 > 0.5, to I1 > 0.5 and to every "
        "motor output within 0.2 of the posture (UD -> NP1 -> I1 buffer -> motor: 3 steps, "
        "0.12 s); the rest of the latency is the servos (peak joint speed given). Speeds are "
        "mean forward velocities, before: from 1 s to the flip; after: from 2 s after the "
        "return to the end (20 s episodes).",
        "",
        reflex_table(rep.reflex),
        "## Escape (Sects. 6.1, 7.2, Fig. 22)",
        "",
        "Normal speed: mean forward velocity from 1 s until the pursuer appears (NP2 < 0.5). "
        f"Escape speed: mean forward velocity while NP2 > 0.5, from {ESCAPE_SKIP_S:g} s after "
        "NP2 switched on (peak: best 1 s window). Fixed action pattern: NP2 stays on after the "
        "last IR_RP reading at or above the switch-on level (persistence, s) and switches off "
        "only when IR_RP is below the switch-off level.",
        "",
        escape_table(rep.escape),
        f"Trace of {rep.escape[0].robot} seed {rep.escape[0].seed} (every 0.2 s; velocity "
        "averaged over the 0.2 s):"
        if rep.escape
        else "",
        "",
        escape_trace_table(rep.escape[0]) if rep.escape else "",
        "With the env's default pursuer (approach 6 s from 0.6 m, start at U(2, 6) s), for "
        "comparison; this is why the set-up lengthens the approach:",
        "",
        escape_table(rep.escape_default),
        "## Speeds (Sect. 7.2)",
        "",
        speeds_table(rep.escape),
        "The paper's speeds are from the AMOS-WD06 hardware (BL = body length, 40 cm for WD06, "
        "35 cm for WD08).",
        "",
        "## Obstacle avoidance in seeded arenas (Sects. 6.2, 7.3)",
        "",
        "Controllers: **paper** (Fig. 28 as published), **ablation** (memoryless thresholds), "
        "**persistent** (`PersistentTurnPolicy`, beyond the paper: a started NP4 spot turn may "
        f"not reverse until the heading has changed by {PERSIST_DEG:g} deg; released after "
        f"{PERSIST_CLEAR_S:g} s clear or {PERSIST_MAX_S:g} s; off by default). The last "
        "column steps the *other* preprocessing (ablation for paper and persistent, paper for "
        "ablation) on the same sensor readings and counts its switches: NP4 = sign changes of "
        "o1 and o2, NP3 = crossings of 0.5 by o_NP3.",
        "",
        "### Totals",
        "",
        summary_table(summ),
        "*path* is the env's `info['path_length']`, the sum of the trunk's displacement over "
        "every 40 ms step: it includes the gait's sway of the trunk and the jitter of a robot "
        "that flips between turns in place, so a trapped robot keeps adding to it. *distance, "
        "1 s samples* sums the displacement between positions one second apart, and *ground "
        "covered* counts the distinct 10 cm cells visited; these two are the measures of ground "
        "covered used for the claims.",
        "",
        "### Per arena",
        "",
        arena_table(rep.arenas),
        "## Scripted situations (Figs. 23-25)",
        "",
        "The robot walks forward in an empty scene; the obstacles are put into place at 2 s "
        "(`reactive_obstacles.SCENES`, poses in the robot's frame). Means over the steps where "
        "the reaction is active (velocities lagged by 3 steps). Velocities in the heading frame "
        "(vx forward, vy + = left), yaw rate + = left.",
        "",
        "| scene | obstacles (kind, x, y, yaw in the robot frame) | reaction window (s) |",
        "|---|---|---|",
    ]
    for k, s in rep.scenes.items():
        obs = ", ".join(
            f"{kind} ({x:.2f}, {y:.2f}, {math.degrees(yaw):.0f} deg)"
            for kind, x, y, yaw in ro.SCENES[k]["obstacles"]
        )
        lines.append(
            f"| {k} ({ro.SCENES[k]['figure']}) | {obs} | {s.window[0]:.2f}-{s.window[1]:.2f} |"
        )
    lines += [
        "",
        "## The gap trap and turn persistence (beyond the paper)",
        "",
        "Two 30 cm boxes 26 cm apart (the robot is 30 cm wide) straight ahead, 40 s "
        "(`reactive_obstacles.GAP_LAYOUT`).",
        "",
        gap_table(rep.gap),
        "## Claims",
        "",
        "| claim | result | numbers |",
        "|---|---|---|",
    ]
    for c, ok, nums in claims:
        lines.append(f"| {c} | {_verdict(ok)} | {nums} |")
    lines.append("")
    return "\n".join(lines)


def as_dicts(rows: Sequence[Any]) -> list[dict]:
    return [asdict(r) for r in rows]


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", action="store_true", help="print docs/reactive_results.md")
    ap.add_argument("--quick", action="store_true", help="3 arenas x 60 s (a smoke run)")
    ap.add_argument("--noise", type=float, default=ro.NOISE_LEVEL)
    args = ap.parse_args(argv)
    if args.quick:
        rep = run_all(seeds=(0, 1, 2), seconds=60.0, noise=args.noise, trial_seeds=(0,))
    else:
        rep = run_all(noise=args.noise)
    text = markdown(rep)
    if args.markdown:
        sys.stdout.write(text)
    else:
        summ = ro.summarise(rep.arenas)
        sys.stdout.write(summary_table(summ))
        sys.stdout.write(speeds_table(rep.escape))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
