"""Smoke test of ``benchmarks/perf_report.py --quick``: it runs and writes every figure.

No timing thresholds: only that each figure and ratio is a positive finite number (the quick
run takes about 15 s on a 2-core machine, so it is part of the default test run).
"""

from __future__ import annotations

import json
import math
import subprocess
import sys

from tests import REPO

FIGURES = [
    "controller_b1_us_per_step",
    "controller_b1_us_per_row",
    "controller_b1024_us_per_step",
    "controller_b1024_us_per_row",
    "env_step_gym_make_us",
    "env_step_bare_us",
    "raw_mj_step_us",
    "evaluate_1_thread_steps_per_s",
    "evaluate_2_threads_steps_per_s",
    "raw_1_thread_1_mjdata_steps_per_s",
    "raw_1_thread_steps_per_s",
    "raw_2_threads_steps_per_s",
    "evolve_1_workers_evals_per_s",
    "evolve_2_workers_evals_per_s",
    "evolve_1_workers_steps_per_s",
    "evolve_2_workers_steps_per_s",
    "ppo_amos_steps_per_s",
    "ppo_amos_train_share",
    "ppo_ant_steps_per_s",
    "ppo_ant_train_share",
]
RATIOS = [
    "controller_b1024_per_row_over_b1",
    "env_step_gym_make_over_raw",
    "env_step_bare_over_raw",
    "evaluate_1_thread_over_raw_1_thread",
    "evaluate_2_threads_over_raw_2_threads",
    "evaluate_2_threads_over_1_thread",
    "raw_2_threads_over_1_thread",
    "evolve_2_workers_over_1_worker",
    "ppo_amos_over_ant",
]
ANT = {"ppo_ant_steps_per_s", "ppo_ant_train_share", "ppo_amos_over_ant"}


def positive_finite(x: object) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and x > 0


def test_quick_report_writes_every_figure(tmp_path):
    out = tmp_path / "perf.json"
    proc = subprocess.run(
        [sys.executable, str(REPO / "benchmarks" / "perf_report.py"), "--quick", "--json", out],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    assert "| measurement | value | unit | statistic |" in proc.stdout
    report = json.loads(out.read_text())
    # Ant-v5 may be skipped (gymnasium[mujoco] missing), but then it says why.
    skipped = "ppo_ant" in report["skipped"]
    assert not (set(report["skipped"]) - {"ppo_ant"}), report["skipped"]
    for group, names in (("figures", FIGURES), ("ratios", RATIOS)):
        for name in names:
            if skipped and name in ANT:
                assert name not in report[group]
                continue
            assert positive_finite(report[group].get(name)), (group, name, report[group])
    machine = report["machine"]
    assert machine["cpu"] and machine["cpu_count"] >= 1
    for dist in ("python", "numpy", "mujoco", "torch", "stable-baselines3"):
        assert machine[dist], dist
    assert len(report["load"]["before"]) == len(report["load"]["after"]) == 3
