"""The paper's reactive claims (Sect. 7), checked against the measured runs.

Each function turns results of :mod:`.reactive_reflex`, :mod:`.reactive_escape`,
:mod:`.reactive_obstacles` and :mod:`.reactive_scenes` into :class:`Claim` rows: what is
claimed, whether it holds in these runs, and the numbers it rests on. A claim is never
softened to pass: where it fails under noise, it fails in the report.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from amos_gym.experiments.reactive_escape import EscapeResult
from amos_gym.experiments.reactive_obstacles import ArenaRun, ObstacleSummary, summarise
from amos_gym.experiments.reactive_reflex import ReflexResult
from amos_gym.experiments.reactive_scenes import GapResult, SceneResult

#: Most arenas (of 10) a controller may be stuck in for "avoids deadlocks" to hold.
MAX_STUCK_ARENAS = 2
#: NP4 counts as locked in a run when it stays on this fraction of the time after switching on.
LOCK_FRACTION = 0.95


class Claim(NamedTuple):
    claim: str
    holds: bool
    numbers: str
    noise: float  # sensor noise of the runs it rests on


def f(x: float, nd: int = 2) -> str:
    """``x`` with ``nd`` decimals, ``n/a`` when not finite."""
    return "n/a" if not math.isfinite(x) else f"{x:.{nd}f}"


def span(xs: Sequence[float], nd: int = 2, unit: str = "") -> str:
    """``a`` or ``a-b`` (the range of ``xs``), with a unit."""
    v = [x for x in xs if math.isfinite(x)]
    if not v:
        return "n/a"
    lo, hi = f(min(v), nd), f(max(v), nd)
    return (lo if lo == hi else f"{lo} to {hi}") + unit


def _tag(robot: str, noise: float) -> str:
    return f" ({robot}, noise {noise:g})"


def _groups(rows: Sequence, key: Callable) -> dict:
    out: dict = {}
    for r in rows:
        out.setdefault(key(r), []).append(r)
    return out


# --------------------------------------------------------------------------- reflex, escape
def reflex_claims(rows: Sequence[ReflexResult]) -> list[Claim]:
    """Sect. 7.1: each criterion of :meth:`ReflexResult.passed`, over the seeds of a robot."""
    out = []
    for (rb, nz), rs in _groups(rows, lambda r: (r.robot, r.sensor_noise)).items():
        nums = (
            f"{len(rs)} seeds; latency {span([r.latency for r in rs], unit=' s')}, held "
            f"{span([100 * r.hold_after_reached for r in rs], 0, ' %')}, speed upside down "
            f"{span([r.speed_upside for r in rs], unit=' cm/s')}, after "
            f"{span([r.speed_after for r in rs], unit=' cm/s')} (before "
            f"{span([r.speed_before for r in rs], unit=' cm/s')})"
        )
        for k in rs[0].passed():
            n = sum(r.passed()[k] for r in rs)
            out.append(Claim(f"reflex: {k}" + _tag(rb, nz), n == len(rs), f"{n} of {nums}", nz))
    return out


def escape_claims(rows: Sequence[EscapeResult]) -> list[Claim]:
    """Sects. 6.1, 7.2: each criterion of :meth:`EscapeResult.passed`, over the seeds."""
    out = []
    for (rb, nz), rs in _groups(rows, lambda r: (r.robot, r.sensor_noise)).items():
        nums = (
            f"{len(rs)} seeds; ratio {span([r.ratio for r in rs])}, persistence "
            f"{span([r.persistence for r in rs], unit=' s')}, IR_RP at NP2 off "
            f"{span([r.reading_at_off for r in rs], 3)} (switch-off level "
            f"{rs[0].np2_off_level:.3f})"
        )
        for k in rs[0].passed():
            n = sum(r.passed()[k] for r in rs)
            out.append(Claim(f"escape: {k}" + _tag(rb, nz), n == len(rs), f"{n} of {nums}", nz))
    return out


# --------------------------------------------------------------------------- obstacles
def obstacle_claims(runs: Sequence[ArenaRun], arenas: str) -> list[Claim]:
    """Sect. 6.2 (memory prevents deadlocks) for the variants present, per robot and noise.
    ``arenas`` names the arena set in the claim text."""
    out = []
    summ = summarise(runs)
    for (rb, nz), ss in _groups(summ, lambda s: (s.robot, s.sensor_noise)).items():
        by: dict[str, ObstacleSummary] = {s.variant: s for s in ss}
        tag = f" ({rb}, noise {nz:g}, {arenas})"
        p, b, a = by.get("paper"), by.get("np4_bias"), by.get("ablation")
        for name, s in (("paper", p), ("np4_bias (deviation)", b)):
            if s is not None:
                out.append(
                    Claim(
                        f"{name}: stuck in at most {MAX_STUCK_ARENAS} of the arenas" + tag,
                        s.stuck_arenas <= MAX_STUCK_ARENAS,
                        f"{s.stuck_arenas} of {s.arenas}, {s.stuck_time:.1f} s stuck",
                        nz,
                    )
                )
            if s is not None and a is not None:
                out.append(
                    Claim(
                        f"{name}: stuck time <= 1/4 of the memoryless ablation's" + tag,
                        s.stuck_time <= 0.25 * a.stuck_time,
                        f"{s.stuck_time:.1f} s vs {a.stuck_time:.1f} s",
                        nz,
                    )
                )
                out.append(
                    Claim(
                        f"{name}: covers more ground than the ablation" + tag,
                        s.ground_covered > a.ground_covered,
                        f"{s.ground_covered:.2f} vs {a.ground_covered:.2f} m²; path "
                        f"{s.path_length:.1f} vs {a.path_length:.1f} m",
                        nz,
                    )
                )
        if p is not None and b is not None:
            out.append(
                Claim(
                    "np4_bias: stuck in no more arenas than the paper's controller" + tag,
                    b.stuck_arenas <= p.stuck_arenas,
                    f"{b.stuck_arenas} vs {p.stuck_arenas} of {p.arenas}",
                    nz,
                )
            )
    return out


def switch_claims(runs: Sequence[ArenaRun]) -> list[Claim]:
    """Under noise: NP4's lock (knife edge) and the switch counts against memoryless thresholds
    on the same sensor readings (runs of :func:`~.reactive_obstacles.arena_run`)."""
    out = []
    for (rb, v, nz), rs in _groups(runs, lambda r: (r.robot, r.variant, r.sensor_noise)).items():
        if v not in ("paper", "np4_bias"):
            continue
        tag = f" ({rb}, {v}, noise {nz:g})"
        held = [r.np4_held for r in rs if math.isfinite(r.np4_held)]
        locked = sum(h >= LOCK_FRACTION for h in held)
        out.append(
            Claim(
                f"NP4 switches off again once on (not locked: on < {100 * LOCK_FRACTION:.0f} % "
                "of the time after its first switch-on) in every arena" + tag,
                locked == 0,
                f"locked in {locked} of {len(rs)} arenas (on {span([100 * h for h in held], 0)} % "
                f"of the time after switching on); NP4 switches "
                f"{sum(r.switches['NP4'] for r in rs)}",
                nz,
            )
        )
        if nz > 0:
            s4 = sum(r.switches["NP4"] for r in rs)
            s3 = sum(r.switches["NP3"] for r in rs)
            t4 = sum(r.shadow_switches["NP4"] for r in rs)
            t3 = sum(r.shadow_switches["NP3"] for r in rs)
            out.append(
                Claim(
                    "hysteresis units switch far less (<= 1/2) than memoryless thresholds on "
                    "the same noisy sensors" + tag,
                    s4 <= 0.5 * t4 and s3 <= 0.5 * t3,
                    f"NP4 {s4} vs {t4}, NP3 {s3} vs {t3}",
                    nz,
                )
            )
    return out


def persistence_claims(runs: Sequence[ArenaRun], table: Sequence[ArenaRun]) -> list[Claim]:
    """Turn persistence (beyond the paper) keeps the arena result of the paper's controller
    (``table``: the evaluate runs with the paper's variant)."""
    out = []
    paper = {(r.robot, r.sensor_noise, r.arena_seed): r for r in table if r.variant == "paper"}
    for (rb, nz), rs in _groups(
        [r for r in runs if r.variant == "persistent"], lambda r: (r.robot, r.sensor_noise)
    ).items():
        ps = [paper[(rb, nz, r.arena_seed)] for r in rs if (rb, nz, r.arena_seed) in paper]
        st, pst = sum(r.stuck_time for r in rs), sum(r.stuck_time for r in ps)
        out.append(
            Claim(
                "turn persistence (beyond the paper): stuck in at most "
                f"{MAX_STUCK_ARENAS} arenas, no more stuck time than the paper + 10 s"
                + _tag(rb, nz),
                sum(r.stuck for r in rs) <= MAX_STUCK_ARENAS and st <= pst + 10.0,
                f"{sum(r.stuck for r in rs)} of {len(rs)} stuck, {st:.1f} s (paper {pst:.1f} s); "
                f"ground {sum(r.ground_covered for r in rs):.2f} m²",
                nz,
            )
        )
    return out


# --------------------------------------------------------------------------- scenes, gap
def scene_claims(rows: Sequence[SceneResult]) -> list[Claim]:
    """Figs. 23-25 for each (variant, noise) present."""
    out = []
    for r in rows:
        m, tag = r.summary, f" ({r.variant}, noise {r.sensor_noise:g})"
        if r.scene == "side":
            out.append(
                Claim(
                    "Fig. 23: obstacle at the left middle leg -> NP3 low, I2 ~ 0, I3 = 0, "
                    "forward diagonal to the right, then forward again" + tag,
                    m["steps"] > 0
                    and m["I2"] < 0.2
                    and m["I3"] < 0.2
                    and m["lateral_velocity"] < -1.0
                    and m["forward_velocity"] > 1.0
                    and m["returned_forward"] == 1.0,
                    f"{m['steps']:.0f} steps, I2 {f(m['I2'])}, I3 {f(m['I3'])}, vx "
                    f"{f(m['forward_velocity'], 1)} cm/s, vy {f(m['lateral_velocity'], 1)} cm/s "
                    f"(+ = left), yaw {f(m['yaw_rate'], 1)} deg/s",
                    r.sensor_noise,
                )
            )
        elif r.scene == "front_left":
            out.append(
                Claim(
                    "Fig. 24: obstacle at the front left -> o1_NP4 > 0, I5 = 1, I4 = -1, spot "
                    "turn to the right" + tag,
                    m["steps"] > 0 and m["I5"] > 0.5 and m["I4"] < -0.5 and m["yaw_rate"] < -5.0,
                    f"{m['steps']:.0f} steps, I4 {f(m['I4'])}, I5 {f(m['I5'])}, yaw "
                    f"{f(m['yaw_rate'], 1)} deg/s (- = right)",
                    r.sensor_noise,
                )
            )
            out.append(
                Claim(
                    "Fig. 24: ... then NP4 switches off and the robot walks on" + tag,
                    m["released"] == 1.0,
                    f"turn {m['on']:.0f}-{m['off']:.0f} of {r.trace.steps} steps; NP4 off at "
                    f"the end: {'yes' if m['released'] else 'no'}",
                    r.sensor_noise,
                )
            )
        elif r.scene == "head_on":
            ok = (m["yaw_rate_turn"] < 0) == (m["turn_right"] > 0.5)
            out.append(
                Claim(
                    "Fig. 25: wall met head-on -> both NP4 outputs on, I4 = I5 = 1, walking "
                    "backward, then a spot turn" + tag,
                    m["backward_steps"] > 0
                    and m["forward_velocity_backward"] < -1.0
                    and m["turn_steps"] > 0
                    and abs(m["yaw_rate_turn"]) > 5.0
                    and ok,
                    f"backward {m['backward_steps']:.0f} steps (I4 {f(m['I4_backward'])}, I5 "
                    f"{f(m['I5_backward'])}, vx {f(m['forward_velocity_backward'], 1)} cm/s), "
                    f"turn {'right' if m['turn_right'] > 0.5 else 'left'} "
                    f"{m['turn_steps']:.0f} steps at {f(m['yaw_rate_turn'], 1)} deg/s",
                    r.sensor_noise,
                )
            )
            out.append(
                Claim(
                    "Fig. 25: ... then NP4 switches off and the robot walks on" + tag,
                    m["released"] == 1.0,
                    f"reaction {m['on']:.0f}-{m['off']:.0f} of {r.trace.steps} steps; NP4 off "
                    f"at the end: {'yes' if m['released'] else 'no'}",
                    r.sensor_noise,
                )
            )
    return out


def gap_claims(rows: Sequence[GapResult]) -> list[Claim]:
    """The gap trap (beyond the paper), per noise level."""
    out = []
    for nz, rs in _groups(rows, lambda r: r.sensor_noise).items():
        by = {r.controller: r for r in rs}
        p, q = by.get("paper"), by.get("persistent")
        if p is not None:
            out.append(
                Claim(
                    f"gap trap: the paper's NP4 is stuck in front of the gap (noise {nz:g})",
                    p.stuck,
                    f"stuck {p.stuck_time:.1f} of {p.seconds:g} s, NP4 switches "
                    f"{p.np4_switches}, net displacement {p.distance:.2f} m",
                    nz,
                )
            )
        if p is not None and q is not None:
            out.append(
                Claim(
                    f"gap trap: turn persistence leaves the gap (noise {nz:g})",
                    not q.stuck and q.distance > 1.0,
                    f"stuck {q.stuck_time:.1f} s (paper {p.stuck_time:.1f} s), net "
                    f"displacement {q.distance:.2f} m, held turns {q.turn_locks}",
                    nz,
                )
            )
    return out


def counts(claims: Sequence[Claim]) -> tuple[int, int]:
    """(holding, total)."""
    return int(np.sum([c.holds for c in claims])), len(claims)
