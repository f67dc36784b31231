"""The one episode loop of the project: :func:`run_episode` -> :class:`~.trace.Trace`.

Every experiment, figure, command and test that runs one episode in one env runs it here, so
that they all measure the same way (:mod:`amos_gym.rollout.metrics`); the trace is recorded by
the one :class:`~.recorder.Recorder` from what ``reset`` and ``step`` return. Frames go straight
to a video file when one is asked for, so long runs do not fill memory.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.rollout.recorder import Recorder
from amos_gym.rollout.trace import Trace

_ROW = np.zeros(1, dtype=np.intp)


def check_reach(env: gym.Env, policy: Any) -> None:
    """ValueError if ``policy``'s controller writes its actions for another CTr map than
    ``env``'s (the option ``ctr_reach``; the leg reflexes' motor stage needs the env's)."""
    ctrl = getattr(policy, "controller", None)
    want = getattr(ctrl, "ctr_reach", None)
    rows = getattr(env.unwrapped, "rows", None)
    have = getattr(getattr(rows, "scenario", None), "ctr_reach", None)
    if want is not None and have is not None and tuple(want) != tuple(have):
        raise ValueError(
            f"the policy's controller maps its actions for ctr_reach={tuple(want)} but the env "
            f"has ctr_reach={tuple(have)}: make the env with ctr_reach={tuple(want)} (the leg "
            "reflexes imply motor_stage.REFLEX_REACH) or give the policy ctr_reach="
            f"{tuple(have)}"
        )


def run_episode(
    env: gym.Env,
    policy: Any,
    seed: int | None,
    steps: int | None = None,
    *,
    options: Mapping[str, Any] | None = None,
    phase: int | None = None,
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
    ``phase`` seeds the CPG's start (``policy.reset(seed=phase)``, as the ``phases`` of
    :func:`~amos_gym.rollout.evaluate`); ``observations`` records the observation groups; a
    policy whose controller has ``preprocessing()`` (the sensor-driven one) has its NP1..NP4
    and I1..I5 signals recorded.
    """
    check_reach(env, policy)
    obs, info = env.reset(seed=seed, options=dict(options) if options else None)
    if phase is None:
        policy.reset()
    else:
        policy.reset(seed=phase)
    structure = env.unwrapped.observation_structure if observations else None
    recorder = Recorder(info, structure=structure, actions=True, capacity=steps or 256)
    signals: dict[str, list[float]] = {}
    labels: list[str] = []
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
            action, _ = policy.predict(obs, deterministic=True)
            obs, reward, terminated, truncated, info = env.step(action)
            ended = recorder.record(_ROW, obs, reward, terminated, truncated, info, action)
            labels.append(label)
            if pre is not None:
                for name, v in pre().items():
                    signals.setdefault(name, []).append(float(v[0]))
            if writer is not None and k % video_every == 0:
                writer.append_data(env.render())
            if ended[0]:
                break
    finally:
        if writer is not None:
            writer.close()
    (trace,) = recorder.traces()
    trace.signals = {name: np.array(v) for name, v in signals.items()}
    trace.labels = labels
    return trace
