"""Reinforcement-learning contenders: SB3 training that resumes where it stopped, and the
trained agents as batched policies for :func:`amos_gym.rollout.evaluate_policy`.

Training runs on the batched vector env (``n_envs`` rows of one process, :func:`make_venv`),
as SB3 ``VecEnv`` through :mod:`amos_gym.envs.sb3`. A training folder holds ``checkpoint/``
(``model.zip``, the SAC replay buffer, the ``VecNormalize`` statistics and ``state.json`` with
the steps and wall time done, each written to a temporary file and renamed into place),
``monitor/seg<k>/`` (the ``VecMonitor`` file, in SB3's ``Monitor`` format, one segment per
start or resume), ``snapshots/<steps>/`` (``model.zip``, ``vecnormalize.pkl`` and
``state.json`` with the env steps and wall time: the model after the first update that
reached each snapshot's env steps) and, once finished, ``model.zip``, ``vecnormalize.pkl`` and
``done.json``. A resumed run loads the last checkpoint and trains the remaining steps; the
environments restart their episodes, so a resumed run is not bit-identical to an uninterrupted
one (SB3 does not save the envs' state).
"""

from __future__ import annotations

import csv
import json
import os
import pickle
import time
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench.residual import SCALE, ResidualPolicy, ResidualWrapper, make_controller
from amos_gym.bench.zoo import Hyperparams
from amos_gym.records import replace, write_json

CHECKPOINT = "checkpoint"


#: Physics threads of a training env: one, as each bench job has one core (``workers``).
THREADS = 1


def make_venv(
    hp: Hyperparams, env_kwargs: dict[str, Any], steps: int, seed: int, monitor: Path | None
) -> Any:
    """The training env of ``hp``: the batched vector env of ``hp.n_envs`` rows
    (:func:`~amos_gym.envs.sb3.make_sb3_vec_env`, episodes of ``steps``), behind the vector
    form of ``hp``'s wrappers, seeded ``seed + i`` per row, and SB3's ``VecMonitor`` writing
    ``monitor/vec.monitor.csv`` (the ``Monitor`` format :func:`learning_curve` reads)."""
    from stable_baselines3.common.vec_env import VecMonitor

    import amos_gym  # noqa: F401  (registers the ids in this process)
    from amos_gym.envs.sb3 import make_sb3_vec_env

    venv = make_sb3_vec_env(hp.env_id, hp.n_envs, seed=seed, wrappers=hp.vector_wrappers(),
                            max_episode_steps=steps, threads=THREADS, **env_kwargs)  # fmt: skip
    if monitor is None:
        return VecMonitor(venv)
    monitor.mkdir(parents=True, exist_ok=True)
    return VecMonitor(venv, filename=str(monitor / "vec"))


def train(
    out: str | Path,
    hp: Hyperparams,
    env_kwargs: dict[str, Any],
    episode_steps: int,
    seed: int,
    budget: int,
    checkpoint_every: int = 20_000,
    env_seed: int | None = None,
    snapshots: list[int] | tuple[int, ...] = (),
) -> dict[str, Any]:
    """Train ``hp``'s algorithm for ``budget`` env steps (or finish a stopped run) in ``out``;
    returns ``done.json``'s content (env steps used, wall time, the snapshots kept). ``seed``
    seeds the learner; the envs' rows are seeded ``env_seed + 10_000 * segment + i`` (default
    ``env_seed = seed``), so a resumed segment plays new episodes. ``snapshots``: env steps at
    which the model is kept in ``snapshots/<steps>/``."""
    import torch
    from stable_baselines3.common.vec_env import VecNormalize

    out = Path(out)
    done = out / "done.json"
    if done.is_file():
        return json.loads(done.read_text())
    torch.set_num_threads(1)
    ck = out / CHECKPOINT
    ck.mkdir(parents=True, exist_ok=True)
    state = json.loads((ck / "state.json").read_text()) if (ck / "state.json").is_file() else {}
    segment = int(state.get("segments", 0))
    base = seed if env_seed is None else int(env_seed)
    venv = make_venv(hp, env_kwargs, episode_steps, base + 10_000 * segment,
                     out / "monitor" / f"seg{segment}")  # fmt: skip
    cls = hp.algo_class()
    resumed = (ck / "model.zip").is_file()
    if hp.normalize is not None:
        if resumed:
            with open(ck / "vecnormalize.pkl", "rb") as f:  # our own checkpoint
                norm = pickle.load(f)
            norm.set_venv(venv)
            venv = norm
        else:
            venv = VecNormalize(venv, gamma=hp.kwargs.get("gamma", 0.99), **hp.normalize)
    if resumed:
        model = cls.load(ck / "model.zip", env=venv, device="cpu")
        if (ck / "replay_buffer.pkl").is_file():
            model.load_replay_buffer(ck / "replay_buffer.pkl")
    else:
        model = cls(hp.policy, venv, seed=seed, device="cpu", verbose=0, **hp.kwargs)
    wall = float(state.get("wall_time", 0.0))
    cpu = float(state.get("cpu_time", 0.0))
    chunk = max(int(checkpoint_every), 1)
    kept = sorted(int(s) for s in snapshots if s < budget)
    while model.num_timesteps < budget:
        due = [s for s in kept if s > model.num_timesteps]
        stop = min([model.num_timesteps + chunk, budget, *due[:1]])
        t0, c0 = time.perf_counter(), time.process_time()
        model.learn(stop - model.num_timesteps, reset_num_timesteps=False, progress_bar=False)
        wall += time.perf_counter() - t0
        cpu += time.process_time() - c0
        for s in kept:
            if (
                model.num_timesteps >= s
                and not (out / "snapshots" / str(s) / "state.json").is_file()
            ):
                _snapshot(model, venv, out / "snapshots" / str(s), s, wall, cpu)
        _checkpoint(model, venv, ck, wall, cpu, segment + 1)
    venv.close()
    for name in ("model.zip", "vecnormalize.pkl"):
        if (ck / name).is_file():
            os.replace(ck / name, out / name)
    snaps = [json.loads((out / "snapshots" / str(s) / "state.json").read_text()) for s in kept
             if (out / "snapshots" / str(s) / "state.json").is_file()]  # fmt: skip
    result = {"env_steps": int(model.num_timesteps), "wall_time": round(wall, 3),
              "cpu_time": round(cpu, 3),
              "segments": segment + 1, "seed": seed, "env_seed": base,
              "snapshots": snaps}  # fmt: skip
    write_json(done, result)
    (ck / "replay_buffer.pkl").unlink(missing_ok=True)  # large; the run is over
    return result


def _snapshot(model: Any, venv: Any, d: Path, budget: int, wall: float, cpu: float) -> None:
    """The model and its input statistics as they are now, in ``d`` (``state.json`` last, as
    the mark of a complete snapshot), loadable as a finished run (:func:`load_agent`)."""
    from stable_baselines3.common.vec_env import VecNormalize

    d.mkdir(parents=True, exist_ok=True)
    model.save(d / "model.tmp.zip")
    replace(d / "model.tmp.zip", d / "model.zip")
    if isinstance(venv, VecNormalize):
        venv.save(d / "vecnormalize.tmp.pkl")
        replace(d / "vecnormalize.tmp.pkl", d / "vecnormalize.pkl")
    state = {"budget": int(budget), "env_steps": int(model.num_timesteps),
             "wall_time": round(wall, 3), "cpu_time": round(cpu, 3)}  # fmt: skip
    write_json(d / "done.json", state)
    write_json(d / "state.json", state)


def _checkpoint(model: Any, venv: Any, ck: Path, wall: float, cpu: float, segments: int) -> None:
    """The model, buffer and statistics, each written then renamed; state.json last."""
    from stable_baselines3.common.vec_env import VecNormalize

    model.save(ck / "model.tmp.zip")
    replace(ck / "model.tmp.zip", ck / "model.zip")
    if hasattr(model, "replay_buffer") and model.replay_buffer is not None:
        model.save_replay_buffer(ck / "replay_buffer.tmp.pkl")
        replace(ck / "replay_buffer.tmp.pkl", ck / "replay_buffer.pkl")
    if isinstance(venv, VecNormalize):
        venv.save(ck / "vecnormalize.tmp.pkl")
        replace(ck / "vecnormalize.tmp.pkl", ck / "vecnormalize.pkl")
    write_json(ck / "state.json", {"env_steps": int(model.num_timesteps),
                                    "wall_time": round(wall, 3), "cpu_time": round(cpu, 3),
                                    "segments": segments})  # fmt: skip


def learning_curve(out: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(cumulative env steps, episode return) of every finished training episode, in the order
    they ended, over all segments: the rows of SB3's ``Monitor`` files (a ``#{json}`` header
    with ``t_start``, then ``r,l,t``; a ``VecMonitor`` writes one per segment, older runs one
    per env) ordered by their end time ``t_start + t``."""
    ends, lengths, returns = [], [], []
    for path in sorted((Path(out) / "monitor").glob("seg*/*.monitor.csv")):
        with open(path) as f:
            t_start = json.loads(f.readline()[1:])["t_start"]
            for row in csv.DictReader(f):
                ends.append(t_start + float(row["t"]))
                lengths.append(int(row["l"]))
                returns.append(float(row["r"]))
    order = np.argsort(np.array(ends), kind="stable")
    return np.cumsum(np.array(lengths, dtype=np.int64)[order]), np.array(returns)[order]


class Sampled:
    """An agent that samples its actions (``deterministic=False``)."""

    def __init__(self, agent: Any) -> None:
        self.agent = agent

    def reset(self) -> None:
        self.agent.reset()

    def predict(self, x: np.ndarray, deterministic: bool = True):
        return self.agent.predict(x, deterministic=False)


class Normalized:
    """An SB3 model whose inputs pass through saved ``VecNormalize`` statistics (if any)."""

    def __init__(self, model: Any, norm: Any = None) -> None:
        self.model, self.norm = model, norm

    def predict(self, x: np.ndarray, deterministic: bool = True):
        if self.norm is not None:
            x = self.norm.normalize_obs(x)
        return self.model.predict(x, deterministic=deterministic)

    def reset(self) -> None:
        """SB3's MLP policies hold no state between steps."""


def load_agent(out: str | Path, hp: Hyperparams) -> Normalized:
    """The trained model of the finished run in ``out``, with its input statistics."""
    out = Path(out)
    if not (out / "done.json").is_file():
        raise FileNotFoundError(f"{out} holds no finished training run (done.json)")
    model = hp.algo_class().load(out / "model.zip", device="cpu")
    norm = None
    if (out / "vecnormalize.pkl").is_file():
        with open(out / "vecnormalize.pkl", "rb") as f:  # written by train()
            norm = pickle.load(f)
        norm.training = False
    return Normalized(model, norm)


def batch_policy(out: str | Path, hp: Hyperparams, rows: Any) -> Any:
    """The policy of a finished run for :func:`amos_gym.rollout.evaluate_policy` over ``rows``:
    the agent itself, or the residual composition when ``hp`` wraps the env in
    :class:`~amos_gym.bench.residual.ResidualWrapper`."""
    agent = load_agent(out, hp)
    for path, kw in hp.wrappers:
        if path.endswith(ResidualWrapper.__name__):
            ctrl = make_controller(rows.robot.name, kw.get("controller", "forward"),
                                   rows.observation_structure, kw.get("params"))  # fmt: skip
            return ResidualPolicy(ctrl, agent, kw.get("scale", SCALE))
    if hp.wrappers:
        raise ValueError(f"cannot evaluate an agent trained behind {hp.wrappers} in batch")
    return agent
