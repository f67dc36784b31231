"""Fig. 25 swept: a wall met head-on at a grid of distances and approach angles.

The Fig. 25 scene of :mod:`.reactive_scenes` puts one ``WALL`` down at a single pose (0.24 m
ahead of the trunk centre, 5 deg off square). Here the same wall, with the same timing
(``SCENES["head_on"]``: put down at its ``place_step`` of a run of its ``steps``), is put at
each distance of :data:`DISTANCES` on the heading line and turned by each angle of
:data:`ANGLES`; every run goes through :func:`amos_gym.rollout.run_episode` on a
:class:`~.reactive_scenes.PlaceObstacles` env, is measured by
:func:`~.reactive_scenes.scene_summary` (``"head_on"``) and classified by :func:`classify`.

``python -m amos_gym.experiments.fig25_sweep --markdown > docs/fig25_sweep.md``
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.experiments import reactive_scenes as rs
from amos_gym.experiments.reactive_obstacles import make_policy
from amos_gym.records import code_version
from amos_gym.rollout import run_episode

COMMAND = "python -m amos_gym.experiments.fig25_sweep --markdown > docs/fig25_sweep.md"
SCENE = "head_on"
#: Wall centre ahead of the trunk centre on the heading line (m).
DISTANCES: tuple[float, ...] = tuple(round(0.16 + 0.02 * i, 2) for i in range(11))
#: Wall turned by this angle (deg) from square to the heading (+: anticlockwise seen from
#: above, so its left end is the nearer one).
ANGLES: tuple[int, ...] = tuple(range(-40, 41, 10))
NOISES: tuple[float, ...] = (0.0, 0.05)
WALL_KIND = rs.SCENES[SCENE]["obstacles"][0][0]
PLACE_STEP: int = rs.SCENES[SCENE]["place_step"]
STEPS: int = rs.SCENES[SCENE]["steps"]

CODES = {
    "B": "backward walking: both NP4 outputs on, I4 and I5 > 0 over those steps, and the trunk "
    "moving backward over them (mean forward velocity < 0, taken `MOTION_LAG` steps later)",
    "L": "no backward walking; a spot turn to the left (one NP4 output on: I4 > 0)",
    "R": "no backward walking; a spot turn to the right (one NP4 output on: I5 > 0)",
    "-": "no reaction: NP4 stays off",
    "C": "collision: the wall touches the robot on the step it is put down (the pose lies "
    "inside the robot's reach); the reaction is not classified",
}


def wall(distance: float, angle_deg: float) -> rs.Obstacle:
    """The Fig. 25 wall ``distance`` m ahead of the trunk centre, turned by ``angle_deg``."""
    return (WALL_KIND, float(distance), 0.0, math.pi / 2 + math.radians(angle_deg))


@dataclass
class Cell:
    """One pose of the sweep: its class and the numbers behind it."""

    distance: float
    angle: float
    code: str
    backward_steps: int
    turn_steps: int
    contact_steps: int  # steps in contact with the wall after it is put down
    summary: dict[str, float]

    @property
    def reaction(self) -> str:
        """The code the controller's reaction would get if contact were ignored."""
        return classify(self.summary)


def classify(summary: dict[str, float], contact_at_place: bool = False) -> str:
    """The code of :data:`CODES` for a :func:`~.reactive_scenes.scene_summary` of ``head_on``
    (``contact_at_place``: the wall touched the robot on the step it was put down)."""
    if contact_at_place:
        return "C"
    if (
        summary["backward_steps"] > 0
        and summary["I4_backward"] > 0
        and summary["I5_backward"] > 0
        and summary["forward_velocity_backward"] < 0
    ):
        return "B"
    if summary["turn_steps"] > 0:
        return "R" if summary["turn_right"] > 0.5 else "L"
    return "-"


def run_cell(env, policy, distance: float, angle: float, seed: int = 0) -> Cell:
    """One pose in ``env`` (from :func:`~.reactive_scenes.scene_env`, reused between poses:
    every run starts from ``reset``, which empties the arena and rewinds the placing step)."""
    env.obstacles = [wall(distance, angle)]
    tr = run_episode(env, policy, seed)
    s = rs.scene_summary(tr, SCENE, PLACE_STEP)
    hit = np.asarray(tr.info["in_collision"], dtype=bool)
    # info[k] is the state after the physics of step k; the wall is put down before step
    # PLACE_STEP's physics, so info[PLACE_STEP] is its first contact reading
    at_place = bool(hit[PLACE_STEP]) if hit.size > PLACE_STEP else False
    return Cell(
        float(distance), float(angle), classify(s, at_place), int(s["backward_steps"]),
        int(s["turn_steps"]), int(hit[PLACE_STEP:].sum()), s,
    )  # fmt: skip


def sweep(
    distances: Sequence[float] = DISTANCES,
    angles: Sequence[float] = ANGLES,
    sensor_noise: float = 0.0,
    seed: int = 0,
    robot: str = "wd06",
    variant: str = "paper",
) -> dict[tuple[float, float], Cell]:
    """Every (distance, angle) pose, one run each (reset seed ``seed``)."""
    env = rs.scene_env([wall(distances[0], angles[0])], PLACE_STEP, STEPS, robot, sensor_noise)
    try:
        pol = make_policy(env, variant)
        return {
            (float(d), float(a)): run_cell(env, pol, d, a, seed) for d in distances for a in angles
        }
    finally:
        env.close()


# --------------------------------------------------------------------------- markdown
def grid(cells: dict[tuple[float, float], Cell], value=lambda c: c.code) -> str:
    """A markdown grid: rows distance, columns angle, cells ``value(cell)``."""
    ds = sorted({d for d, _ in cells})
    angs = sorted({a for _, a in cells})
    head = "| distance \\ angle | " + " | ".join(f"{a:+.0f}°" for a in angs) + " |"
    lines = [head, "|---|" + "|".join([":-:"] * len(angs)) + "|"]
    for d in ds:
        lines.append(f"| {d:.2f} m | " + " | ".join(str(value(cells[(d, a)])) for a in angs) + " |")
    return "\n".join(lines) + "\n"


def _ranges(xs: Sequence[float]) -> str:
    if not xs:
        return "none"
    return ", ".join(f"{x:.2f}" for x in xs) + " m"


def headline(cells: dict[tuple[float, float], Cell]) -> str:
    n = len(cells)
    counts = {k: sum(c.code == k for c in cells.values()) for k in CODES}
    at0 = [d for (d, a), c in sorted(cells.items()) if a == 0 and c.code == "B"]
    angs = sorted({a for (_, a), c in cells.items() if c.code == "B"})
    parts = ", ".join(f"{k} {counts[k]}" for k in CODES)
    rb = sum(c.reaction == "B" for c in cells.values())
    rb0 = [d for (d, a), c in sorted(cells.items()) if a == 0 and c.reaction == "B"]
    return (
        f"backward walking in {counts['B']} of {n} poses ({parts}); distances where it appears "
        f"at 0°: {_ranges(at0)}; angles where it appears at all: "
        + (", ".join(f"{a:+.0f}°" for a in angs) if angs else "none")
        + f". With contact ignored (the C poses classified by their reaction), the controller "
        f"walks backward in {rb} of {n} poses; at 0° at {_ranges(rb0)}"
    )


def markdown(tables: dict[float, dict[tuple[float, float], Cell]], command: str = COMMAND) -> str:
    dt = CONTROL_DT
    out = [
        "# Fig. 25 swept: backward walking at a wall met head-on",
        "",
        f"Generated by `{command}` from code version `{code_version()}` "
        "(`git describe --always --dirty`). AMOS-WD06 (`AmosWD06Obstacles-v0`, arena emptied), "
        "the paper's parameters (variant `paper`, `SensorDrivenPolicy`), reset seed 0. "
        f"One `{WALL_KIND}` obstacle (the Fig. 25 wall of `reactive_scenes.SCENES['head_on']`) "
        f"is put down at step {PLACE_STEP} ({PLACE_STEP * dt:.1f} s) of a "
        f"{STEPS}-step run ({STEPS * dt:.1f} s, i.e. {(STEPS - PLACE_STEP) * dt:.1f} s after "
        "the wall appears), its centre *distance* m ahead of the trunk centre on the heading "
        "line, turned by *angle* from square to the heading (+: anticlockwise seen from above, "
        "the wall's left end nearer; the Fig. 25 scene is 0.24 m, +5°). Each run goes through "
        "`amos_gym.rollout.run_episode` on `reactive_scenes.PlaceObstacles` and is measured by "
        "`reactive_scenes.scene_summary(trace, 'head_on', ...)`. "
        "Every pose is met at the same gait phase (the same reset seed and placing step), so "
        "the C poses are those whose wall lands on a leg at that phase. "
        "Test: `tests/experiments/test_fig25_sweep.py`.",
        "",
        "Legend:",
        "",
    ]
    out += [f"- **{k}**: {v}" for k, v in CODES.items()]
    for noise, cells in tables.items():
        out += [
            "",
            f"## Sensor noise {noise:g}",
            "",
            f"Summary: {headline(cells)}. NP4 off again at the end of the run (the robot walks "
            f"on) in {sum(c.summary['released'] == 1.0 for c in cells.values())} of "
            f"{len(cells)} poses.",
            "",
            grid(cells),
            "The numbers behind each cell: *reaction* (the code with contact ignored) "
            "*backward steps* (both NP4 outputs on) / *turn steps* (one on, after them) / "
            "*contact steps* (the robot touching the wall, from the step it is put down):",
            "",
            grid(
                cells,
                lambda c: f"{c.reaction} {c.backward_steps}/{c.turn_steps}/{c.contact_steps}",
            ),
        ]
    return "\n".join(out).rstrip() + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--markdown", action="store_true", help="write docs/fig25_sweep.md")
    ap.add_argument("--noise", type=float, nargs="*", default=list(NOISES))
    args = ap.parse_args(argv)
    tables = {float(n): sweep(sensor_noise=n) for n in args.noise}
    if args.markdown:
        sys.stdout.write(markdown(tables))
    else:
        for n, cells in tables.items():
            print(f"sensor noise {n:g}: {headline(cells)}")
            print(grid(cells))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
