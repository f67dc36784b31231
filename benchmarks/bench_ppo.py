"""SB3 PPO with the benchmark's settings: env steps per second of ``learn`` on each env floor.

PPO as the benchmark trains it (``configs/rl/ppo.yml``'s ``AmosWD06-v1`` section: ``MlpPolicy``
64x64, ``VecNormalize``, 2,048 steps per update, batch 64, 10 epochs, ``n_steps`` scaled by
:func:`amos_gym.bench.zoo.scale_to_envs` so that the rollout stays 2,048 steps;
``torch.set_num_threads(1)``), ``learn`` timed on:

- ``dummy4``: SB3's ``DummyVecEnv`` of 4 ``Monitor``-wrapped ``gym.make`` envs (``make_vec_env``,
  the benchmark's env floor until the learners moved to the batch);
- ``batch4`` / ``batch16``: the batched vector env of 4 / 16 rows (``make_sb3_vec_env``, one
  physics thread, ``VecMonitor``), as :func:`amos_gym.bench.agents.make_venv` builds it;
- ``ant1``: Gymnasium's ``Ant-v5``, one ``DummyVecEnv`` env, same PPO settings (a reference
  for the cost of PPO itself on a MuJoCo robot; skipped with the reason if it cannot be made).

Each figure is env steps (transitions) per second of ``learn`` (rollouts and updates), and the
shares of that time spent in SB3's ``collect_rollouts`` and ``train`` (the updates), timed by
wrapping the two methods on the model. Each config warms up with one rollout and update, then
``--repeats`` runs of ``--steps`` steps, the configs interleaved within each repeat (a change
of the machine's speed touches all alike); the table shows the median (and best) over repeats.

Run: ``python benchmarks/bench_ppo.py [--steps 8192] [--repeats 3] [--configs ...]
[--json PATH]``. :func:`measure` serves ``perf_report.py``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.bench import zoo

REPO = Path(__file__).resolve().parent.parent
#: config name -> (env id, n_envs, floor: "dummy" or "batch")
CONFIGS: dict[str, tuple[str, int, str]] = {
    "dummy4": ("AmosWD06-v1", 4, "dummy"),
    "batch4": ("AmosWD06-v1", 4, "batch"),
    "batch16": ("AmosWD06-v1", 16, "batch"),
    "ant1": ("Ant-v5", 1, "dummy"),
}
ROLLOUT = 2048


def hyperparams(n_envs: int, rollout: int = ROLLOUT) -> zoo.Hyperparams:
    """The benchmark's PPO section on ``n_envs`` envs, its rollout kept (``rollout`` steps)."""
    hp = zoo.load(REPO / "configs" / "rl" / "ppo.yml", "ppo", "AmosWD06-v1")
    if rollout != hp.n_envs * hp.kwargs["n_steps"]:
        hp = zoo.parse({**hp.raw, "n_steps": rollout // hp.n_envs}, "ppo", hp.env_id)
    return zoo.scale_to_envs(hp, n_envs)


def make_env(name: str, seed: int = 0) -> Any:
    """The SB3 VecEnv of config ``name`` (see :data:`CONFIGS`), before ``VecNormalize``."""
    env_id, n, floor = CONFIGS[name]
    if floor == "dummy":
        from stable_baselines3.common.env_util import make_vec_env

        return make_vec_env(env_id, n_envs=n, seed=seed)
    from stable_baselines3.common.vec_env import VecMonitor

    from amos_gym.bench.agents import THREADS
    from amos_gym.envs.sb3 import make_sb3_vec_env

    return VecMonitor(make_sb3_vec_env(env_id, n, seed=seed, threads=THREADS))


class Timed:
    """A PPO model of config ``name`` whose ``collect_rollouts`` and ``train`` are timed."""

    def __init__(self, name: str, rollout: int = ROLLOUT, seed: int = 0) -> None:
        import torch
        from stable_baselines3 import PPO
        from stable_baselines3.common.vec_env import VecNormalize

        torch.set_num_threads(1)
        hp = hyperparams(CONFIGS[name][1], rollout)
        self.name, self.hp = name, hp
        self.env = VecNormalize(make_env(name, seed), gamma=hp.kwargs["gamma"], **hp.normalize)
        self.model = PPO(hp.policy, self.env, seed=seed, device="cpu", verbose=0, **hp.kwargs)
        self.spent = {"collect": 0.0, "train": 0.0}
        for key, method in (("collect", "collect_rollouts"), ("train", "train")):
            setattr(self.model, method, self._timed(key, getattr(self.model, method)))

    def _timed(self, key: str, fn: Any) -> Any:
        def timed(*args: Any, **kw: Any) -> Any:
            t = time.perf_counter()
            try:
                return fn(*args, **kw)
            finally:
                self.spent[key] += time.perf_counter() - t

        return timed

    def run(self, steps: int) -> dict[str, float]:
        """One ``learn(steps)``: steps/s and the shares of the time in rollouts and updates."""
        self.spent = {"collect": 0.0, "train": 0.0}
        t = time.perf_counter()
        self.model.learn(steps, reset_num_timesteps=True)
        dt = time.perf_counter() - t
        done = self.model.num_timesteps
        return {
            "steps": done,
            "wall_s": dt,
            "steps_per_s": done / dt,
            "collect_share": self.spent["collect"] / dt,
            "train_share": self.spent["train"] / dt,
            "collect_steps_per_s": done / self.spent["collect"],
        }

    def close(self) -> None:
        self.env.close()


def available(name: str) -> str | None:
    """None if config ``name``'s env can be made, else why not."""
    import gymnasium as gym

    try:
        gym.make(CONFIGS[name][0]).close()
    except Exception as e:  # Ant-v5 needs gymnasium[mujoco]
        return f"gym.make({CONFIGS[name][0]!r}) failed: {type(e).__name__}: {e}"
    return None


def measure(
    names: list[str], steps: int, repeats: int, rollout: int = ROLLOUT
) -> tuple[dict[str, dict[str, Any]], dict[str, str]]:
    """Per config: the median and best of ``repeats`` runs of ``steps`` steps after one
    rollout of warm-up, and every run; and the configs skipped, with the reason."""
    skipped = {n: why for n in names if (why := available(n)) is not None}
    models = {n: Timed(n, rollout) for n in names if n not in skipped}
    runs: dict[str, list[dict[str, float]]] = {n: [] for n in models}
    for m in models.values():
        m.run(rollout)  # warm-up: one rollout and one update
    for _ in range(repeats):
        for n, m in models.items():
            runs[n].append(m.run(steps))
    out = {}
    for n, m in models.items():
        r = runs[n]
        out[n] = {
            "env_id": CONFIGS[n][0],
            "floor": CONFIGS[n][2],
            "n_envs": m.hp.n_envs,
            "n_steps": m.hp.kwargs["n_steps"],
            "batch_size": m.hp.kwargs["batch_size"],
            "n_epochs": m.hp.kwargs["n_epochs"],
            **{k: statistics.median(x[k] for x in r) for k in r[0] if k != "steps"},
            "best_steps_per_s": max(x["steps_per_s"] for x in r),
            "runs": r,
        }
        m.close()
    return out, skipped


def table(res: dict[str, dict[str, Any]]) -> str:
    lines = [
        "| config | env | n_envs x n_steps | steps/s (median) | best | rollout steps/s | "
        "updates share | rollouts share |",
        "|---|---|---|---:|---:|---:|---:|---:|",
    ]
    for n, r in res.items():
        lines.append(
            f"| {n} | {r['env_id']} ({r['floor']}) | {r['n_envs']} x {r['n_steps']} | "
            f"{r['steps_per_s']:,.0f} | {r['best_steps_per_s']:,.0f} | "
            f"{r['collect_steps_per_s']:,.0f} | {r['train_share']:.0%} | {r['collect_share']:.0%} |"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=8192, help="env steps per timed run")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--configs", nargs="+", default=list(CONFIGS), choices=list(CONFIGS))
    p.add_argument("--json", type=Path, default=None, help="write the figures as JSON here")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    res, skipped = measure(args.configs, args.steps, args.repeats)
    print(table(res))
    for n, why in skipped.items():
        print(f"{n} skipped: {why}", file=sys.stderr)
    took = time.perf_counter() - t0
    print(f"\n{args.repeats} x {args.steps} steps per config after a {ROLLOUT}-step warm-up; "
          f"PPO batch 64, 10 epochs, 1 torch thread; took {took:.0f} s")  # fmt: skip
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        report = {"steps": args.steps, "repeats": args.repeats, "rollout": ROLLOUT,
                  "results": res, "skipped": skipped}  # fmt: skip
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
