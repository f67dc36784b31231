"""Gymnasium environments of AMOS-WD06 and AMOS-WD08.

``register_envs()`` (called on ``import amos_gym``) registers, for each robot ``WD06`` / ``WD08``:

==========================  ==========================================  ==========  ========
id                          task (class)                                max steps   seconds
==========================  ==========================================  ==========  ========
``AmosWD06-v0``             walking after a command (``AmosWalkEnv``)   1000        40
``AmosWD06Obstacles-v0``    seeded obstacle arenas (``AmosObstaclesEnv``) 1500      60
``AmosWD06Escape-v0``       pursuer from behind (``AmosEscapeEnv``)     750         30
``AmosWD06Reflex-v0``       turned upside down (``AmosReflexEnv``)      500         20
``AmosWD06Rough-v0``        seeded uneven ground (``AmosRoughEnv``)     1000        40
==========================  ==========================================  ==========  ========

and the same with ``WD08``. Control runs at 25 Hz (dt = 0.04 s). ``gym.make_vec(id, num_envs=N)``
returns the batched :class:`~amos_gym.envs.vector.AmosVectorEnv` of the id (one process, the
envs' own step on N rows).
"""

from __future__ import annotations

import gymnasium as gym

#: Registered ids -> (entry point, vector entry point, max_episode_steps).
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


def env_ids() -> list[str]:
    """Every registered id, e.g. ``AmosWD06-v0``."""
    return [f"Amos{robot.upper()}{task}-v0" for task in TASKS for robot in ROBOTS]


def register_envs() -> None:
    """Register the environment ids with Gymnasium (idempotent)."""
    for task, (entry_point, vector_entry_point, steps) in TASKS.items():
        for robot in ROBOTS:
            env_id = f"Amos{robot.upper()}{task}-v0"
            if env_id in gym.registry:
                continue
            gym.register(
                id=env_id,
                entry_point=entry_point,
                vector_entry_point=vector_entry_point,
                max_episode_steps=steps,
                kwargs={"robot": robot},
            )
