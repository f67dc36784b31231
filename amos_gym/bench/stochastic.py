"""The RL agents of a benchmark run evaluated with sampled actions as well as deterministic ones.

The protocol evaluates every contender deterministically (SB3: the mean action). PPO's walking
gaits once turned out to need their action noise, so the suite also evaluates each final SB3
agent (residual ones aside) at nominal with sampled actions, torch seeded with
``suite.SAMPLED_SEED``, on the same held-out episodes (``record["sampled"]``); this prints both
from a results folder: ``python -m amos_gym.bench.stochastic docs/benchmark/full``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from amos_gym.bench import suite
from amos_gym.bench.agents import Sampled

__all__ = ["Sampled", "compare"]


def compare(out: str | Path) -> list[str]:
    """Markdown rows ``| task | contender | deterministic | sampled |`` (task return at nominal,
    mean ± std (ddof 1) over training seeds of the held-out means) for every SB3 contender
    without a wrapper, from the eval records of the results folder ``out`` (``sampled``: the
    suite's evaluation of the final agent with its action noise)."""
    rows = ["| task | contender | deterministic | sampled | seeds |", "|---|---|---|---|---|"]
    recs = [r for r in suite.records(out) if r.get("sampled")]
    keys = sorted({(r["task"], r["contender"]) for r in recs})
    for task, cname in keys:
        rs = [r for r in recs if (r["task"], r["contender"]) == (task, cname)]
        det = [float(np.mean(r["conditions"]["nominal"]["metrics"]["episode_return"])) for r in rs]
        sam = [float(np.mean(r["sampled"]["metrics"]["episode_return"])) for r in rs]
        (dm, ds), (sm, ss) = suite.summary(det), suite.summary(sam)
        rows.append(f"| {task} | {cname} | {dm:.1f} ± {ds:.1f} | {sm:.1f} ± {ss:.1f} | "
                    f"{len(rs)} |")  # fmt: skip
    return rows


if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", help="a benchmark results folder")
    a = p.parse_args()
    print("\n".join(compare(a.out)))
