"""``docs/reactive_results.md``: the tables and claims of a :class:`Report`
(what :func:`.reactive.run_all` measured).

Every number is taken from the runs, the env defaults or the module constants; none is typed
into the text.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from amos_gym.contract import CONTROL_HZ
from amos_gym.control.persistence import PERSIST_CLEAR_S, PERSIST_DEG, PERSIST_MAX_S
from amos_gym.envs.arena import HALF_SIZES
from amos_gym.envs.sensing import clear_ray_mean_std
from amos_gym.envs.stuck import STUCK_RADIUS, STUCK_WINDOW
from amos_gym.experiments import presets, reactive_claims
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.experiments import reactive_scenes as rs
from amos_gym.experiments.reactive_escape import (
    ESCAPE_ENV_KW,
    ESCAPE_SKIP_S,
    PAPER_ESCAPE_SPEED,
    PAPER_NORMAL_SPEED,
    EscapeResult,
    pursuer,
)
from amos_gym.experiments.reactive_reflex import POSTURE_TOL, REFLEX_SECONDS, ReflexResult
from amos_gym.experiments.signals import ir
from amos_gym.neural.ablation import ABLATION_GAIN, ABLATION_ON_LEVEL
from amos_gym.records import code_version
from amos_gym.robots import get_robot
from amos_gym.rollout import metrics

f = reactive_claims.f
COMMAND = "python -m amos_gym.experiments.reactive --markdown > docs/reactive_results.md"


@dataclass
class Report:
    """Everything :func:`markdown` writes: what :func:`.reactive.run_all` measured."""

    noise: float
    seconds: float
    seeds: tuple[int, ...]  # development arenas
    heldout: tuple[int, ...]  # held-out arenas (may be empty)
    trial_seeds: tuple[int, ...]
    levels: dict[str, ro.SwitchLevels]  # per variant
    reflex: list[ReflexResult]
    escape: list[EscapeResult]
    escape_short: list[EscapeResult]
    arenas: list[ro.ArenaRun]  # evaluate: variants x development arenas x noise x robots
    heldout_arenas: list[ro.ArenaRun]  # evaluate: the same on the held-out arenas (wd06)
    switch_runs: list[ro.ArenaRun]  # run_episode: signals, switches (wd06, development arenas)
    scenes: list[rs.SceneResult]
    gap: list[rs.GapResult]
    wall_time: dict[str, float] = field(default_factory=dict)


def _pct(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{100.0 * x:.0f} %"


def _table(head: Sequence[str], align: str, rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _verdict(ok: bool) -> str:
    return "holds" if ok else "**fails**"


# --------------------------------------------------------------------------- tables
def levels_table(levels: dict[str, ro.SwitchLevels]) -> str:
    rows = []
    for unit, on, off, text in (
        ("NP2 (IR_RP)", "np2_on", "np2_off", "on above 0.49, off below 0.06 (Fig. 18f)"),
        ("NP3 input (IR_L2)", "np3_on", "np3_off", "hysteresis like NP2 (Fig. 19)"),
        ("NP4 (side mean FL, L1)", "np4_on", "np4_off", "hysteresis (Fig. 20c)"),
    ):
        cells = [f"{getattr(lv, on):.3f} / {getattr(lv, off):.3f}" for lv in levels.values()]
        rows.append([unit, *cells, text])
    return _table(
        ["unit", *(f"{v}: on / off" for v in levels), "paper's text"],
        ["---", *("---:" for _ in levels), "---"],
        rows,
    )


def reflex_table(rows: Sequence[ReflexResult]) -> str:
    out = []
    for r in rows:
        fails = [k for k, v in r.passed().items() if not v]
        out.append(
            [
                r.robot, str(r.seed), f"{r.sensor_noise:g}", f"{r.flip_time:.2f}",
                f"{r.unflip_time:.2f}", f(r.latency),
                f"{r.chain_np1}/{r.chain_i1}/{r.chain_motor}", f"{r.peak_joint_speed:.1f}",
                _pct(r.hold_fraction), _pct(r.hold_after_reached), f(r.max_error_held, 3),
                str(r.release_steps), f(r.speed_upside), f(r.speed_before), f(r.speed_after),
                "pass" if not fails else "FAIL: " + "; ".join(fails),
            ]
        )  # fmt: skip
    return _table(
        ["robot", "seed", "noise", "flip (s)", "back (s)", "latency (s)",
         "chain UD->NP1/I1/motor (steps)", "peak joint speed (rad/s)",
         "held (of upside-down time)", "held after reached", "max error held",
         "NP1 release (steps)", "speed upside down (cm/s)", "speed before (cm/s)",
         "speed after (cm/s)", "verdict"],
        ["---", *["---:"] * 5, "---", *["---:"] * 8, "---"],
        out,
    )  # fmt: skip


def escape_table(rows: Sequence[EscapeResult]) -> str:
    out = []
    for r in rows:
        fails = [k for k, v in r.passed().items() if not v]
        bl = 100.0 * r.body_length
        out.append(
            [
                r.robot, str(r.seed), f"{r.sensor_noise:g}", f"{r.pursuer['approach_time']:g}",
                f(r.normal_speed), f(r.escape_speed), f(r.peak_escape_speed), f(r.ratio),
                f(r.normal_speed / bl, 3), f(r.escape_speed / bl, 3),
                f(r.normal_frequency), f(r.escape_frequency), f(r.max_reading),
                f(r.stimulus_time), f(r.np2_on_time), f(r.stimulus_drop_time),
                f(r.np2_off_time), f(r.persistence), f(r.reading_at_off, 3),
                "pass" if not fails else "FAIL: " + "; ".join(fails),
            ]
        )  # fmt: skip
    return _table(
        ["robot", "seed", "noise", "approach (s)", "normal (cm/s)", "escape (cm/s)",
         "peak 1 s (cm/s)", "ratio", "normal (BL/s)", "escape (BL/s)", "TL1 normal (Hz)",
         "TL1 escape (Hz)", "max IR_RP", "stimulus >= on (s)", "NP2 on (s)",
         "last IR_RP >= on (s)", "NP2 off (s)", "persistence (s)", "IR_RP at NP2 off",
         "verdict"],
        ["---", *["---:"] * 18, "---"],
        out,
    )  # fmt: skip


def escape_trace_table(e: EscapeResult, step: float = 0.2) -> str:
    """Fig. 22 in numbers: IR_RP, o_NP2 and the forward velocity around the escape."""
    tr = e.trace
    if tr is None or not math.isfinite(e.np2_on_time):
        return ""
    t = tr.t
    rp = np.nan_to_num(ir(tr, "RP", taken=True))
    np2 = np.asarray(tr.signals["NP2"])
    v = 100.0 * np.asarray(tr.info["forward_velocity"])
    t_end = e.np2_off_time if math.isfinite(e.np2_off_time) else float(t[-1])
    every = max(1, round(step / tr.dt))
    k0 = max(0, int(np.searchsorted(t, e.np2_on_time - 0.6)))
    k1 = min(len(t), int(np.searchsorted(t, t_end + 0.6)) + 1)
    rows = []
    for k in range(k0, k1, every):
        note = ""
        if rp[k] >= e.np2_on_level:
            note = "stimulus >= switch-on level"
        elif np2[k] > 0.5:
            note = "fast walking persists"
        rows.append(
            [f"{t[k]:.2f}", f"{rp[k]:.3f}", f"{np2[k]:.3f}", f"{v[k : k + every].mean():.1f}", note]
        )
    return _table(
        ["t (s)", "IR_RP taken in", "o_NP2", "forward velocity (cm/s)", "note"],
        ["---:", "---:", "---:", "---:", "---"],
        rows,
    )


def speeds_table(rows: Sequence[EscapeResult]) -> str:
    """Sect. 7.2's speeds against the paper's (AMOS-WD06 hardware)."""
    wd06 = get_robot("wd06").body_length
    pn, pe = PAPER_NORMAL_SPEED, PAPER_ESCAPE_SPEED
    out = []
    for rb in sorted({r.robot for r in rows}):
        rs_ = [r for r in rows if r.robot == rb and r.sensor_noise == 0.0]
        if not rs_:
            continue
        n = float(np.mean([r.normal_speed for r in rs_]))
        e = float(np.nanmean([r.escape_speed for r in rs_]))
        bl = 100.0 * rs_[0].body_length
        out.append(
            [
                f"{rb} (mean of {len(rs_)} seeds)", f"{n:.2f}", f"{n / bl:.3f}", f"{e:.2f}",
                f"{e / bl:.3f}", f"{e / n:.2f}",
                f"{pn:g} cm/s ({pn / (100 * wd06):.3f} BL/s, WD06)",
                f"{pe:g} cm/s ({pe / (100 * wd06):.3f} BL/s)", f"{pe / pn:.2f}",
            ]
        )  # fmt: skip
    return _table(
        ["robot", "normal (cm/s)", "normal (BL/s)", "escape (cm/s)", "escape (BL/s)", "ratio",
         "paper normal", "paper escape", "paper ratio"],
        ["---", *["---:"] * 8],
        out,
    )  # fmt: skip


def summary_table(summ: Sequence[ro.ObstacleSummary], switches: bool = False) -> str:
    rows = []
    for s in summ:
        row = [
            s.robot, s.variant, f"{s.sensor_noise:g}", str(s.arenas), str(s.stuck_arenas),
            f"{s.stuck_time:.1f}", f"{s.ground_covered:.2f}", str(s.collision_events),
            f"{s.path_length:.1f}",
        ]  # fmt: skip
        if switches:
            row += [
                str(s.np4_switches), str(s.np3_switches),
                f"{s.shadow_np4_switches} / {s.shadow_np3_switches}",
            ]  # fmt: skip
        rows.append(row)
    head = ["robot", "variant", "noise", "arenas", "stuck arenas", "stuck time (s, sum)",
            "ground covered (m², sum)", "collision events (sum)", "path (m, sum)"]  # fmt: skip
    if switches:
        head += ["NP4 switches", "NP3 switches", "other preprocessing, same sensors: NP4 / NP3"]
    return _table(head, ["---", "---", *["---:"] * (len(head) - 2)], rows)


def arena_table(runs: Sequence[ro.ArenaRun]) -> str:
    rows = [
        [
            r.robot, r.variant, f"{r.sensor_noise:g}", str(r.arena_seed), f"{r.stuck_time:.1f}",
            f"{r.ground_covered:.2f}", str(r.collision_events), f"{r.path_length:.2f}",
            f"{r.distance:.2f}",
        ]
        for r in runs
    ]  # fmt: skip
    return _table(
        ["robot", "variant", "noise", "arena", "stuck (s)", "ground covered (m²)",
         "collision events", "path (m)", "net displacement (m)"],
        ["---", "---", *["---:"] * 7],
        rows,
    )  # fmt: skip


def switch_table(runs: Sequence[ro.ArenaRun]) -> str:
    rows = [
        [
            r.variant, f"{r.sensor_noise:g}", str(r.arena_seed), f"{r.stuck_time:.1f}",
            f"{r.ground_covered:.2f}", str(r.switches.get("NP4", 0)),
            str(r.switches.get("NP3", 0)),
            f"{r.shadow_switches.get('NP4', 0)} / {r.shadow_switches.get('NP3', 0)}",
            _pct(r.np4_held), str(r.turn_locks),
        ]
        for r in runs
    ]  # fmt: skip
    return _table(
        ["variant", "noise", "arena", "stuck (s)", "ground covered (m²)", "NP4 switches",
         "NP3 switches", "other preprocessing: NP4 / NP3", "NP4 on after its first switch-on",
         "held turns"],
        ["---", *["---:"] * 9],
        rows,
    )  # fmt: skip


def scene_table(rows: Sequence[rs.SceneResult]) -> str:
    out = []
    for r in rows:
        m, dt = r.summary, r.trace.dt
        obs = ", ".join(
            f"{kind} ({x:.2f}, {y:.2f}, {math.degrees(yaw):.0f} deg)"
            for kind, x, y, yaw in rs.SCENES[r.scene]["obstacles"]
        )
        on, off = m["on"], m["off"]
        window = (
            "none"
            if not math.isfinite(on)
            else f"{on:.0f}-{off:.0f} ({on * dt:.2f}-{off * dt:.2f} s)"
        )
        out.append(
            [
                f"{r.scene} ({rs.SCENES[r.scene]['figure']})", r.variant, f"{r.sensor_noise:g}",
                obs, f"{r.place_step} of {r.trace.steps}", window,
                "yes" if m["released"] else "no",
            ]
        )  # fmt: skip
    return _table(
        ["scene", "variant", "noise", "obstacles (kind, x, y, yaw in the robot frame)",
         "placed at step", "reaction (steps)", "NP4 off at the end"],
        ["---", "---", "---:", "---", "---:", "---", "---"],
        out,
    )  # fmt: skip


def gap_table(rows: Sequence[rs.GapResult]) -> str:
    out = [
        [
            r.controller, f"{r.sensor_noise:g}", f(r.min_turn_deg, 0), f"{r.stuck_time:.1f}",
            f"{r.path_length:.2f}", f"{r.distance:.2f}", str(r.collision_events),
            str(r.np4_switches), str(r.turn_locks),
        ]
        for r in rows
    ]  # fmt: skip
    return _table(
        ["controller", "noise", "min turn (deg)", "stuck (s)", "path (m)",
         "net displacement (m)", "collision events", "NP4 switches", "held turns"],
        ["---", *["---:"] * 8],
        out,
    )  # fmt: skip


def claims_table(claims: Sequence[reactive_claims.Claim]) -> str:
    return _table(
        ["claim", "result", "numbers"],
        ["---", "---", "---"],
        [[c.claim, _verdict(c.holds), c.numbers] for c in claims],
    )


# --------------------------------------------------------------------------- document
def all_claims(rep: Report) -> list[reactive_claims.Claim]:
    dev = f"arenas {rep.seeds[0]}-{rep.seeds[-1]}" if rep.seeds else "arenas"
    claims = reactive_claims.reflex_claims(rep.reflex) + reactive_claims.escape_claims(rep.escape)
    claims += reactive_claims.obstacle_claims(rep.arenas, dev)
    if rep.heldout_arenas:
        claims += reactive_claims.obstacle_claims(
            rep.heldout_arenas, f"held-out arenas {rep.heldout[0]}-{rep.heldout[-1]}"
        )
    claims += reactive_claims.switch_claims(rep.switch_runs)
    claims += reactive_claims.persistence_claims(rep.switch_runs, rep.arenas)
    claims += reactive_claims.scene_claims(rep.scenes) + reactive_claims.gap_claims(rep.gap)
    return claims


def _headline(rep: Report) -> str:
    """Stuck arenas per variant and noise, development and held-out arenas side by side."""
    sets = [("dev", rep.arenas)] + ([("held-out", rep.heldout_arenas)] if rep.heldout else [])
    head, rows = ["robot", "variant"], []
    keys: list[tuple[str, str]] = []
    for _, runs in sets:
        for r in runs:
            if (r.robot, r.variant) not in keys:
                keys.append((r.robot, r.variant))
    noises = sorted({r.sensor_noise for _, runs in sets for r in runs})
    for name, runs in sets:
        n = len({r.arena_seed for r in runs})
        head += [f"stuck arenas of {n} {name}, noise {nz:g}" for nz in noises]
    for rb, v in keys:
        row = [rb, v]
        for _, runs in sets:
            for nz in noises:
                rs_ = [r for r in runs if (r.robot, r.variant, r.sensor_noise) == (rb, v, nz)]
                row.append(
                    f"{sum(r.stuck for r in rs_)} ({sum(r.stuck_time for r in rs_):.0f} s)"
                    if rs_
                    else "-"
                )
        rows.append(row)
    return _table(head, ["---", "---", *["---:"] * (len(head) - 2)], rows)


def markdown(rep: Report, command: str = COMMAND) -> str:
    """The whole ``docs/reactive_results.md``."""
    claims = all_claims(rep)
    a, b = rs.GAP_LAYOUT
    lp = rep.levels["paper"]
    mean0, std0 = clear_ray_mean_std(rep.noise)
    chase = pursuer(**ESCAPE_ENV_KW)
    cell = inspect.signature(metrics.ground_covered).parameters["cell"].default
    dev = rep.seeds
    clean = [c for c in claims if c.noise == 0.0]
    noisy = [c for c in claims if c.noise > 0.0]
    ok0, n0 = reactive_claims.counts(clean)
    ok1, n1 = reactive_claims.counts(noisy)
    short = rep.escape_short
    fails = [c for c in claims if not c.holds]
    out = [
        "# Reactive behaviours of the sensor-driven controller (paper Sect. 7)",
        "",
        f"Generated by `{command}` from code version `{code_version()}` "
        "(`git describe --always --dirty`). Every number below is measured in simulation "
        "(`amos_gym/experiments/reactive*.py`, each episode through `amos_gym.rollout`) with "
        "the paper's parameters (`docs/parameters.md`) unless a row names another variant. "
        "Tests: `tests/experiments/test_reactive.py` (fast) and "
        "`pytest -m slow tests/experiments/test_reactive.py`.",
        "",
        "## Summary",
        "",
        f"- Without sensor noise {ok0} of {n0} claims hold; with noise (std {rep.noise:g}) "
        f"{ok1} of {n1}.",
        "- Claims that fail: " + ("none." if not fails else ""),
    ]
    out += [f"  - {c.claim}: {c.numbers}" for c in fails]
    out += [
        "",
        "Stuck arenas (total stuck time) of the obstacle runs:",
        "",
        _headline(rep),
        "## Set-up",
        "",
        f"- Policy: `SensorDrivenPolicy` (Fig. 28), {CONTROL_HZ:g} Hz; envs "
        "`AmosWD06*/AmosWD08*-v0`; reset seed = the trial seed or the arena seed.",
        f"- Sensor noise of the noise runs (env `sensor_noise={rep.noise:g}`): zero-mean "
        "Gaussian noise of that std on every IR reading and on UD, after the reading model, "
        "then clipped to [0, 1]. A ray that sees nothing reads max(N(0, sigma²), 0): mean "
        f"{mean0:.3f}, std {std0:.3f}. The paper's NP4 switches off only below a side mean of "
        f"{lp.np4_off:.3f} (quasi-static sweep below), below that mean: once on, it "
        "stays on (the knife edge of `../shared/reference/controller_facts.md`).",
        "- Variants: **paper** (Fig. 28 as published); **np4_bias**, a deviation from the "
        f"paper: `experiments.presets.np4_unlocked()`, `np4.bias = {presets.NP4_BIAS:g}` on both "
        f"NP4 neurons (NP4 switches on at {rep.levels['np4_bias'].np4_on:.3f} and off at "
        f"{rep.levels['np4_bias'].np4_off:.3f}); **ablation**, `threshold_ablation` (gain "
        f"{ABLATION_GAIN:g}): NP3 input units `sigmoid({ABLATION_GAIN:g} (V - "
        f"{ABLATION_ON_LEVEL:g}))`, NP4 `tanh({ABLATION_GAIN:g} (I + "
        f"{1 - 2 * ABLATION_ON_LEVEL:g}))` (I = side mean mapped to [-1, 1]): the same "
        "switch-on levels, no hysteresis, no mutual inhibition; NP1, NP2 and the XNOR layer "
        "unchanged. **persistent** (beyond the paper): `PersistentTurnPolicy` on the paper's "
        f"parameters, a started NP4 spot turn may not reverse until the heading has changed by "
        f"{PERSIST_DEG:g} deg (released after {PERSIST_CLEAR_S:g} s clear or {PERSIST_MAX_S:g} "
        "s).",
        f"- Reflex: `AmosWD0xReflex-v0` with its default flip and hold times, "
        f"{REFLEX_SECONDS:g} s, seeds {', '.join(map(str, rep.trial_seeds))}.",
        f"- Escape (`AmosWD0xEscape-v0`, the env's pursuer with a fixed start): it appears "
        f"{chase['start_gap']:g} m behind the rear IR sensor at {chase['start_time_range'][0]:g} "
        f"s, approaches at {chase['approach_speed']:g} m/s (world frame) for "
        f"{chase['approach_time']:g} s, falls back at {chase['retreat_speed']:g} m/s for "
        f"{chase['retreat_time']:g} s, then is gone.",
        f"- Obstacles: arenas {dev[0]}-{dev[-1]} (development) and "
        + (f"{rep.heldout[0]}-{rep.heldout[-1]} (held out)" if rep.heldout else "no held-out set")
        + f", {rep.seconds:g} s each, every variant in an arena stepped together by "
        "`rollout.evaluate`. *Stuck* (`envs/stuck.py`, the project's one definition): during "
        f"any {STUCK_WINDOW:g} s window in which every trunk position lies within "
        f"{100 * STUCK_RADIUS:.0f} cm of the window's mean; the stuck time counts every step "
        "of such windows; a run is stuck when its stuck time is > 0. Ground covered: the "
        f"distinct {100 * cell:.0f} cm cells the trunk visited x their area; path: the trunk "
        "sampled once a second (`rollout.metrics`).",
        "",
        "## Claims",
        "",
        claims_table(claims),
        "## Switching levels (quasi-static sweeps, readings in [0, 1])",
        "",
        levels_table(rep.levels),
        "## Reflex (Sect. 7.1, Fig. 21, note 7)",
        "",
        f"Posture: every normalised joint angle within {POSTURE_TOL:g} of note 7's posture "
        "(front TC +1, other TC -1, CTr +1, FTi +1). Latency from the flip (the env turns the "
        "robot over before the physics of a step) to the posture. Chain: network steps from "
        "the first observation with UD high to NP1 > 0.5, to I1 > 0.5 and to every motor "
        f"output within {POSTURE_TOL:g} of the posture; the rest of the latency is the servos "
        "(peak joint speed given). Speeds are mean forward velocities, before: from 1 s to the "
        "flip; after: from 2 s after the return to the end.",
        "",
        reflex_table(rep.reflex),
        "## Escape (Sects. 6.1, 7.2, Fig. 22)",
        "",
        "Normal speed: mean forward velocity from 1 s until the pursuer appears. Escape speed: "
        f"mean forward velocity while NP2 > 0.5, from {ESCAPE_SKIP_S:g} s after NP2 switched on "
        "(peak: best 1 s window). TL1: frequency of the TC motor output. Fixed action pattern: "
        "NP2 stays on after the last IR_RP reading at or above the switch-on level "
        "(persistence) and switches off only when IR_RP is below the switch-off level.",
        "",
        escape_table(rep.escape),
    ]
    if rep.escape:
        e = rep.escape[0]
        out += [
            f"Trace of {e.robot} seed {e.seed}, noise {e.sensor_noise:g} (every 0.2 s; velocity "
            "averaged over the 0.2 s):",
            "",
            escape_trace_table(e),
        ]
    if short:
        out += [
            f"With a shorter approach ({short[0].pursuer['approach_time']:g} s, the rest as "
            "above), for comparison: the highest IR_RP reading is "
            + ", ".join(f"{r.max_reading:.2f} ({r.robot})" for r in short)
            + f" against NP2's switch-on level {lp.np2_on:.3f}:",
            "",
            escape_table(short),
        ]
    out += [
        "## Speeds (Sect. 7.2)",
        "",
        speeds_table(rep.escape),
        "The paper's speeds are from the AMOS-WD06 hardware (BL = body length: "
        + ", ".join(
            f"{100 * get_robot(r).body_length:.0f} cm for {r.upper()}" for r in ("wd06", "wd08")
        )
        + ").",
        "",
        "## Obstacle avoidance in seeded arenas (Sects. 6.2, 7.3)",
        "",
        "### Totals, development arenas",
        "",
        summary_table(ro.summarise(rep.arenas)),
    ]
    if rep.heldout_arenas:
        out += [
            "### Totals, held-out arenas",
            "",
            summary_table(ro.summarise(rep.heldout_arenas)),
        ]
    out += [
        "### Signals of the noise runs (wd06, development arenas, `run_episode`)",
        "",
        "The same arenas through `rollout.run_episode`, which records the controller's "
        "signals: NP4 switches (sign changes of o1 and o2), NP3 switches (crossings of 0.5 by "
        "o_NP3), the switches of the *other* preprocessing (the ablation for paper, np4_bias "
        "and persistent) stepped on the same sensor readings, and the share of the time NP4 "
        "stays on after its first switch-on (near 100 %: locked, the robot spins in place). "
        "Their stuck times equal those of the table above for the same variant, arena and "
        "noise: " + _agreement(rep) + ".",
        "",
        summary_table(ro.summarise(rep.switch_runs), switches=True),
        switch_table(rep.switch_runs),
        "### Per arena, development arenas",
        "",
        arena_table(rep.arenas),
        "## Scripted situations (Figs. 23-25)",
        "",
        "The robot walks forward in the emptied arena; the obstacles are put down at the "
        "paper's time (`reactive_scenes.SCENES`, poses in the robot's frame). The reaction "
        "window: Fig. 23, o_NP3 < 0.5 with NP4 off; Fig. 24, the right turn (o1_NP4 > 0 > "
        "o2_NP4); Fig. 25, backward walking (both NP4 outputs on) and the turn after it. Means "
        "over the window; the velocities lag by "
        f"{rs.MOTION_LAG} steps, in the heading frame (vx forward, vy + = left), yaw rate + = "
        "left (numbers in the claims above).",
        "",
        scene_table(rep.scenes),
        "## The gap trap and turn persistence (beyond the paper)",
        "",
        f"Two {2 * HALF_SIZES[a[0]][1] * 100:.0f} cm boxes straight ahead with a "
        f"{100 * (abs(a[2] - b[2]) - HALF_SIZES[a[0]][1] - HALF_SIZES[b[0]][1]):.0f} cm gap "
        f"between them (the robot is {100 * get_robot('wd06').size[0]:.0f} cm wide), "
        f"{rs.GAP_SECONDS:g} s (`reactive_scenes.GAP_LAYOUT`).",
        "",
        gap_table(rep.gap),
    ]
    return "\n".join(out)


def _agreement(rep: Report) -> str:
    table = {(r.variant, r.sensor_noise, r.arena_seed, r.robot): r for r in rep.arenas}
    pairs = [
        (r, table[(r.variant, r.sensor_noise, r.arena_seed, r.robot)])
        for r in rep.switch_runs
        if (r.variant, r.sensor_noise, r.arena_seed, r.robot) in table
    ]
    same = sum(a.stuck_time == b.stuck_time for a, b in pairs)
    return f"equal in {same} of {len(pairs)} runs"
