"""The one episode loop of the project: :func:`run_episode` -> :class:`~.trace.Trace`.

Every experiment, figure, command and test that runs one episode in one env runs it here, so
that they all measure the same way (:mod:`amos_gym.rollout.metrics`). Frames go straight to a
video file when one is asked for, so long runs do not fill memory.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.rollout.trace import STEP_INFO, Trace


class TraceRecorder:
    """Collects the per-step values of one episode into a :class:`Trace`."""

    def __init__(self, env: gym.Env, info: Mapping[str, Any], observations: bool) -> None:
        u = env.unwrapped
        self.u = u
        self.structure = dict(u.observation_structure) if observations else {}
        self.start = np.array([info["x_position"], info["y_position"], info["z_position"]])
        self.start_yaw = float(info["yaw"])
        self.position: list[tuple[float, float, float]] = []
        self.yaw: list[float] = []
        self.reward: list[float] = []
        self.info: dict[str, list[float]] = {k: [] for k in STEP_INFO}
        self.contacts: list[np.ndarray] = []
        self.actions: list[np.ndarray] = []
        self.obs: dict[str, list[np.ndarray]] = {k: [] for k in self.structure}
        self.signals: dict[str, list[float]] = {}
        self.labels: list[str] = []
        self.terminated = self.truncated = self.diverged = False

    def add(self, a: np.ndarray, obs: np.ndarray, reward: float, info: Mapping[str, Any]) -> None:
        self.position.append((info["x_position"], info["y_position"], info["z_position"]))
        self.yaw.append(info["yaw"])
        self.reward.append(reward)
        for k in STEP_INFO:
            self.info[k].append(float(info.get(k, 0.0)))
        self.contacts.append(self.u.reading("foot_contacts"))
        self.actions.append(np.array(a, dtype=np.float64))
        for k, sl in self.structure.items():
            self.obs[k].append(obs[sl].copy())

    def trace(self) -> Trace:
        u = self.u
        nl = len(u.leg_names)
        return Trace(
            robot=u.robot.name,
            dt=float(u.dt),
            mass=float(u.mass),
            gravity=float(u.rows.index.gravity),
            action_names=tuple(u.action_names),
            leg_names=tuple(u.leg_names),
            start_position=self.start,
            start_yaw=self.start_yaw,
            position=np.array(self.position, dtype=float).reshape(-1, 3),
            yaw=np.array(self.yaw, dtype=float),
            reward=np.array(self.reward, dtype=float),
            info={k: np.array(v, dtype=float) for k, v in self.info.items()},
            foot_contacts=np.array(self.contacts, dtype=float).reshape(-1, nl),
            terminated=self.terminated,
            truncated=self.truncated,
            diverged=self.diverged,
            actions=np.array(self.actions, dtype=float).reshape(-1, len(u.action_names)),
            observations={k: np.array(v) for k, v in self.obs.items()},
            signals={k: np.array(v) for k, v in self.signals.items()},
            labels=self.labels,
        )


def run_episode(
    env: gym.Env,
    policy: Any,
    seed: int | None,
    steps: int | None = None,
    *,
    options: Mapping[str, Any] | None = None,
    observations: bool = True,
    video: str | Path | None = None,
    video_every: int = 1,
    schedule: Sequence[tuple[int, str]] | None = None,
    progress: bool = False,
) -> Trace:
    """Run ``policy`` (SB3's ``predict`` interface) in ``env`` from ``env.reset(seed=seed)``.

    The episode ends when the env terminates or truncates, or after ``steps`` control steps.
    ``schedule`` switches the patterns of a locomotion policy (``[(step, pattern), ...]``, as in
    Figs. 12-16); ``video`` writes the frames of ``env.render()`` (``render_mode="rgb_array"``)
    to a file, every ``video_every``-th step (the frame rate scaled to match);
    ``observations`` records the observation groups; a policy whose controller has
    ``preprocessing()`` (the sensor-driven one) has its NP1..NP4 and I1..I5 signals recorded.
    """
    obs, info = env.reset(seed=seed, options=dict(options) if options else None)
    policy.reset()
    rec = TraceRecorder(env, info, observations)
    todo = dict(schedule or [])
    writer = None
    if video is not None:
        import imageio.v2 as imageio

        Path(video).parent.mkdir(parents=True, exist_ok=True)
        fps = max(1, round(1.0 / env.unwrapped.dt / video_every))
        writer = imageio.get_writer(str(video), fps=fps, macro_block_size=8)
    it: Any = range(steps) if steps is not None else itertools.count()
    if progress:
        from tqdm import tqdm

        it = tqdm(it, total=steps, desc="simulating", unit="step", disable=None)
    label = ""
    pre = getattr(getattr(policy, "controller", None), "preprocessing", None)
    try:
        for k in it:
            if k in todo:
                policy.set_pattern(todo[k])
                label = todo[k]
            a, _ = policy.predict(obs, deterministic=True)
            obs, reward, term, trunc, info = env.step(a)
            rec.add(a, obs, float(reward), info)
            rec.labels.append(label)
            if pre is not None:
                for name, v in pre().items():
                    rec.signals.setdefault(name, []).append(float(v[0]))
            if writer is not None and k % video_every == 0:
                writer.append_data(env.render())
            if term or trunc:
                rec.terminated, rec.truncated = bool(term), bool(trunc)
                rec.diverged = bool(info.get("diverged", False))
                break
    finally:
        if writer is not None:
            writer.close()
    return rec.trace()
