"""The reflexes' tuned defaults, re-measured one change at a time: ``docs/reflexes_sweeps.md``.

``python benchmarks/reflex_tuning.py --out docs/reflexes_sweeps.md`` runs, on the rough task's
TRAIN terrains only (``terrain_split="train"``, never the eval split of ``docs/terrain.md``),
with ``sensor_noise=0.05``, seeds 0-7 and 20 s episodes:

- every changed default of the leg reflexes (``docs/reflexes.md``) set back to its former value
  or to a neighbour, one at a time, around the final defaults (preset ``legs``), and the reach
  ``ctr_reach`` above the walking range at 0, 10 and 25 degrees;
- the final table: reflexes off, ``legs`` and (WD06) ``all`` on both robots;
- how often each reflex fires (``reflex_fire.fire``) with the final defaults.

It writes the markdown itself (the numbers are the run's own); progress is the trunk's final x
(m) after 20 s, mean +- std (ddof 1) over the 8 seeds.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import amos_gym  # noqa: F401
from amos_gym.neural import ParameterSet
from amos_gym.neural.motor_stage import REFLEX_REACH
from amos_gym.records import code_version
from amos_gym.rollout import evaluate

sys.path.insert(0, str(Path(__file__).parent))
from reflex_fire import fire
from reflex_sweep import task

COMMAND = "python benchmarks/reflex_tuning.py --out docs/reflexes_sweeps.md"
SEEDS = tuple(range(8))
SECONDS = 20.0
CONDS = ("flat", "blocks2", "blocks3", "steps2", "obst15", "obst25")
#: One change at a time from the final defaults: (label, {parameter: value}).
CHANGES: tuple[tuple[str, dict[str, float]], ...] = (
    ("final defaults", {}),
    ("elev_leak 0.758 (lineage)", {"reflex.elev_leak": 0.7579}),
    ("elev_leak 0.3", {"reflex.elev_leak": 0.3}),
    ("elev_steps 4 (former)", {"reflex.elev_steps": 4.0}),
    ("elev_steps 8", {"reflex.elev_steps": 8.0}),
    ("elev_tc -0.8 (lineage)", {"reflex.elev_tc": -0.8}),
    ("search 0 / 0 (no searching)", {"reflex.search_ctr": 0.0, "reflex.search_fti": 0.0}),
    ("search 1 / 1 (reference)", {"reflex.search_ctr": 1.0, "reflex.search_fti": 1.0}),
)
REACHES = ((REFLEX_REACH[0], 0.0), (REFLEX_REACH[0], 25.0))


def _cell(x: np.ndarray) -> str:
    return f"{x.mean():.2f} +- {x.std(ddof=1):.2f}"


def _params(change: dict[str, float]) -> ParameterSet:
    ps = ParameterSet()
    for k, v in change.items():
        ps[k] = v
    return ps


def changes_table(robot: str) -> list[str]:
    """Progress per change (rows) and condition (columns), preset ``legs``."""
    pop = [_params(c) for _, c in CHANGES]
    cols = {c: evaluate(task(robot, c, SECONDS, "legs"), pop, SEEDS) for c in CONDS}
    rows = [
        (label, [cols[c].metrics["x_position"][i] for c in CONDS])
        for i, (label, _) in enumerate(CHANGES)
    ]
    for below, above in REACHES:
        label = f"ctr_reach ({below:g}, {above:g}) (final: {REFLEX_REACH})"
        evs = [
            evaluate(task(robot, c, SECONDS, "legs", (below, above)), [ParameterSet()], SEEDS)
            for c in CONDS
        ]
        rows.append((label, [e.metrics["x_position"][0] for e in evs]))
    off = [evaluate(task(robot, c, SECONDS, False), [ParameterSet()], SEEDS) for c in CONDS]
    rows.insert(0, ("reflexes off", [e.metrics["x_position"][0] for e in off]))
    head = ["| setting | " + " | ".join(CONDS) + " |", "|---|" + "---|" * len(CONDS)]
    return head + [
        f"| {label} | " + " | ".join(_cell(v) for v in vals) + " |" for label, vals in rows
    ]


def final_table() -> list[str]:
    """Reflexes off, legs and (WD06) all, both robots, final defaults."""
    head = ["| robot | reflexes | " + " | ".join(CONDS) + " |", "|---|---|" + "---|" * len(CONDS)]
    out = []
    for robot, presets in (("wd06", (False, "legs", "all")), ("wd08", (False, "legs"))):
        for preset in presets:
            evs = [
                evaluate(task(robot, c, SECONDS, preset), [ParameterSet()], SEEDS) for c in CONDS
            ]
            cells = " | ".join(_cell(e.metrics["x_position"][0]) for e in evs)
            out.append(f"| {robot.upper()} | {preset or 'off'} | {cells} |")
    return head + out


def firing_table() -> list[str]:
    """Fraction of control steps each reflex fires, per leg (final defaults, 4 seeds)."""
    out = ["| robot | terrain | reflex | fraction per leg |", "|---|---|---|---|"]
    for robot in ("wd06", "wd08"):
        for cond in ("flat", "blocks2", "obst25"):
            legs, s, e = fire(robot, cond)
            for name, frac in (("searching (A > 2)", s), ("elevation (ER > 0.5)", e)):
                cells = " ".join(f"{leg} {v:.2f}" for leg, v in zip(legs, frac, strict=True))
                out.append(f"| {robot.upper()} | {cond} | {name} | {cells} |")
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("docs/reflexes_sweeps.md"))
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    lines = [
        "# The reflexes' tuned defaults, re-measured one change at a time",
        "",
        f"Generated by `{COMMAND}` from code version `{code_version()}`. Train terrains only "
        f'(`terrain_split="train"`), sensor noise 0.05, seeds {SEEDS[0]}-{SEEDS[-1]}, '
        f"{SECONDS:g} s episodes; progress is the trunk's final x (m), mean +- std (ddof 1) over "
        "the 8 seeds. Conditions: flat, random blocks of 2 and 3 cm, 2 cm steps, one obstacle "
        "of 0.15 and 0.25 leg lengths. The design and the history of the tuning are in "
        "`docs/reflexes.md`.",
        "",
    ]
    for robot in ("wd06", "wd08"):
        lines += [f"## {robot.upper()}: one change at a time (preset `legs`)", ""]
        lines += [*changes_table(robot), ""]
    lines += ["## Final defaults", "", *final_table(), ""]
    lines += ["## How often the reflexes fire (final defaults, 4 seeds, 20 s)", ""]
    lines += [*firing_table(), ""]
    lines += [f"Run time: {time.perf_counter() - t0:.0f} s.", ""]
    args.out.write_text("\n".join(lines))
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
