"""The results folder of a benchmark run: ``results.json`` (every number, with the code version,
the config and the machine), ``table.md`` (mean +- std over training seeds, the paper's
figures alongside), ``learning_curves.png``, ``speed.png`` and ``robustness.png``.

Aggregation: each job's value is the mean over its held-out episodes; a contender's figure is
the mean +- std of those over its training seeds. The paper's controllers are deterministic
and untrained (one job), so their +- is the std over the episodes.
"""

from __future__ import annotations

import csv
import io
import json
import os
import platform
import warnings
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench import suite
from amos_gym.bench.contenders import KINDS
from amos_gym.records import atomic_write, code_version, write_json

#: Table columns: metric -> (heading, scale, format).
COLUMNS: dict[str, tuple[str, float, str]] = {
    "episode_return": ("return", 1.0, "{:.1f}"),
    "forward_velocity": ("speed (cm/s)", 100.0, "{:.2f}"),
    "cost_of_transport": ("CoT", 1.0, "{:.2f}"),
    "fell": ("falls (%)", 100.0, "{:.0f}"),
    "collision_events": ("collisions", 1.0, "{:.1f}"),
    "stuck_time": ("stuck (s)", 1.0, "{:.1f}"),
}


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``, else what ``platform`` knows)."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def machine() -> dict[str, Any]:
    """The machine and library versions a run used."""
    out: dict[str, Any] = {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "system": platform.system(),
        "python": platform.python_version(),
    }
    for pkg in ("amos-gym", "numpy", "mujoco", "gymnasium", "stable-baselines3", "torch", "cma"):
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            pass
    return out


def log_start(out: str | Path, command: str | None) -> None:
    """Append this start (or resume) of a run to ``out/starts.json``: its time, command and
    code version, so a report names the code that produced the numbers."""
    import datetime

    path = Path(out) / "starts.json"
    starts = json.loads(path.read_text()) if path.is_file() else []
    now = datetime.datetime.now(datetime.timezone.utc)  # datetime.UTC needs 3.11
    starts.append({"time": now.isoformat(timespec="seconds"),
                   "command": command, "code_version": code_version()})  # fmt: skip
    write_json(path, starts)


# ---------------------------------------------------------------------------- aggregation
def aggregate(cfg: Mapping[str, Any], recs: list[dict[str, Any]]) -> dict[str, Any]:
    """``{task: {contender: {condition: {metric: [mean, std]}, "training": ...}}}``."""
    out: dict[str, Any] = {}
    for task in cfg["tasks"]:
        out[task] = {}
        for cname in cfg["contenders"]:
            rs = [r for r in recs if r["task"] == task and r["contender"] == cname]
            if not rs:
                continue
            entry: dict[str, Any] = {"seeds": [r["seed"] for r in rs], "conditions": {}}
            for cond in rs[0]["conditions"]:
                per = {}
                for m in suite.METRICS:
                    if len(rs) == 1 and rs[0]["seed"] is None:  # over episodes
                        vals = rs[0]["conditions"][cond]["metrics"][m]
                    else:  # over seeds of the episode means
                        vals = [float(np.nanmean(r["conditions"][cond]["metrics"][m])) for r in rs]
                    per[m] = list(suite.summary(vals))
                entry["conditions"][cond] = per
            tr = [r["training"] for r in rs]
            entry["training"] = {
                "env_steps": list(suite.summary([t["env_steps"] for t in tr])),
                "wall_time": list(suite.summary([t["wall_time"] for t in tr])),
            }
            out[task][cname] = entry
    return out


def curves(cfg: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """Learning curves, ``{task: {contender: [{"seed", "env_steps", "return"}]}}``: evolution's
    generation best (mean return of the best candidate on its training episodes) and RL's
    training episode returns."""
    from amos_gym.bench import agents

    res: dict[str, Any] = {}
    for task in cfg["tasks"]:
        res[task] = {}
        for cname, c in cfg["contenders"].items():
            if not KINDS[c["kind"]].trains or task not in c["tasks"]:
                continue
            runs = []
            for seed in cfg["train_seeds"]:
                d = suite.Job(task, cname, seed).train_dir(out)
                if KINDS[c["kind"]].family == "evolution":
                    if not (d / "progress.csv").is_file():
                        continue
                    with open(d / "progress.csv") as f:
                        rows = list(csv.DictReader(f))
                    x = [int(r["env_steps"]) for r in rows]
                    y = [float(r["best"]) for r in rows]
                else:
                    xs, ys = agents.learning_curve(d)
                    x, y = xs.tolist(), ys.tolist()
                if x:
                    runs.append({"seed": seed, "env_steps": x, "return": y})
            if runs:
                res[task][cname] = runs
    return res


def training_configs(cfg: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """What each learner ran with: the RL Zoo section (with the contender's overrides and the
    budget) per task, and each evolution job's resolved ``amos evolve`` config."""
    import yaml

    res: dict[str, Any] = {}
    for cname, c in cfg["contenders"].items():
        kind = KINDS[c["kind"]]
        if not kind.trains:
            continue
        res[cname] = {}
        for task in c["tasks"]:
            if kind.family == "evolution":
                runs = {}
                for seed in cfg["train_seeds"]:
                    f = suite.Job(task, cname, seed).train_dir(out) / "config.yaml"
                    if f.is_file():
                        runs[f"seed{seed}"] = yaml.safe_load(f.read_text())
                res[cname][task] = runs
            else:
                # the file's section with the contender's overrides and the budget
                res[cname][task] = dict(kind.hyperparams(cfg, suite.Job(task, cname, 0)).raw)
    return res


# ---------------------------------------------------------------------------- writing
def _cell(ms: list[float], scale: float, fmt: str) -> str:
    m, s = ms
    if not np.isfinite(m):
        return "-"
    return f"{fmt.format(m * scale)} ± {fmt.format(s * scale)}"


def table(cfg: Mapping[str, Any], agg: Mapping[str, Any]) -> str:
    """The markdown tables: one per task at the nominal condition, then robustness (task
    return under each condition)."""
    lines = []
    for task, entries in agg.items():
        t = cfg["tasks"][task]
        kw = ", ".join(f"{k}={v}" for k, v in t["env_kwargs"].items()) or "defaults"
        lines += [f"### {task}: `{t['env_id']}` ({kw}), {t['seconds']:g} s episodes", ""]
        head = ["contender", *(h for h, _, _ in COLUMNS.values()), "env steps", "train wall (s)"]
        lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        for cname, e in entries.items():
            nom = e["conditions"]["nominal"]
            cells = [_cell(nom[m], sc, f) for m, (_, sc, f) in COLUMNS.items()]
            steps, wall = e["training"]["env_steps"][0], e["training"]["wall_time"][0]
            lines.append(f"| {cname} | " + " | ".join(cells) + f" | {steps:,.0f} | {wall:,.0f} |")
        paper = t.get("paper") or {}
        if "speed" in paper:
            lines += ["", f"The paper's figure: forward speed {100 * paper['speed']:.1f} cm/s "
                      "(the real robot)."]  # fmt: skip
        lines.append("")
    lines += ["### Robustness: task return under each condition (mean ± std)", ""]
    for task, entries in agg.items():
        conds = list(next(iter(entries.values()))["conditions"])
        lines += [f"**{task}**", "", "| contender | " + " | ".join(conds) + " |",
                  "|" + "---|" * (len(conds) + 1)]  # fmt: skip
        for cname, e in entries.items():
            cells = [_cell(e["conditions"][c]["episode_return"], 1.0, "{:.1f}") for c in conds]
            lines.append(f"| {cname} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def _colours(cfg: Mapping[str, Any]) -> dict[str, Any]:
    import matplotlib.pyplot as plt

    return {c: plt.cm.tab10(i % 10) for i, c in enumerate(cfg["contenders"])}


def learning_curves_figure(cfg: Mapping[str, Any], agg: Mapping[str, Any],
                           cur: Mapping[str, Any]):  # fmt: skip
    """Training return against env steps, one panel per task: evolution's generation best, RL's
    rolling mean of 10 training episodes (mean over seeds, band: min-max), and the paper's
    held-out return as a dashed line."""
    import matplotlib.pyplot as plt

    tasks, colour = list(agg), _colours(cfg)
    fig, axes = plt.subplots(1, len(tasks), figsize=(5 * len(tasks), 3.6), squeeze=False)
    for ax, task in zip(axes[0], tasks, strict=True):
        for cname, runs in cur.get(task, {}).items():
            grid = np.linspace(0, max(r["env_steps"][-1] for r in runs), 60)
            ys = []
            for r in runs:
                x, y = np.asarray(r["env_steps"]), np.asarray(r["return"])
                if KINDS[cfg["contenders"][cname]["kind"]].family != "evolution" and len(y) > 10:
                    y = np.convolve(y, np.ones(10) / 10, mode="valid")  # rolling mean
                    x = x[9:]
                ys.append(np.interp(grid, x, y, left=np.nan, right=np.nan))
            ys = np.array(ys)
            with warnings.catch_warnings():  # grid points before a seed's first episode: NaN
                warnings.simplefilter("ignore", RuntimeWarning)
                m, lo, hi = np.nanmean(ys, 0), np.nanmin(ys, 0), np.nanmax(ys, 0)
            evo = KINDS[cfg["contenders"][cname]["kind"]].family == "evolution"
            if evo:  # one point per generation: mark them (a short run has one or two)
                px = np.concatenate([r["env_steps"] for r in runs])
                py = np.concatenate([r["return"] for r in runs])
                ax.plot(px, py, "o", ms=2.5, color=colour[cname], alpha=0.5)
            ax.plot(grid, m, color=colour[cname], label=cname)
            if len(ys) > 1:
                ax.fill_between(grid, lo, hi, color=colour[cname], alpha=0.15, lw=0)
        for cname, e in agg[task].items():
            if not KINDS[cfg["contenders"][cname]["kind"]].trains:
                ax.axhline(e["conditions"]["nominal"]["episode_return"][0], color=colour[cname],
                           ls="--", lw=1, label=f"{cname} (held-out)")  # fmt: skip
        ax.set(title=task, xlabel="env steps", ylabel="training episode return")
        ax.legend(fontsize=7)
    fig.suptitle("Learning curves (evolution: generation best; RL: rolling mean of 10 episodes)")
    fig.tight_layout()
    return fig


def speed_figure(cfg: Mapping[str, Any], agg: Mapping[str, Any]):
    """Forward speed on the held-out episodes (nominal), per contender and task; the paper's
    figure where it has one."""
    import matplotlib.pyplot as plt

    tasks, names, colour = list(agg), list(cfg["contenders"]), _colours(cfg)
    fig, ax = plt.subplots(figsize=(1.2 * len(names) * len(tasks) / 2 + 3, 3.6))
    width = 0.8 / len(names)
    for i, cname in enumerate(names):
        xs, ms, ss = [], [], []
        for k, task in enumerate(tasks):
            if cname in agg[task]:
                v = agg[task][cname]["conditions"]["nominal"]["forward_velocity"]
                xs.append(k + i * width)
                ms.append(100 * v[0])
                ss.append(100 * v[1])
        ax.bar(xs, ms, width, yerr=ss, color=colour[cname], label=cname, capsize=2)
    for k, task in enumerate(tasks):
        sp = (cfg["tasks"][task].get("paper") or {}).get("speed")
        if sp:
            ax.hlines(100 * sp, k - 0.1, k + 0.9, colors="k", linestyles=":",
                      label="paper (real robot)")  # fmt: skip
    ax.set_xticks(np.arange(len(tasks)) + 0.4 - width / 2, tasks)
    ax.set(ylabel="forward speed (cm/s)", title="Speed on held-out episodes (nominal)")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    return fig


def robustness_figure(cfg: Mapping[str, Any], agg: Mapping[str, Any]):
    """Task return under each condition (one argument changed at a time), per task."""
    import matplotlib.pyplot as plt

    tasks, colour = list(agg), _colours(cfg)
    fig, axes = plt.subplots(1, len(tasks), figsize=(5 * len(tasks), 3.8), squeeze=False)
    for ax, task in zip(axes[0], tasks, strict=True):
        conds = list(next(iter(agg[task].values()))["conditions"])
        n = len(agg[task])
        for i, (cname, e) in enumerate(agg[task].items()):
            m = [e["conditions"][c]["episode_return"][0] for c in conds]
            s = [e["conditions"][c]["episode_return"][1] for c in conds]
            x = np.arange(len(conds)) + 0.6 * (i - (n - 1) / 2) / max(n, 1)
            ax.errorbar(x, m, yerr=s, color=colour[cname], marker="o", ms=3, ls="none",
                        capsize=2, label=cname)  # fmt: skip
        for k in range(1, len(conds)):
            ax.axvline(k - 0.5, color="0.9", lw=0.8, zorder=0)
        ax.set_xticks(range(len(conds)), conds, rotation=60, ha="right", fontsize=7)
        ax.set(title=task, ylabel="task return (held-out)")
        ax.legend(fontsize=7)
    fig.suptitle("Robustness: one condition changed at a time from the task's nominal")
    fig.tight_layout()
    return fig


def plots(cfg: Mapping[str, Any], agg: Mapping[str, Any], cur: Mapping[str, Any], out: Path):
    """``learning_curves.png``, ``speed.png`` and ``robustness.png`` in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, fig in (
        ("learning_curves", learning_curves_figure(cfg, agg, cur)),
        ("speed", speed_figure(cfg, agg)),
        ("robustness", robustness_figure(cfg, agg)),
    ):
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90)
        plt.close(fig)
        atomic_write(out / f"{name}.png", buf.getvalue())


def load(out: str | Path) -> dict[str, Any]:
    """A results folder's ``results.json`` (written by :func:`write`)."""
    path = Path(out) / "results.json"
    if not path.is_file():
        raise FileNotFoundError(f"{out} holds no results.json")
    data = json.loads(path.read_text())
    if data.get("format") != "amos-gym/bench":
        raise ValueError(f"{path} is not an amos-gym benchmark result")
    return data


def write(cfg: Mapping[str, Any], out: str | Path, command: str | None = None) -> dict[str, Any]:
    """Write the results folder's report files from the finished jobs in ``out``."""
    out = Path(out)
    recs = suite.records(out)
    if not recs:
        raise FileNotFoundError(f"{out} holds no finished job (eval/)")
    agg = aggregate(cfg, recs)
    cur = curves(cfg, out)
    done = {(r["task"], r["contender"], r["seed"]) for r in recs}
    missing = [j for j in suite.jobs(dict(cfg)) if (j.task, j.contender, j.seed) not in done]
    starts_file = out / "starts.json"
    starts = json.loads(starts_file.read_text()) if starts_file.is_file() else []
    results = {
        "format": "amos-gym/bench",
        "format_version": 1,
        "name": cfg["name"],
        "profile": cfg["profile"],
        "command": starts[0]["command"] if starts else command,
        # the code of the run's first start (and of any resume), else of this report
        "code_version": starts[0]["code_version"] if starts else code_version(),
        "starts": starts,
        "machine": machine(),
        "config": dict(cfg),
        "training_configs": training_configs(cfg, out),
        "budget": cfg["budget"],
        "complete": not missing,
        "missing_jobs": [f"{j.task}/{j.contender}/{j.tag}" for j in missing],
        "results": agg,
        "curves": cur,
        "jobs": recs,
    }
    write_json(out / "results.json", results, indent=None)  # compact: every episode is in it
    md = [f"# Benchmark `{cfg['name']}` (profile {cfg['profile']})", ""]
    if results["command"]:
        md += [f"Command: `{results['command']}`", ""]
    mc = results["machine"]
    md += [f"Machine: {mc['cpu']}, {mc['cores']} cores; code {results['code_version']}. Budget "
           f"{cfg['budget']:,} env steps per training run; {cfg['evaluation']['episodes']} "
           f"held-out episodes per job; training seeds {cfg['train_seeds']}.", ""]  # fmt: skip
    if missing:
        md += [f"**Incomplete**: {len(missing)} jobs not finished: "
               + ", ".join(results["missing_jobs"]), ""]  # fmt: skip
    md.append(table(cfg, agg))
    atomic_write(out / "table.md", "\n".join(md) + "\n")
    plots(cfg, agg, cur, out)
    return results
