"""Gymnasium environments of AMOS-WD06 and AMOS-WD08.

``register_envs()`` (called on ``import amos_gym``) registers, for each robot ``WD06`` / ``WD08``:

==========================  ==========================================  ==========  ========
id                          task (class)                                max steps   seconds
==========================  ==========================================  ==========  ========
``AmosWD06-v1``             walking after a command (``AmosWalkEnv``)   1000        40
``AmosWD06Obstacles-v0``    seeded obstacle arenas (``AmosObstaclesEnv``) 1500      60
``AmosWD06Escape-v0``       pursuer from behind (``AmosEscapeEnv``)     750         30
``AmosWD06Reflex-v0``       turned upside down (``AmosReflexEnv``)      500         20
``AmosWD06Rough-v0``        seeded uneven ground (``AmosRoughEnv``)     1000        40
``AmosWD06-v0``             legacy: walking with reward v0              1000        40
==========================  ==========================================  ==========  ========

and the same with ``WD08``. ``env_ids()`` lists the current ids (the first five rows);
``legacy_ids()`` the superseded ones that stay registered so that old records reproduce bit for
bit: ``AmosWD06-v0`` / ``AmosWD08-v0``, the walking task with ``reward_version=0`` (standing
still earned 63 % of the paper's forward gait's return; ``docs/changelog.md``).

Control runs at 25 Hz (dt = 0.04 s). ``gym.make_vec(id, num_envs=N)`` returns the batched
:class:`~amos_gym.envs.vector.AmosVectorEnv` of the id (one process, the envs' own step on N
rows).
"""

from __future__ import annotations

import gymnasium as gym

#: Task suffix -> (entry point, vector entry point, max_episode_steps).
TASKS: dict[str, tuple[str, str, int]] = {
    "": ("amos_gym.envs.walk:AmosWalkEnv", "amos_gym.envs.vector:AmosVectorEnv", 1000),
    "Obstacles": (
        "amos_gym.envs.obstacles:AmosObstaclesEnv",
        "amos_gym.envs.vector:AmosObstaclesVectorEnv",
        1500,
    ),
    "Escape": (
        "amos_gym.envs.escape:AmosEscapeEnv",
        "amos_gym.envs.vector:AmosEscapeVectorEnv",
        750,
    ),
    "Reflex": (
        "amos_gym.envs.reflex:AmosReflexEnv",
        "amos_gym.envs.vector:AmosReflexVectorEnv",
        500,
    ),
    "Rough": (
        "amos_gym.envs.rough:AmosRoughEnv",
        "amos_gym.envs.vector:AmosRoughVectorEnv",
        1000,
    ),
}
ROBOTS: tuple[str, ...] = ("wd06", "wd08")
#: Task suffix -> its current version (the walking task's reward v1 made it -v1).
VERSIONS: dict[str, int] = {"": 1}
#: Task suffix -> {superseded version: the kwargs that keep its results}.
LEGACY: dict[str, dict[int, dict[str, object]]] = {"": {0: {"reward_version": 0}}}


def env_ids() -> list[str]:
    """Every current id, e.g. ``AmosWD06-v1``, ``AmosWD06Obstacles-v0``."""
    return [
        f"Amos{robot.upper()}{task}-v{VERSIONS.get(task, 0)}" for task in TASKS for robot in ROBOTS
    ]


def legacy_ids() -> list[str]:
    """The superseded ids, still registered with their old results: ``AmosWD06-v0``, ..."""
    return [
        f"Amos{robot.upper()}{task}-v{version}"
        for task, versions in LEGACY.items()
        for version in versions
        for robot in ROBOTS
    ]


def register_envs() -> None:
    """Register the environment ids (current and legacy) with Gymnasium (idempotent)."""
    for task, (entry_point, vector_entry_point, steps) in TASKS.items():
        versions = {VERSIONS.get(task, 0): {}, **LEGACY.get(task, {})}
        for version, extra in versions.items():
            for robot in ROBOTS:
                env_id = f"Amos{robot.upper()}{task}-v{version}"
                if env_id in gym.registry:
                    continue
                gym.register(
                    id=env_id,
                    entry_point=entry_point,
                    vector_entry_point=vector_entry_point,
                    max_episode_steps=steps,
                    kwargs={"robot": robot, **extra},
                )
