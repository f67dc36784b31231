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

``python -m amos_gym.experiments.reward_window`` prints the window sweep (WD06, command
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


if __name__ == "__main__":
    print(table())
    print()
    print(command_table())
