"""The RL agents of a benchmark run evaluated with sampled actions as well as deterministic ones.

The protocol evaluates every contender deterministically (SB3: the mean action). PPO's walking
gaits turned out to need their action noise, so this prints both, on the same held-out seeds:
``python -m amos_gym.bench.stochastic runs/bench_full`` (torch seeded with ``--seed``).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from amos_gym.bench import agents, suite
from amos_gym.bench.contenders import KINDS


class Sampled:
    """An agent that samples its actions (``deterministic=False``)."""

    def __init__(self, agent: Any) -> None:
        self.agent = agent

    def reset(self) -> None:
        self.agent.reset()

    def predict(self, x: np.ndarray, deterministic: bool = True):
        return self.agent.predict(x, deterministic=False)


def compare(out: str | Path, seed: int = 0) -> list[str]:
    """Markdown rows ``| task | contender | deterministic | sampled |`` (task return, mean ± std
    over training seeds) for every SB3 contender without a wrapper, on every task."""
    import torch

    from amos_gym.rollout import evaluate_policy

    out = Path(out)
    cfg = yaml.safe_load((out / "config.yaml").read_text())
    rows = ["| task | contender | deterministic | sampled |", "|---|---|---|---|"]
    for cname, c in cfg["contenders"].items():
        kind = KINDS[c["kind"]]
        if kind.family != "rl" or kind.residual:
            continue
        for task in c["tasks"]:
            det, sam = [], []
            for s in cfg["train_seeds"]:
                job = suite.Job(task, cname, s)
                hp, d = kind.hyperparams(cfg, job), job.train_dir(out)
                t = suite.eval_task(cfg, job, dict(cfg["tasks"][task]["env_kwargs"]))
                seeds, opts = suite.heldout(cfg, t)
                torch.manual_seed(seed)
                for kind, acc in ((False, det), (True, sam)):

                    def make(r, kind=kind, d=d, hp=hp):
                        a = agents.batch_policy(d, hp, r)
                        return Sampled(a) if kind else a

                    ev = evaluate_policy(t, make, seeds, options=opts)
                    acc.append(float(ev.metrics["episode_return"].mean()))
            rows.append(f"| {task} | {cname} | {np.mean(det):.1f} ± {np.std(det):.1f} | "
                        f"{np.mean(sam):.1f} ± {np.std(sam):.1f} |")  # fmt: skip
    return rows


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", help="a finished benchmark folder")
    p.add_argument("--seed", type=int, default=0, help="torch seed of the sampled actions")
    a = p.parse_args()
    print("\n".join(compare(a.out, a.seed)))
