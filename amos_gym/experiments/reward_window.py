"""The walking reward against behaviours: which one each reward version and window scores highest.

``AmosWalkEnv`` tracks the commanded velocity through Gaussian kernels of the velocities averaged
over ``velocity_window``. Within a control step a walking trunk lurches, so a kernel on per-step
velocities (``velocity_window=0``) scores standing still above walking at the command. With the
1 s window, reward v0 (``AmosWD06-v0``) still paid standing still 63 % of the paper's forward
gait's return (the yaw term in full, the linear kernel 24 %), and SAC learned to stand; reward
v1 (``AmosWD06-v1``) gates both tracking terms by the motion that standing cannot show
(``docs/changelog.md``).

Behaviours: a paper gait (``LocomotionPolicy(robot, pattern=...)``, any Table 1 pattern name),
``stand`` (the start posture held, :class:`~amos_gym.control.StandPolicy`) and ``zero`` (the
zero action: the servos go to the middle of their ranges and the robot stands there).

``python -m amos_gym.experiments.reward_window --out docs/reward_v1.md`` writes the page of all
the tables below; without ``--out`` it prints the window sweep (WD06, command
``forward``, 10 s, seeds 0..2) for v0 and v1, then standing, the zero action and the command's
own paper gait for every command of :data:`COMMANDS`, both robots, v0 and v1.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from amos_gym.control import LocomotionPolicy, StandPolicy
from amos_gym.rollout import Task, evaluate_policy

WINDOWS = (0.0, 0.2, 0.5, 1.0, 2.0)
BEHAVIOURS = ("forward", "backward", "marching", "stand", "zero")
#: The commands of the per-command table (each against its own paper gait).
COMMANDS = ("forward", "backward", "turn_left", "turn_right", "marching", "lar")
VERSIONS = (0, 1)


class Zero:
    """Zero motor outputs on every row: the servos hold the posture of activation 0."""

    def __init__(self, n_actions: int) -> None:
        self.n = n_actions

    def predict(self, obs: np.ndarray, deterministic: bool = True):
        return np.zeros((len(obs), self.n)), None

    def reset(self) -> None:
        pass


#: The old name of :class:`Zero` (it stands, in the zero action's posture).
Stand = Zero


def env_id(robot: str = "wd06", version: int = 1) -> str:
    """The walking id of a robot and reward version, e.g. ``AmosWD06-v1``."""
    return f"Amos{robot.upper()}-v{int(version)}"


def _maker(behaviour: str):
    if behaviour == "stand":
        return StandPolicy.for_rows
    if behaviour == "zero":
        return lambda rows: Zero(rows.actuation.n)
    return lambda rows: LocomotionPolicy(rows.robot.name, pattern=behaviour)


def returns(
    window: float = 1.0,
    seeds: Sequence[int] = (0, 1, 2),
    seconds: float = 10.0,
    *,
    version: int = 0,
    robot: str = "wd06",
    command: str = "forward",
    behaviours: Sequence[str] = BEHAVIOURS,
    options: Sequence[dict] | None = None,
) -> dict[str, float]:
    """``{behaviour: mean return}`` on the walking id of ``robot`` and reward ``version`` with
    ``command`` and ``velocity_window=window`` (``options``: reset options, one per seed)."""
    kwargs = {"velocity_window": window, "command": command}
    task = Task(env_id(robot, version), seconds, "forward", "episode_return", kwargs)
    out = {}
    for b in behaviours:
        ev = evaluate_policy(task, _maker(b), seeds, options=options)
        out[b] = float(ev.metrics["episode_return"].mean())
    return out


def table(windows: Sequence[float] = WINDOWS, versions: Sequence[int] = VERSIONS) -> str:
    """The window sweep as a markdown table (WD06, command ``forward``, 10 s, seeds 0..2)."""
    lines = ["| reward | velocity_window (s) | " + " | ".join(BEHAVIOURS) + " |",
             "|" + "---|" * (len(BEHAVIOURS) + 2)]  # fmt: skip
    for v in versions:
        for w in windows:
            r = returns(w, version=v)
            row = " | ".join(f"{r[b]:.1f}" for b in BEHAVIOURS)
            lines.append(f"| v{v} | {w:g} | {row} |")
    return "\n".join(lines)


def command_table(
    commands: Sequence[str] = COMMANDS,
    robots: Sequence[str] = ("wd06", "wd08"),
    versions: Sequence[int] = VERSIONS,
    seconds: float = 10.0,
) -> str:
    """Standing, the zero action and the command's paper gait under each command, as a markdown
    table (1 s window, seeds 0..2); the last columns are the first two as % of the gait."""
    lines = ["| robot | reward | command | stand | zero | paper gait | stand % | zero % |",
             "|" + "---|" * 8]  # fmt: skip
    for robot in robots:
        for v in versions:
            for c in commands:
                r = returns(
                    seconds=seconds, version=v, robot=robot, command=c,
                    behaviours=("stand", "zero", c),
                )  # fmt: skip
                g = r[c]
                lines.append(
                    f"| {robot.upper()} | v{v} | {c} | {r['stand']:.1f} | {r['zero']:.1f} | "
                    f"{g:.1f} | {100 * r['stand'] / g:.0f} | {100 * r['zero'] / g:.0f} |"
                )
    return "\n".join(lines)


def long_table(robots: Sequence[str] = ("wd06", "wd08"), seconds: float = 40.0) -> str:
    """Standing, the zero action and the forward, backward and marching gaits under command
    ``forward`` over the registered episode length, v0 and v1 (seeds 0..2)."""
    gaits = ("stand", "zero", "forward", "backward", "marching")
    lines = ["| robot | reward | " + " | ".join(gaits) + " |", "|" + "---|" * (len(gaits) + 2)]
    for robot in robots:
        for v in VERSIONS:
            r = returns(seconds=seconds, version=v, robot=robot, behaviours=gaits)
            lines.append(f"| {robot.upper()} | v{v} | " + " | ".join(f"{r[b]:.1f}" for b in gaits)
                         + " |")  # fmt: skip
    return "\n".join(lines)


#: The stepping constants swept: (stepping_window s, min_swing s); the defaults are (3, 0.2).
STEPPING = ((2.0, 0.2), (3.0, 0.2), (4.0, 0.2), (3.0, 0.12), (3.0, 0.32))


def stepping_table(robots: Sequence[str] = ("wd06", "wd08"), seconds: float = 10.0) -> str:
    """Reward v1 under command ``marching``: the paper's marching gait and the zero action for
    each (stepping_window, min_swing) of :data:`STEPPING` (seeds 0..2)."""
    lines = ["| robot | stepping_window (s) | min_swing (s) | marching gait | zero |",
             "|" + "---|" * 5]  # fmt: skip
    for robot in robots:
        for window, swing in STEPPING:
            kw = {"velocity_window": 1.0, "command": "marching", "stepping_window": window,
                  "min_swing": swing}  # fmt: skip
            task = Task(env_id(robot, 1), seconds, "forward", "episode_return", kw)
            r = {b: float(evaluate_policy(task, _maker(b), (0, 1, 2)).metrics["episode_return"]
                          .mean()) for b in ("marching", "zero")}  # fmt: skip
            lines.append(f"| {robot.upper()} | {window:g} | {swing:g} | {r['marching']:.1f} | "
                         f"{r['zero']:.1f} |")  # fmt: skip
    return "\n".join(lines)


def page(out: str) -> str:
    """The whole generated page (``docs/reward_v1.md``)."""
    return "\n".join([
        "# Walking reward v1 against v0: the measurements",
        "",
        f"Generated by `python -m amos_gym.experiments.reward_window --out {out}`; do not edit by "
        "hand. Returns of the walking ids (`AmosWD06-v1`/`-v0`, `AmosWD08-v1`/`-v0`), 1 s "
        "velocity window, seeds 0..2; `stand` is the start posture held (`StandPolicy`), `zero` "
        "the zero action. The changes and their reasons: `docs/changelog.md`.",
        "",
        "## Each command against its own paper gait (10 s)",
        "",
        command_table(),
        "",
        "## Command `forward` over the registered 40 s",
        "",
        long_table(),
        "",
        "## The velocity window (WD06, command `forward`, 10 s)",
        "",
        table(),
        "",
        "## The stepping constants (reward v1, command `marching`, 10 s)",
        "",
        "A leg steps while its last two touchdowns after at least `min_swing` off the ground lie "
        "within `stepping_window`; the defaults are 3 s and 0.2 s.",
        "",
        stepping_table(),
        "",
    ])  # fmt: skip


if __name__ == "__main__":
    import argparse

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", help="write the page (e.g. docs/reward_v1.md) instead of printing")
    a = p.parse_args()
    if a.out:
        from pathlib import Path

        Path(a.out).write_text(page(a.out))
        print(f"wrote {a.out}")
    else:
        print(table())
        print()
        print(command_table())
