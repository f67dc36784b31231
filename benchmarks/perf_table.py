"""The README's performance tables from the JSON reports of ``perf_report.py`` runs.

Run: ``python benchmarks/perf_table.py docs/perf/run1.json docs/perf/run2.json``; it prints the
markdown between the README's ``<!-- perf -->`` markers (``tests/benchmarks/test_perf_table.py``
checks that the README holds exactly this for the committed reports).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

# (figure key, label, unit, statistic); a key of the report's "figures" or "ratios"
ROWS: tuple[tuple[str, str, str, str], ...] = (
    ("controller_b1_us_per_step", "controller, batch 1, per step", "us", "best of 5 blocks"),
    ("controller_b1024_us_per_row", "controller, batch 1024, per row", "us", "best of 5 blocks"),
    (
        "env_walk_random_gym_make_us",
        '`gym.make("{walk}")` env.step, random actions',
        "us",
        "median, 7 x 300 steps",
    ),
    (
        "env_walk_random_raw_us",
        "raw `mj_step` x frame_skip, same states and controls",
        "us",
        "median, 7 x 300 steps",
    ),
    ("env_walk_random_ratio", "env.step / raw, random actions", "x", "loops"),
    ("env_walk_random_interleaved_ratio", "env.step / raw, random actions", "x", "interleaved"),
    (
        "env_walk_paper_gym_make_us",
        "`{walk}` env.step, the paper's forward gait",
        "us",
        "median, 7 x 300 steps",
    ),
    (
        "env_walk_paper_raw_us",
        "raw `mj_step` x frame_skip, the gait's states",
        "us",
        "median, 7 x 300 steps",
    ),
    ("env_walk_paper_ratio", "env.step / raw, the paper's gait", "x", "loops"),
    ("env_walk_v0_random_ratio", "`{walk_v0}` env.step / raw, random actions", "x", "loops"),
    ("env_walk_v0_paper_ratio", "`{walk_v0}` env.step / raw, the paper's gait", "x", "loops"),
    (
        "env_obstacles_random_ratio",
        "`{obstacles}` env.step / raw, random actions",
        "x",
        "loops",
    ),
    ("batch_r64_loop_steps_per_s", "64 rows: plain `mj_step` loop", "steps/s", "median of 5"),
    (
        "batch_r64_pool_2_steps_per_s",
        "64 rows: Python thread pool, 2 workers (before)",
        "steps/s",
        "median of 5",
    ),
    (
        "batch_r64_batch_1_steps_per_s",
        "64 rows: `mujoco.batch.Batch`, 1 thread",
        "steps/s",
        "median of 5",
    ),
    (
        "batch_r64_batch_2_steps_per_s",
        "64 rows: `mujoco.batch.Batch`, 2 threads",
        "steps/s",
        "median of 5",
    ),
    (
        "batch_r64_physics_2_steps_per_s",
        "64 rows: the envs' `Physics.batched`, 2 threads",
        "steps/s",
        "median of 5",
    ),
    (
        "batch_r8_batch_2_over_pool_2",
        "8 rows: batch, 2 threads / thread pool, 2 workers",
        "x",
        "medians",
    ),
    (
        "batch_r64_batch_2_over_pool_2",
        "64 rows: batch, 2 threads / thread pool, 2 workers",
        "x",
        "medians",
    ),
    (
        "evaluate_walk_1_ratio",
        "`evaluate` / raw batch physics, walking, 1 thread",
        "x",
        "median of 5 rounds",
    ),
    (
        "evaluate_walk_2_ratio",
        "`evaluate` / raw batch physics, walking, 2 threads",
        "x",
        "median of 5 rounds",
    ),
    (
        "evaluate_obstacles_1_ratio",
        "`evaluate` / raw batch physics, obstacles, 1 thread",
        "x",
        "median of 5 rounds",
    ),
    (
        "evaluate_obstacles_2_ratio",
        "`evaluate` / raw batch physics, obstacles, 2 threads",
        "x",
        "median of 5 rounds",
    ),
    (
        "raw_walk_2_over_1",
        "raw batch physics, 2 threads / 1 thread, walking",
        "x",
        "median of 5 rounds",
    ),
    (
        "evolve_1_workers_evals_per_s",
        "evolution (CMA-ES, popsize 16), 1 worker",
        "evals/s",
        "median of 5 generations",
    ),
    ("evolve_2_workers_evals_per_s", "evolution, 2 workers", "evals/s", "median of 5 generations"),
    (
        "ppo_amos_steps_per_s",
        "PPO defaults, `{ppo}`, 1 env (`DummyVecEnv`)",
        "steps/s",
        "median of 3 x 4096",
    ),
    ("ppo_ant_steps_per_s", "PPO defaults, `Ant-v5`, 1 env", "steps/s", "median of 3 x 4096"),
    (
        "ppo_ant_train_share",
        "PPO, `Ant-v5`: share of the time in updates",
        "",
        "median of 3 x 4096",
    ),
    (
        "ppo_batch4_steps_per_s",
        "PPO bench settings, batched env x 4",
        "steps/s",
        "median of 3 x 4096",
    ),
    ("ppo_batch4_train_share", "PPO, batched env x 4: share in updates", "", "median of 3 x 4096"),
    (
        "ppo_batch16_steps_per_s",
        "PPO bench settings, batched env x 16",
        "steps/s",
        "median of 3 x 4096",
    ),
    (
        "ppo_batch16_train_share",
        "PPO, batched env x 16: share in updates",
        "",
        "median of 3 x 4096",
    ),
)


#: The ids of reports written before ``perf_report`` recorded them (``settings["env_ids"]``).
OLD_IDS = {"walk": "AmosWD06-v0", "obstacles": "AmosWD06Obstacles-v0", "ppo": "AmosWD06-v0"}


def env_ids(report: dict[str, Any]) -> dict[str, str]:
    """The env ids a report measured, by the keys its labels name (``{walk}``, ...)."""
    s = report["settings"]
    if "env_ids" not in s:
        return OLD_IDS
    return {**s["env_ids"], "ppo": s["ppo_env_id"]}


def value(report: dict[str, Any], key: str) -> float | None:
    return report["figures"].get(key, report["ratios"].get(key))


def fmt(x: float | None, unit: str) -> str:
    if x is None:
        return "–"
    if unit in ("x", ""):
        return f"{x:.2f}"
    return f"{x:,.0f}" if x >= 100 else f"{x:.3g}"


def render(reports: list[dict[str, Any]]) -> str:
    """The performance table of ``reports`` (one column per run) and the machine's line."""
    runs = " | ".join(f"run {i + 1}" for i in range(len(reports)))
    lines = [
        f"| measurement | {runs} | unit | statistic |",
        "|---|" + "---:|" * len(reports) + "---|---|",
    ]
    ids = env_ids(reports[0])
    if any(env_ids(r) != ids for r in reports):
        raise ValueError("the reports measured different env ids; render them apart")
    for key, label, unit, stat in ROWS:
        vals = [value(r, key) for r in reports]
        if all(v is None for v in vals):
            continue  # a row the reports' version did not measure
        cells = " | ".join(fmt(v, unit) for v in vals)
        lines.append(f"| {label.format_map(ids)} | {cells} | {unit} | {stat} |")
    m = reports[0]["machine"]
    codes = ", ".join(sorted({r["machine"]["code"] for r in reports}))
    others = ", ".join(f"{r['contention'].get('others_cores', float('nan')):.2f}" for r in reports)
    lines += [
        "",
        f"Machine: {m['cpu']}, `os.cpu_count()` = {m['cpu_count']}; Python {m['python']}, numpy "
        f"{m['numpy']}, mujoco {m['mujoco']}, gymnasium {m['gymnasium']}, torch {m['torch']}, "
        f"stable-baselines3 {m['stable-baselines3']}; code {codes}; other processes' cores on "
        f"average during the runs: {others}.",
    ]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reports", type=Path, nargs="+", help="perf_report.py --json files")
    args = ap.parse_args(argv)
    print(render([json.loads(p.read_text()) for p in args.reports]))


if __name__ == "__main__":
    main()
