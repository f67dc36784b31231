"""One performance report of this machine: controller, env, evaluator, evolution and SB3 PPO.

Measures, in one run on one machine, and prints as markdown (every figure says which statistic
of how many repeats it is):

1. the sensor-driven controller (WD06, one parameter set per individual, batch axis first) at
   batch 1 and 1024: microseconds per control step for the whole batch and per row (the best
   block, ``bench_controller.time_step``);
2. ``env.step`` of ``gym.make`` (``AmosWD06-v1`` under random actions and the paper's forward
   gait, ``AmosWD06Obstacles-v0`` under random actions) against raw
   ``mujoco.mj_step(nstep=frame_skip)`` on the same model from the same states with the same
   controls: each as a loop, and interleaved step by step (per-step medians, median over
   blocks, ``bench_env.bench``);
3. the physics of R = 1, 8 and 64 WD06 rows: a plain ``mj_step`` loop, the Python thread pool
   over ``MjData`` that the envs used before issue 15 (2 workers), ``mujoco.batch.Batch`` and
   the envs' ``Physics.batched`` on 1 and 2 threads (median over blocks, ``bench_batch``);
   then :func:`amos_gym.rollout.evaluate` (64 candidates x 1 seed, walking and obstacles) on
   1 and 2 threads against the raw batch physics of its own steps on as many threads, in
   interleaved rounds (medians and the range of the ratios, ``bench_evaluate``);
4. evolution evaluations per second on the process backend with 1 and 2 workers (median over
   generations, ``bench_evolve.toolkit``);
5. Stable-Baselines3 PPO (``MlpPolicy``, default hyperparameters, one ``DummyVecEnv`` env from
   ``make_vec_env``, ``torch.set_num_threads(1)``) environment steps per second of ``learn``
   (rollouts and updates) on ``AmosWD06-v1`` and on Gymnasium's ``Ant-v5`` (skipped, with the
   reason, if ``Ant-v5`` cannot be made); the median over repeats after a warm-up;
6. PPO with the benchmark's own settings (``configs/rl/ppo.yml``: rollout 2,048 steps, batch
   64, 10 epochs, ``VecNormalize``) on the batched vector env of 4 and of 16 rows (``n_steps``
   scaled to keep the rollout), steps per second of ``learn`` and the share of the time in the
   updates (``bench_ppo.measure``, the median over repeats after a one-rollout warm-up).

The machine (CPU model, cores, versions, git commit), the load average before and after, and
the CPU time that other processes used while it measured are printed too, since a shared VM's
timings depend on what else runs on it.

Run: ``python benchmarks/perf_report.py [--quick] [--json PATH]``. ``--quick`` shortens every
measurement (and uses ``n_steps=256`` for PPO) for a smoke test of well under a minute; the
default run takes a few minutes.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import importlib.util
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path
from types import ModuleType
from typing import Any

HERE = Path(__file__).resolve().parent


def load_bench(name: str) -> ModuleType:
    """Import ``benchmarks/<name>.py`` by path (``benchmarks`` is not a package)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # before exec: dataclasses and pickling look it up
    spec.loader.exec_module(module)
    return module


# Settings of the two modes. PPO: (warm-up steps, measured steps per repeat, repeats, n_steps;
# None is SB3's default of 2048). PPO on the batch: (measured steps per repeat, repeats,
# rollout steps).
MODES: dict[str, dict[str, Any]] = {
    "full": {
        "controller_repeats": 5,
        "env_steps": 300,
        "env_repeats": 7,
        "batch_steps": 100,
        "batch_repeats": 5,
        "evaluate_seconds": 4.0,
        "evaluate_runs": 5,
        "evolve_repeats": 5,
        "ppo": (2048, 4096, 3, None),
        "ppo_batch": (4096, 3, 2048),
    },
    "quick": {
        "controller_repeats": 2,
        "env_steps": 100,
        "env_repeats": 2,
        "batch_steps": 10,
        "batch_repeats": 1,
        "evaluate_seconds": 1.0,
        "evaluate_runs": 1,
        "evolve_repeats": 1,
        "ppo": (256, 512, 1, 256),
        "ppo_batch": (512, 1, 256),
    },
}


# --- the machine --------------------------------------------------------------------------


def version(dist: str) -> str:
    try:
        return importlib.metadata.version(dist)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def machine() -> dict[str, Any]:
    from amos_gym.bench.report import cpu_model
    from amos_gym.records import code_version

    return {
        "code": code_version(),
        "cpu": cpu_model(),
        "cpu_count": os.cpu_count(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": version("numpy"),
        "mujoco": version("mujoco"),
        "gymnasium": version("gymnasium"),
        "torch": version("torch"),
        "stable-baselines3": version("stable-baselines3"),
    }


def machine_cpu() -> tuple[float, float, float] | None:
    """(busy, steal, total) CPU seconds of the whole machine since boot, from /proc/stat."""
    try:
        fields = Path("/proc/stat").read_text().splitlines()[0].split()[1:]
    except (OSError, IndexError):
        return None
    v = [int(x) for x in fields] + [0] * 8
    hz = os.sysconf("SC_CLK_TCK")
    user, nice, system, idle, iowait, irq, softirq, steal = v[:8]
    busy = user + nice + system + irq + softirq
    return busy / hz, steal / hz, (busy + idle + iowait + steal) / hz


def descendants_cpu() -> float:
    """CPU seconds of this process's live descendants (the evolution's forkserver and its
    workers) with the children they reaped, from /proc; 0 where /proc is missing."""
    hz = os.sysconf("SC_CLK_TCK")
    parent, times = {}, {}
    for d in Path("/proc").glob("[0-9]*"):
        try:
            text = (d / "stat").read_text()
        except OSError:
            continue
        rest = text[text.rfind(")") + 2 :].split()
        parent[int(d.name)] = int(rest[1])
        times[int(d.name)] = sum(int(x) for x in rest[11:15]) / hz  # utime stime cutime cstime
    total, me = 0.0, os.getpid()
    for pid in parent:
        p, seen = parent[pid], 0
        while p > 1 and p != me and seen < 64:
            p, seen = parent.get(p, 0), seen + 1
        if p == me:
            total += times[pid]
    return total


def own_cpu() -> float:
    """CPU seconds of this process, its reaped children and its live descendants (a reaped
    process's time is in its parent's, so nothing counts twice)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system + descendants_cpu()


class Section:
    """Times a section and the CPU that other processes used meanwhile: the machine's busy
    time minus this process's and its descendants' (:func:`own_cpu`)."""

    def __init__(self, name: str, log: dict[str, dict[str, float]]):
        self.name, self.log = name, log

    def __enter__(self) -> Section:
        print(f"... {self.name}", file=sys.stderr, flush=True)
        self.t, self.own, self.cpu = time.perf_counter(), own_cpu(), machine_cpu()
        return self

    def __exit__(self, *exc: object) -> None:
        wall = time.perf_counter() - self.t
        entry = {"wall_s": wall, "own_cpu_s": own_cpu() - self.own}
        cpu = machine_cpu()
        if cpu is not None and self.cpu is not None:
            entry["machine_busy_s"] = cpu[0] - self.cpu[0]
            entry["steal_s"] = cpu[1] - self.cpu[1]
            entry["others_cpu_s"] = max(0.0, entry["machine_busy_s"] - entry["own_cpu_s"])
        self.log[self.name] = entry


# --- the measurements ---------------------------------------------------------------------


def controller_figures(repeats: int) -> dict[str, float]:
    bc = load_bench("bench_controller")
    out = {}
    for batch in (1, 1024):
        dt = bc.time_step(batch, True, repeats)  # best block of `repeats`
        out[f"controller_b{batch}_us_per_step"] = dt * 1e6
        out[f"controller_b{batch}_us_per_row"] = dt * 1e6 / batch
    return out


#: The envs of section 2 (``walk_v0``: the id issue 15's single-env target names) and PPO's.
ENV_IDS = {"walk": "AmosWD06-v1", "walk_v0": "AmosWD06-v0", "obstacles": "AmosWD06Obstacles-v0"}
PPO_ENV_ID = "AmosWD06-v1"


def env_figures(steps: int, repeats: int) -> dict[str, float]:
    """``gym.make``'s env.step against raw physics, walking and obstacles, random actions and
    (walking) the paper's forward gait; blocks and interleaved (``bench_env.bench``)."""
    be = load_bench("bench_env")
    out = {}
    for key, env_id in ENV_IDS.items():
        only = ("random",) if key == "obstacles" else None
        for source, r in be.bench(env_id, steps, repeats, only=only).items():
            k = f"env_{key}_{source}"
            out[f"{k}_gym_make_us"] = r["wrapped_us"]
            out[f"{k}_raw_us"] = r["raw_us"]
            out[f"{k}_ratio"] = r["ratio"]
            out[f"{k}_interleaved_ratio"] = r["interleaved_ratio"]
    return out


def batch_figures(steps: int, repeats: int) -> dict[str, float]:
    """MuJoCo's batch against a plain loop and the old Python thread pool, R = 1, 8, 64
    (median over repeats, ``bench_batch.measure``)."""
    bb = load_bench("bench_batch")
    out = {}
    for rows in (1, 8, 64):
        rates = bb.measure(rows, steps, repeats)
        for name in ("loop", "pool 2", "batch 1", "batch 2", "physics 1", "physics 2"):
            out[f"batch_r{rows}_{name.replace(' ', '_')}_steps_per_s"] = statistics.median(
                rates[name]
            )
    return out


def evaluate_figures(seconds: float, runs: int) -> dict[str, float]:
    """``evaluate`` against the raw batch physics of its own steps on 1 and 2 threads, in
    ``runs`` interleaved rounds (medians, and the range of the ratios), for walking and the
    obstacle task (``bench_evaluate.interleaved_ratios``)."""
    bv = load_bench("bench_evaluate")
    out = {}
    for key, t in bv.TASKS.items():
        task = bv.Task(t.env_id, seconds, t.controller, t.objective, t.env_kwargs)
        r = bv.interleaved_ratios(task, runs)
        k = "walk" if key == "walking" else key
        for threads in (1, 2):
            out[f"evaluate_{k}_{threads}_steps_per_s"] = statistics.median(r[f"evaluate_{threads}"])
            out[f"raw_{k}_{threads}_steps_per_s"] = statistics.median(r[f"raw_{threads}"])
            out[f"evaluate_{k}_{threads}_ratio"] = statistics.median(r[f"ratio_{threads}"])
            out[f"evaluate_{k}_{threads}_ratio_min"] = min(r[f"ratio_{threads}"])
            out[f"evaluate_{k}_{threads}_ratio_max"] = max(r[f"ratio_{threads}"])
        out[f"raw_{k}_2_over_1"] = statistics.median(
            [b / a for a, b in zip(r["raw_1"], r["raw_2"], strict=True)]
        )
    return out


def evolve_figures(repeats: int) -> dict[str, float]:
    bo = load_bench("bench_evolve")
    out = {}
    for workers in (1, 2):
        evals, steps = bo.toolkit(bo.ProcessBackend(workers), repeats)
        out[f"evolve_{workers}_workers_evals_per_s"] = evals
        out[f"evolve_{workers}_workers_steps_per_s"] = steps
    return out


def ppo_rate(env_id: str, warmup: int, steps: int, repeats: int, n_steps: int | None) -> dict:
    """PPO ``learn`` environment steps per second (median of ``repeats``), and the share of the
    time spent in the updates (``train``)."""
    import torch
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env

    torch.set_num_threads(1)
    env = make_vec_env(env_id, n_envs=1, seed=0)  # a DummyVecEnv of one Monitor-wrapped env
    kwargs = {} if n_steps is None else {"n_steps": n_steps}
    model = PPO("MlpPolicy", env, seed=0, device="cpu", verbose=0, **kwargs)
    spent = {"train": 0.0}
    train = model.train

    def timed_train() -> None:
        t = time.perf_counter()
        train()
        spent["train"] += time.perf_counter() - t

    model.train = timed_train  # type: ignore[method-assign]
    model.learn(warmup)
    rates, shares = [], []
    for _ in range(repeats):
        spent["train"] = 0.0
        t = time.perf_counter()
        model.learn(steps, reset_num_timesteps=True)
        dt = time.perf_counter() - t
        rates.append(model.num_timesteps / dt)
        shares.append(spent["train"] / dt)
    env.close()
    return {"steps_per_s": statistics.median(rates), "train_share": statistics.median(shares)}


def ppo_figures(warmup: int, steps: int, repeats: int, n_steps: int | None) -> tuple[dict, dict]:
    import amos_gym  # noqa: F401  (registers the ids)

    out, skipped = {}, {}
    for key, env_id in (("amos", PPO_ENV_ID), ("ant", "Ant-v5")):
        try:
            import gymnasium as gym

            gym.make(env_id).close()
        except Exception as e:  # Ant-v5 needs gymnasium[mujoco]
            skipped[f"ppo_{key}"] = f"gym.make({env_id!r}) failed: {type(e).__name__}: {e}"
            print(f"(PPO on {env_id} skipped: {skipped[f'ppo_{key}']})", file=sys.stderr)
            continue
        r = ppo_rate(env_id, warmup, steps, repeats, n_steps)
        out[f"ppo_{key}_steps_per_s"] = r["steps_per_s"]
        out[f"ppo_{key}_train_share"] = r["train_share"]
    return out, skipped


def ppo_batch_figures(steps: int, repeats: int, rollout: int) -> dict[str, float]:
    """PPO with the benchmark's settings on the batched env of 4 and 16 rows (bench_ppo)."""
    res, _ = load_bench("bench_ppo").measure(["batch4", "batch16"], steps, repeats, rollout)
    out = {}
    for name, r in res.items():
        out[f"ppo_{name}_steps_per_s"] = r["steps_per_s"]
        out[f"ppo_{name}_train_share"] = r["train_share"]
    return out


# --- the report ---------------------------------------------------------------------------


def ratios(f: dict[str, float]) -> dict[str, float]:
    pairs = {
        "controller_b1024_per_row_over_b1": (
            "controller_b1024_us_per_row",
            "controller_b1_us_per_row",
        ),
        "batch_r64_batch_2_over_loop": (
            "batch_r64_batch_2_steps_per_s",
            "batch_r64_loop_steps_per_s",
        ),
        "batch_r64_pool_2_over_loop": (
            "batch_r64_pool_2_steps_per_s",
            "batch_r64_loop_steps_per_s",
        ),
        "batch_r64_batch_2_over_pool_2": (
            "batch_r64_batch_2_steps_per_s",
            "batch_r64_pool_2_steps_per_s",
        ),
        "batch_r8_batch_2_over_pool_2": (
            "batch_r8_batch_2_steps_per_s",
            "batch_r8_pool_2_steps_per_s",
        ),
        "evolve_2_workers_over_1_worker": (
            "evolve_2_workers_evals_per_s",
            "evolve_1_workers_evals_per_s",
        ),
        "ppo_amos_over_ant": ("ppo_amos_steps_per_s", "ppo_ant_steps_per_s"),
        "ppo_batch16_over_batch4": ("ppo_batch16_steps_per_s", "ppo_batch4_steps_per_s"),
    }
    return {k: f[a] / f[b] for k, (a, b) in pairs.items() if a in f and b in f}


# name -> (label, unit, statistic)
ROWS: dict[str, tuple[str, str, str]] = {
    "controller_b1_us_per_step": ("controller, batch 1, per step", "us", "best block"),
    "controller_b1_us_per_row": ("controller, batch 1, per row", "us", "best block"),
    "controller_b1024_us_per_step": ("controller, batch 1024, per step", "us", "best block"),
    "controller_b1024_us_per_row": ("controller, batch 1024, per row", "us", "best block"),
    **{
        f"env_{k}_{src}_{what}": (f"{label}: {name}, {src} actions", unit, "median")
        for k, label in ENV_IDS.items()
        for src in ("random", "paper")
        for what, name, unit in (
            ("gym_make_us", "`gym.make` env.step", "us"),
            ("raw_us", "raw `mj_step` x frame_skip", "us"),
            ("ratio", "env.step / raw (loops)", "x"),
            ("interleaved_ratio", "env.step / raw (interleaved)", "x"),
        )
    },
    **{
        f"batch_r{r}_{m.replace(' ', '_')}_steps_per_s": (f"R = {r}: {m}", "steps/s", "median")
        for r in (1, 8, 64)
        for m in ("loop", "pool 2", "batch 1", "batch 2", "physics 1", "physics 2")
    },
    **{
        f"{kind}_{k}_{t}_{what}": (f"{label}, {t} thread{'s' * (t > 1)}: {name}", unit, stat)
        for k, label in (("walk", "AmosWD06-v1"), ("obstacles", "AmosWD06Obstacles-v0"))
        for t in (1, 2)
        for kind, what, name, unit, stat in (
            ("evaluate", "steps_per_s", "`evaluate`", "steps/s", "median"),
            ("raw", "steps_per_s", "raw batch physics of its steps", "steps/s", "median"),
            ("evaluate", "ratio", "`evaluate` / raw", "x", "median"),
            ("evaluate", "ratio_min", "`evaluate` / raw", "x", "min"),
            ("evaluate", "ratio_max", "`evaluate` / raw", "x", "max"),
        )
    },
    **{
        f"raw_{k}_2_over_1": (f"{label}: raw physics 2 threads / 1 thread", "x", "median")
        for k, label in (("walk", "AmosWD06-v1"), ("obstacles", "AmosWD06Obstacles-v0"))
    },
    "evolve_1_workers_evals_per_s": ("evolution, 1 worker", "evals/s", "median"),
    "evolve_2_workers_evals_per_s": ("evolution, 2 workers", "evals/s", "median"),
    "evolve_1_workers_steps_per_s": ("evolution, 1 worker", "steps/s", "median"),
    "evolve_2_workers_steps_per_s": ("evolution, 2 workers", "steps/s", "median"),
    "ppo_amos_steps_per_s": (f"PPO learn, {PPO_ENV_ID}", "steps/s", "median"),
    "ppo_ant_steps_per_s": ("PPO learn, Ant-v5", "steps/s", "median"),
    "ppo_amos_train_share": (f"PPO, {PPO_ENV_ID}: share of time in updates", "", "median"),
    "ppo_ant_train_share": ("PPO, Ant-v5: share of time in updates", "", "median"),
    "ppo_batch4_steps_per_s": ("PPO learn, bench settings, batched env x4", "steps/s", "median"),
    "ppo_batch16_steps_per_s": ("PPO learn, bench settings, batched env x16", "steps/s", "median"),
    "ppo_batch4_train_share": ("PPO, batched env x4: share of time in updates", "", "median"),
    "ppo_batch16_train_share": ("PPO, batched env x16: share of time in updates", "", "median"),
}


def fmt(x: float) -> str:
    if x >= 100:
        return f"{x:,.0f}"
    if x >= 10:
        return f"{x:.1f}"
    return f"{x:.3g}"


def render(report: dict[str, Any]) -> str:
    m, s, f, r = report["machine"], report["settings"], report["figures"], report["ratios"]
    lines = [
        "| measurement | value | unit | statistic |",
        "|---|---:|---|---|",
    ]
    for key, (label, unit, stat) in ROWS.items():
        if key not in f:
            continue
        if key.startswith("controller_"):
            detail = f"of {s['controller_repeats']} blocks"
        elif key.startswith("env_"):
            detail = f"of {s['env_repeats']} blocks of {s['env_steps']} steps"
        elif key.startswith("batch_"):
            detail = f"of {s['batch_repeats']} blocks of {s['batch_steps']} steps"
        elif key.startswith(("evaluate_", "raw_")):
            detail = f"of {s['evaluate_runs']} interleaved runs"
        elif key.startswith("evolve_"):
            detail = f"of {s['evolve_repeats']} generations"
        elif key.startswith("ppo_batch"):
            detail = f"of {s['ppo_batch'][1]} x {s['ppo_batch'][0]} steps"
        else:
            detail = f"of {s['ppo'][2]} x {s['ppo'][1]} steps"
        lines.append(f"| {label} | {fmt(f[key])} | {unit} | {stat} {detail} |")
    lines += ["", "| ratio | value |", "|---|---:|"]
    lines += [f"| {k} | {v:.3f} |" for k, v in r.items()]
    for k, why in report["skipped"].items():
        lines.append(f"\n{k} skipped: {why}")
    load = report["load"]
    c = report["contention"]
    lines += [
        "",
        f"machine: {m['cpu']}, os.cpu_count() = {m['cpu_count']}, {m['platform']}",
        f"python {m['python']}, numpy {m['numpy']}, mujoco {m['mujoco']}, gymnasium "
        f"{m['gymnasium']}, torch {m['torch']}, stable-baselines3 {m['stable-baselines3']}",
        f"code: git {m['code']}",
        f"load average (1, 5, 15 min): before {load['before']}, after {load['after']}",
    ]
    if c:
        lines.append(
            f"other processes' CPU during the measurements: {c['others_cpu_s']:.1f} s "
            f"in {c['wall_s']:.1f} s ({c['others_cores']:.2f} cores on average); "
            f"steal {c['steal_s']:.1f} s"
        )
        per = ", ".join(
            f"{k} {e['others_cpu_s'] / e['wall_s']:.2f}"
            for k, e in report["sections"].items()
            if "others_cpu_s" in e
        )
        lines.append(f"other processes' cores on average, per section: {per}")
        busy = [
            k for k, e in report["sections"].items() if e.get("others_cpu_s", 0) > 0.2 * e["wall_s"]
        ]
        if busy:
            lines.append(
                f"WARNING: other processes used more than 0.2 cores during {', '.join(busy)}: "
                "those figures are contended (rerun on a quiet machine)"
            )
    ppo_n = s["ppo"][3] or "default (2048)"
    lines.append(
        f"mode: {s['mode']}; evaluate: 64 candidates x 1 seed x {s['evaluate_seconds']} s of "
        f"AmosWD06-v1 forward walking; evolution: CMA-ES popsize 16, 4 s episodes; PPO n_steps "
        f"{ppo_n}, warm-up {s['ppo'][0]} steps; PPO on the batch: rollout {s['ppo_batch'][2]} "
        f"steps, batch 64, 10 epochs; took {report['wall_s']:.0f} s"
    )
    return "\n".join(lines)


def check_figures(report: dict[str, Any]) -> list[str]:
    """Names of figures or ratios that are not positive finite numbers."""
    values = {**report["figures"], **report["ratios"]}
    return [k for k, v in values.items() if not (math.isfinite(v) and v > 0)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="short measurements (a smoke test)")
    ap.add_argument("--json", type=Path, default=None, help="write every figure as JSON here")
    args = ap.parse_args(argv)
    mode = "quick" if args.quick else "full"
    s = {"mode": mode, **MODES[mode], "env_ids": ENV_IDS, "ppo_env_id": PPO_ENV_ID}
    t0 = time.perf_counter()
    started = time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime())
    load_before = [round(x, 2) for x in os.getloadavg()]
    sections: dict[str, dict[str, float]] = {}
    figures: dict[str, float] = {}
    with Section("controller", sections):
        figures |= controller_figures(s["controller_repeats"])
    with Section("env.step", sections):
        figures |= env_figures(s["env_steps"], s["env_repeats"])
    with Section("batch", sections):
        figures |= batch_figures(s["batch_steps"], s["batch_repeats"])
    with Section("evaluate", sections):
        figures |= evaluate_figures(s["evaluate_seconds"], s["evaluate_runs"])
    with Section("evolution", sections):
        figures |= evolve_figures(s["evolve_repeats"])
    with Section("ppo", sections):
        ppo, skipped = ppo_figures(*s["ppo"])
        figures |= ppo
    with Section("ppo on the batch", sections):
        figures |= ppo_batch_figures(*s["ppo_batch"])
    counted = [e for e in sections.values() if "others_cpu_s" in e]
    contention: dict[str, float] = {}
    if counted:
        wall = sum(e["wall_s"] for e in counted)
        others = sum(e["others_cpu_s"] for e in counted)
        contention = {
            "wall_s": wall,
            "others_cpu_s": others,
            "others_cores": others / wall,
            "steal_s": sum(e["steal_s"] for e in counted),
        }
    report = {
        "started": started,
        "machine": machine(),
        "settings": s,
        "figures": figures,
        "ratios": ratios(figures),
        "skipped": skipped,
        "load": {"before": load_before, "after": [round(x, 2) for x in os.getloadavg()]},
        "contention": contention,
        "sections": sections,
        "wall_s": time.perf_counter() - t0,
    }
    print(render(report))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    bad = check_figures(report)
    if bad:
        print(f"not positive finite: {', '.join(bad)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
