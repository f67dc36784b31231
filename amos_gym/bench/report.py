"""The results folder of a benchmark run: ``results.json`` (every number, the code version,
the config, the machine and a ``statistics`` section, :func:`.stats.compute`), ``table.md``
(the tables and the findings) and the figures (:data:`FIGURES`).

Aggregation (:mod:`.stats`): a job's value is the mean over its held-out episodes. A trained
contender's table cell is the mean ± std (``ddof = 1``) of those over its training seeds; an
untrained contender (``paper``, ``stand``) is one job, its ± is the std over the episodes
(``ddof = 1``) and its return spread has its own column. Scores are normalised per task
(``stand`` 0, ``paper`` at nominal 1) and aggregated as the IQM with 95 % stratified-bootstrap
CIs, over the tasks whose normaliser is resolved (:data:`.stats.RESOLVE_SE`; the others keep
their raw returns, :func:`normalisation` says which and why). The report reads only the
results folder (``config.yaml``'s resolved config, ``eval/``, ``train/``, ``starts.json``), so
it works on a partial run.
"""

from __future__ import annotations

import csv
import io
import json
import os
import platform
import warnings
from collections.abc import Mapping, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from amos_gym.bench import stats
from amos_gym.records import atomic_write, code_version, now, write_json

#: ``results.json``'s format version: 2 adds ``statistics`` (``results``: the summary, ddof 1);
#: 3 the normalisers' gap, its standard error and ``resolved`` (unresolved tasks unscored).
FORMAT_VERSION = 3

#: The score cell of a task whose normaliser is not resolved (or missing).
NOT_NORMALISED = "not normalised (see Normalisation)"

#: Table columns: metric -> (heading, scale, format).
COLUMNS: dict[str, tuple[str, float, str]] = {
    "forward_velocity": ("speed (cm/s)", 100.0, "{:.2f}"),
    "cost_of_transport": ("CoT", 1.0, "{:.2f}"),
    "fell": ("falls (%)", 100.0, "{:.0f}"),
    "collision_events": ("collisions", 1.0, "{:.1f}"),
    "stuck_time": ("stuck (s)", 1.0, "{:.1f}"),
    "ground_covered": ("ground covered", 1.0, "{:.2f}"),
    "progress": ("progress (cm/s)", 100.0, "{:.2f}"),
}

#: The figures :func:`write` draws, by file stem.
FIGURES = ("learning_curves", "iqm", "iqm_env_steps", "iqm_cpu_time", "profiles", "improvement",
           "speed", "robustness")  # fmt: skip


def pm_note(cfg: Mapping[str, Any]) -> str:
    """What every "±" of the tables is over."""
    un = ", ".join(f"`{c}`" for c in cfg["contenders"] if not stats.trains(cfg, c)) or "none"
    return ("± is the std (ddof 1) over training seeds of each job's mean over its held-out "
            f"episodes; for the untrained contenders ({un}) it is the std (ddof 1) over their "
            "episodes.")  # fmt: skip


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
    for pkg in ("amos-gym", "numpy", "mujoco", "gymnasium", "stable-baselines3", "torch", "cma",
                "rliable"):  # fmt: skip
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            pass
    return out


def log_start(out: str | Path, command: str | None) -> int:
    """Append this start (or resume) of a run to ``out/starts.json``: its time, command, code
    version and machine, so a report names the code and the machine that produced the numbers;
    returns its index, which every job this start finishes records (``run.start``)."""
    path = Path(out) / "starts.json"
    starts = json.loads(path.read_text()) if path.is_file() else []
    starts.append({"time": now(), "command": command, "code_version": code_version(),
                   "machine": {"cpu": cpu_model(), "cores": os.cpu_count()}})  # fmt: skip
    write_json(path, starts)
    return len(starts) - 1


# ---------------------------------------------------------------------------- the folder
def tag(seed: Any) -> str:
    return "paper" if seed is None else f"seed{seed}"


def train_dir(out: Path, task: str, contender: str, seed: Any) -> Path:
    return Path(out) / "train" / task / contender / tag(seed)


def records(out: str | Path) -> list[dict[str, Any]]:
    """Every finished job's eval record in ``out`` (``eval/<task>/<contender>/<tag>.json``)."""
    return [json.loads(p.read_text()) for p in sorted(Path(out).glob("eval/*/*/*.json"))]


def expected_jobs(cfg: Mapping[str, Any]) -> list[tuple[str, str, Any]]:
    """``(task, contender, seed)`` of every job of the config (seed None: untrained)."""
    return [(t, cname, s) for cname, c in cfg["contenders"].items() for t in c["tasks"]
            for s in (cfg["train_seeds"] if stats.trains(cfg, cname) else [None])]  # fmt: skip


def curves(cfg: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """Learning curves, ``{task: {contender: [{"seed", "env_steps", "return", "wall_time"}]}}``:
    evolution's generation best (``progress.csv``) and RL's training episode returns
    (:func:`.agents.learning_curve`)."""
    res: dict[str, Any] = {}
    for task in cfg["tasks"]:
        res[task] = {}
        for cname, c in cfg["contenders"].items():
            fam = stats.family(cfg, cname)
            if fam not in ("evolution", "rl") or task not in c["tasks"]:
                continue
            runs = []
            for seed in cfg["train_seeds"]:
                d = train_dir(out, task, cname, seed)
                wall: list[float] = []
                if fam == "evolution":
                    if not (d / "progress.csv").is_file():
                        continue
                    with open(d / "progress.csv") as f:
                        rows = list(csv.DictReader(f))
                    x = [int(float(r["env_steps"])) for r in rows]
                    y = [float(r["best"]) for r in rows]
                    wall = [float(r.get("wall_time") or "nan") for r in rows]
                else:
                    if not d.is_dir():
                        continue
                    from amos_gym.bench import agents

                    xs, ys = agents.learning_curve(d)
                    x, y = xs.tolist(), ys.tolist()
                if x:
                    runs.append({"seed": seed, "env_steps": x, "return": y, "wall_time": wall})
            if runs:
                res[task][cname] = runs
    return res


def training_configs(cfg: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """What each learner ran with: each evolution job's resolved ``amos evolve`` config and,
    for RL, the RL Zoo section (with the contender's overrides and the budget) where the
    contender's kind can give it."""
    import yaml

    from amos_gym.bench.contenders import KINDS

    res: dict[str, Any] = {}
    for cname, c in cfg["contenders"].items():
        fam = stats.family(cfg, cname)
        if fam not in ("evolution", "rl"):
            continue
        res[cname] = {}
        for task in c["tasks"]:
            if fam == "evolution":
                runs = {}
                for seed in cfg["train_seeds"]:
                    f = train_dir(out, task, cname, seed) / "config.yaml"
                    if f.is_file():
                        runs[tag(seed)] = yaml.safe_load(f.read_text())
                res[cname][task] = runs
                continue
            try:
                from amos_gym.bench import suite

                kind = KINDS[c["kind"]]
                res[cname][task] = dict(kind.hyperparams(cfg, suite.Job(task, cname, 0)).raw)
            except Exception as e:  # a report of a partial run still writes
                res[cname][task] = {"error": f"{type(e).__name__}: {e}"}
    return res


# ---------------------------------------------------------------------------- tables
def _f(v: float, fmt: str = "{:.2f}") -> str:
    return fmt.format(v) if v is not None and np.isfinite(v) else "-"


def _ci(e: Mapping[str, Any] | None, fmt: str = "{:.2f}") -> str:
    """``IQM [lo, hi]`` (or ``p [lo, hi]``) of an estimate."""
    if not e:
        return "-"
    v = e.get("iqm", e.get("p"))
    lo, hi = e["ci"]
    if e.get("runs", 2) < 2:
        return f"{_f(v, fmt)} (one run)"
    return f"{_f(v, fmt)} [{_f(lo, fmt)}, {_f(hi, fmt)}]"


def _pm(e: Mapping[str, Any] | None, scale: float = 1.0, fmt: str = "{:.2f}") -> str:
    if not e or not np.isfinite(e["mean"]):
        return "-"
    if e["std"] is None or not np.isfinite(e["std"]):
        return _f(e["mean"] * scale, fmt)
    return f"{_f(e['mean'] * scale, fmt)} ± {_f(e['std'] * scale, fmt)}"


def _snapshot_cell(e: Mapping[str, Any] | None, tasks: list[str]) -> str:
    """A snapshot's IQM cell; one over fewer tasks than its row (``tasks``) names them."""
    fewer = e is not None and sorted(e["task_names"]) != tasks
    return _ci(e) + (f" (on {', '.join(sorted(e['task_names']))} only)" if fewer else "")


def _row_name(cfg: Mapping[str, Any], cname: str) -> str:
    return cname


def task_table(cfg: Mapping[str, Any], st: Mapping[str, Any], task: str) -> list[str]:
    """The nominal table of one task."""
    t, summ = cfg["tasks"][task], st["summary"].get(task, {})
    kw = ", ".join(f"{k}={v}" for k, v in t["env_kwargs"].items()) or "defaults"
    lines = [f"### {task}: `{t['env_id']}` ({kw}), {t['eval_seconds']:g} s episodes"
             if "eval_seconds" in t else f"### {task}: `{t['env_id']}` ({kw})", ""]  # fmt: skip
    has = {m for e in summ.values() for m in e["conditions"].get("nominal", {})}
    cols = {m: c for m, c in COLUMNS.items() if m in has}
    head = ["contender", "return (± over seeds)", "return (± over episodes)",
            "score IQM [95 % CI]", *(h for h, _, _ in cols.values()), "env steps / budget",
            "train wall (s)"]  # fmt: skip
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    per_task = st["per_task"].get("nominal", {}).get(task, {})
    scored = stats.is_resolved(st["normalisation"]["tasks"].get(task))
    for cname, e in summ.items():
        nom = e["conditions"].get("nominal", {})
        ret = nom.get("episode_return")
        seeds_col, ep_col = (_pm(ret, 1, "{:.1f}"), "-") if e["over"] == "seeds" else (
            _f(ret["mean"], "{:.1f}") if ret else "-", _pm(ret, 1, "{:.1f}"))  # fmt: skip
        cells = [_row_name(cfg, cname), seeds_col, ep_col,
                 _ci(per_task.get(cname)) if scored else NOT_NORMALISED]  # fmt: skip
        cells += [_pm(nom.get(m), sc, f) for m, (_, sc, f) in cols.items()]
        tr = e["training"]
        budget = cfg["contenders"][cname].get("budgets", {}).get(task) or tr["budget"]["mean"]
        if stats.trains(cfg, cname):
            cells += [f"{_f(tr['env_steps']['mean'], '{:,.0f}')} / {_f(budget, '{:,.0f}')}",
                      _f(tr["wall_time"]["mean"], "{:,.0f}")]  # fmt: skip
        else:
            cells += ["0 (untrained)", "0"]
        lines.append("| " + " | ".join(cells) + " |")
    paper = t.get("paper") or {}
    if "speed" in paper:
        lines += ["", f"The paper's figure: forward speed {100 * paper['speed']:.1f} cm/s "
                  "(the real robot)."]  # fmt: skip
    return [*lines, ""]


def table(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> str:
    """The markdown tables: per task at nominal, the IQM per snapshot budget, the IQM and the
    probability of improvement per condition, and the task return under each condition."""
    boot = f"stratified-bootstrap CI ({st['reps']} resamples, seed {st['seed']})."
    lines = [pm_note(cfg), "Score: normalised return, `stand` 0 and `paper` at nominal 1 "
             "(per task); IQM [95 % CI]: interquartile mean over training seeds with the 95 % "
             + boot, ""]  # fmt: skip
    for task in cfg["tasks"]:
        if st["summary"].get(task):
            lines += task_table(cfg, st, task)
    un = st["normalisation"]["unnormalised"]
    if un:
        lines += [f"No normalised score on {', '.join(un)}: `stand` or `paper` has no record "
                  "there.", ""]  # fmt: skip
    lines += [aggregates_note(st), ""]
    snaps = st["snapshots"]
    budgets = sorted({int(b) for v in snaps.values() for b in v})
    if budgets:
        lines += ["### Score IQM [95 % CI] over tasks at each snapshot (env steps of training)",
                  "", "| contender | " + " | ".join(f"{b:,}" for b in budgets) + " | tasks |",
                  "|" + "---|" * (len(budgets) + 2)]  # fmt: skip
        for cname, v in snaps.items():
            tasks = sorted({t for e in v.values() for t in e["task_names"]})
            lines.append(f"| {cname} | " + " | ".join(_snapshot_cell(v.get(str(b)), tasks)
                         for b in budgets) + f" | {', '.join(tasks)} |")  # fmt: skip
        lines.append("")
    pairs = st.get("snapshot_pairs") or []
    if pairs:
        lines += ["### Evolution against RL at equal env steps: P(X > Y) [95 % CI] at each "
                  "snapshot", "", "On the raw nominal returns of the tasks both have at that "
                  "snapshot (per task the fraction of seed pairs where X's return is above "
                  "Y's, averaged over tasks); the CI resamples both contenders' training seeds.",
                  "", "| env steps | X | Y | P(X > Y) [95 % CI] | seeds (X, Y) | tasks |",
                  "|---|---|---|---|---|---|"]  # fmt: skip
        for e in pairs:
            seeds, p = f"{e['runs'][0]}, {e['runs'][1]}", _ci({"p": e["p"], "ci": e["ci"]})
            lines.append(f"| {e['budget']:,} | {e['x']} | {e['y']} | {p} | {seeds} | "
                         f"{', '.join(e['task_names'])} |")  # fmt: skip
        lines.append("")
    conds = list(st["iqm"])
    if conds:
        lines += ["### Robustness: score IQM [95 % CI] over tasks under each condition", "",
                  "| contender | " + " | ".join(conds) + " | tasks |",
                  "|" + "---|" * (len(conds) + 2)]  # fmt: skip
        names = list(dict.fromkeys(c for cond in conds for c in st["iqm"][cond]))
        for cname in names:
            e0 = next(st["iqm"][c][cname] for c in conds if cname in st["iqm"][c])
            tasks = ", ".join(e0["task_names"]) + ("" if e0["all_tasks"] else " (not all)")
            lines.append(f"| {_row_name(cfg, cname)} | "
                         + " | ".join(_ci(st["iqm"][c].get(cname)) for c in conds)
                         + f" | {tasks} |")  # fmt: skip
        lines += [
            "",
            "### Probability of improvement over the paper [95 % CI]",
            "",
            "| contender | " + " | ".join(conds) + " | tasks |",
            "|" + "---|" * (len(conds) + 2),
        ]
        names = list(dict.fromkeys(c for cond in conds for c in st["improvement"][cond]))
        for cname in names:
            e0 = next(st["improvement"][c][cname] for c in conds if cname in st["improvement"][c])
            lines.append(
                f"| {_row_name(cfg, cname)} | "
                + " | ".join(_ci(st["improvement"][c].get(cname)) for c in conds)
                + f" | {', '.join(e0['task_names'])} |"
            )
        lines += ["", "### Robustness: task return under each condition (± as above)", ""]
    for task in cfg["tasks"]:
        summ = st["summary"].get(task)
        if not summ:
            continue
        tc = list(next(iter(summ.values()))["conditions"])
        lines += [f"**{task}**", "", "| contender | " + " | ".join(tc) + " |",
                  "|" + "---|" * (len(tc) + 1)]  # fmt: skip
        for cname, e in summ.items():
            cells = [_pm(e["conditions"].get(c, {}).get("episode_return"), 1, "{:.1f}")
                     for c in tc]  # fmt: skip
            lines.append(f"| {_row_name(cfg, cname)} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


# ---------------------------------------------------------------------------- normalisation
def _num(v: Any) -> str:
    return _f(v, "{:.2f}") if isinstance(v, int | float) else "-"


def rule_sentence(st: Mapping[str, Any]) -> str:
    """The sentence that states the rule of :func:`.stats.normalisers` and names the tasks whose
    normaliser it does not resolve, with their numbers."""
    norm = st["normalisation"]
    lo, hi, k = norm["lower"], norm["upper"], norm["resolve_se"]
    rule = (f"A task's normaliser is resolved only where R_{hi} - R_{lo} > {k:g} SE, SE = "
            f"sqrt(SE_{hi}^2 + SE_{lo}^2) with each SE the std (ddof 1) over the contender's "
            "held-out episodes at nominal / sqrt(n); a task whose normaliser is not resolved "
            "gets no normalised score, its tables keep the raw returns and no aggregate of "
            "scores over tasks (IQM, performance profiles) counts it; the probability of "
            "improvement, which compares runs per task and needs no normaliser, counts every "
            "task")  # fmt: skip
    un = [(t, norm["tasks"][t]) for t in norm["unresolved"]]
    if not un:
        return rule + ": every task's normaliser is resolved."
    which = "; ".join(f"{t} (R_{lo} {_num(v['stand'])}, R_{hi} {_num(v['paper'])}, gap "
                      f"{_num(v['gap'])}, SE {_num(v['se'])}, {k:g} SE {_num(k * v['se'])})"
                      for t, v in un)  # fmt: skip
    return f"{rule}: not resolved on {which}."


def normalisation(st: Mapping[str, Any]) -> list[str]:
    """The normalisers per task (R_stand, R_paper, the gap, its SE, whether it is resolved) and
    :func:`rule_sentence`."""
    norm = st["normalisation"]
    lo, hi, k = norm["lower"], norm["upper"], norm["resolve_se"]
    head = ["task", f"R_{lo}", f"R_{hi}", f"gap R_{hi} - R_{lo}", "SE of the gap", f"{k:g} SE",
            "resolved"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for t, v in norm["tasks"].items():
        cells = [t, _num(v["stand"]), _num(v["paper"]), _num(v["gap"]), _num(v["se"]),
                 _num(k * v["se"]), "yes" if v["resolved"] else "**no**"]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", rule_sentence(st)]
    if norm["unnormalised"]:
        lines += ["", f"Not normalised (no record of both): {', '.join(norm['unnormalised'])}."]
    return lines


def aggregates_note(st: Mapping[str, Any]) -> str:
    """Which tasks every aggregate over tasks is over, which it leaves out and why, and the
    contenders it has no row for."""
    norm = st["normalisation"]
    left = norm["unresolved"] + norm["unnormalised"]
    if not norm["aggregated"]:
        return (f"No aggregate over tasks: no task's normaliser is resolved ({', '.join(left)}: "
                "see Normalisation); the task tables hold the raw returns.")  # fmt: skip
    out = (f"Every aggregate of scores over tasks below (IQM per snapshot and per condition, "
           f"performance profiles) is over the tasks whose normaliser is "
           f"resolved, {', '.join(norm['aggregated'])} (a contender that runs some of them: over "
           "those, its tasks column says which)")  # fmt: skip
    if left:
        out += f"; it leaves out {', '.join(left)} (no normalised score: see Normalisation)"
    none = norm["no_aggregate"]
    if none:
        out += (f"; {', '.join(none)} {'runs' if len(none) == 1 else 'run'} none of them and "
                f"{'has' if len(none) == 1 else 'have'} no aggregate of scores (raw returns in "
                "the task tables)")  # fmt: skip
    return out + (
        ". The probability of improvement over the paper needs no normaliser (it "
        "compares runs per task): it is over every task of a contender that the paper "
        "runs too, its tasks column says which."
    )


# ---------------------------------------------------------------------------- findings
def _tasks_phrase(e: Mapping[str, Any]) -> str:
    return ", ".join(e["task_names"]) + ("" if e.get("all_tasks", True) else
                                         " (the tasks it runs)")  # fmt: skip


def _side(lo: float, hi: float, ref: float) -> int:
    """1 where a 95 % CI lies above ``ref``, -1 below, 0 where it contains it, all three as
    printed (2 decimals): a bound that prints as the reference never makes a difference."""
    lo, hi, ref = round(lo, 2), round(hi, 2), round(ref, 2)
    return 1 if lo > ref else -1 if hi < ref else 0


def _improvement_sentence(est: str, x: str, y: str, lo: float, hi: float) -> str:
    """``est`` (a P(x > y) with its CI) and what its CI shows against probability 0.5."""
    side = _side(lo, hi, 0.5)
    if side > 0:
        return f"{est}: {x} improves on {y} (95 % CI above 0.5)."
    if side < 0:
        return f"{est}: {y} improves on {x} (95 % CI below 0.5)."
    return f"{est}: no difference shown (95 % CI contains 0.5)."


#: Training seeds a contender needs before a finding compares it (the field's minimum).
MIN_SEEDS = 5


def findings(st: Mapping[str, Any], min_seeds: int = MIN_SEEDS) -> list[str]:
    """The findings as sentences, each from an interval of ``st``: a difference from the
    paper's score (1 at nominal; its own score under another condition) or from probability 0.5
    only where the 95 % CI excludes it, "no difference shown" where it contains it; the same at
    each snapshot budget (the learning-curve study), and for evolution against RL there
    (:func:`.stats.snapshot_pairs`: from probability 0.5). Untrained
    contenders (one run) have no interval: their sentences (at nominal) state the score and no
    comparison; a contender with fewer than ``min_seeds`` training seeds (a run not finished)
    gets its estimate and no comparison. A task whose normaliser is not resolved has no score:
    no finding cites one (the probability of improvement, rank-based, counts its raw returns);
    one sentence per such task says so."""
    out = []
    for cond, per in st["iqm"].items():
        where = "at nominal" if cond == "nominal" else f"under {cond}"
        ref = 1.0 if cond == "nominal" else (per.get(stats.UPPER) or {}).get("iqm")
        for cname, e in per.items():
            if cname == stats.UPPER:
                continue
            v, (lo, hi) = e["iqm"], e["ci"]
            est = f"IQM {v:.2f} [{lo:.2f}, {hi:.2f}]"
            if e["runs"] < 2:
                if cond == "nominal":
                    out.append(f"{cname} (untrained, one run) scores {v:.2f} {where} on "
                               f"{_tasks_phrase(e)}; no interval (no training seeds).")  # fmt: skip
                continue
            if ref is None:
                continue
            if e["runs"] < min_seeds:
                out.append(f"{cname}'s {est} {where} on {_tasks_phrase(e)} rests on "
                           f"{e['runs']} training seeds, fewer than {min_seeds}: no comparison "
                           "stated.")  # fmt: skip
                continue
            paper = f"the paper's {ref:.2f}" if cond != "nominal" else "the paper's 1"
            if _side(lo, hi, ref) > 0:
                out.append(f"{cname}'s {est} is above {paper} {where} on {_tasks_phrase(e)} "
                           "(95 % CI excludes it).")  # fmt: skip
            elif _side(lo, hi, ref) < 0:
                out.append(f"{cname}'s {est} is below {paper} {where} on {_tasks_phrase(e)} "
                           "(95 % CI excludes it).")  # fmt: skip
            else:
                out.append(f"{cname}'s {est} {where} on {_tasks_phrase(e)}: no difference from "
                           f"{paper} shown (95 % CI contains it).")  # fmt: skip
    runs = {c: e["runs"] for c, e in st["iqm"].get("nominal", {}).items()}
    for cname, e in st["improvement"].get("nominal", {}).items():
        # its own runs: the seeds with a record on every task it is over
        if e.get("runs", runs.get(cname, 0)) < max(2, min_seeds):
            continue
        p, (lo, hi) = e["p"], e["ci"]
        on = f" on {', '.join(e['task_names'])}" if e.get("task_names") else ""
        est = f"P({cname} > paper) = {p:.2f} [{lo:.2f}, {hi:.2f}] at nominal{on}"
        out.append(_improvement_sentence(est, cname, "the paper", lo, hi))
    snaps = st.get("snapshots") or {}
    for b in sorted({int(b) for per in snaps.values() for b in per}):
        for cname, per in snaps.items():
            e = per.get(str(b))
            if e is None or e["runs"] < 2:
                continue
            m, (lo, hi) = e["iqm"], e["ci"]
            head = f"At {b:,} env steps, {cname}'s IQM {m:.2f} [{lo:.2f}, {hi:.2f}] at nominal on "
            on = ", ".join(e["task_names"])
            if e["runs"] < min_seeds:
                out.append(f"{head}{on} rests on {e['runs']} training seeds, fewer than "
                           f"{min_seeds}: no comparison stated.")  # fmt: skip
            elif _side(lo, hi, 1.0) > 0:
                out.append(f"{head}{on} is above the paper's 1 (95 % CI excludes it).")
            elif _side(lo, hi, 1.0) < 0:
                out.append(f"{head}{on} is below the paper's 1 (95 % CI excludes it).")
            else:
                out.append(f"{head}{on}: no difference from the paper's 1 shown (95 % CI "
                           "contains it).")  # fmt: skip
    for e in st.get("snapshot_pairs") or []:
        x, y, p, (lo, hi) = e["x"], e["y"], e["p"], e["ci"]
        est = (f"At {e['budget']:,} env steps, P({x} > {y}) = {p:.2f} [{lo:.2f}, {hi:.2f}] at "
               f"nominal on {', '.join(e['task_names'])}")  # fmt: skip
        if min(e["runs"]) < min_seeds:
            out.append(f"{est} rests on {min(e['runs'])} training seeds of one of them, fewer "
                       f"than {min_seeds}: no comparison stated.")  # fmt: skip
        else:
            out.append(_improvement_sentence(est, x, y, lo, hi))
    norm = st.get("normalisation") or {}
    for task in norm.get("unresolved", []):
        v, k = norm["tasks"][task], norm["resolve_se"]
        out.append(f"No score on {task}: its normaliser is not resolved (R_{norm['upper']} - "
                   f"R_{norm['lower']} = {v['gap']:.2f}, not above {k:g} SE = "
                   f"{k * v['se']:.2f}); no finding on scores rests on it (the probability of "
                   "improvement counts it, on raw returns), and its contenders' raw returns are "
                   "in its task table.")  # fmt: skip
    return out


# ---------------------------------------------------------------------------- figures
def _colours(cfg: Mapping[str, Any]) -> dict[str, Any]:
    import matplotlib.pyplot as plt

    return {c: plt.cm.tab10(i % 10) for i, c in enumerate(cfg["contenders"])}


def _legend_outside(fig: Any, axes: Any) -> None:
    """One legend for the figure, to the right of the axes (it hides no data)."""
    handles, labels = {}, {}
    for ax in np.ravel(axes):
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
            labels[lab] = lab
    if handles:
        fig.legend(list(handles.values()), list(handles), loc="center left",
                   bbox_to_anchor=(1.0, 0.5), fontsize=8, frameon=False)  # fmt: skip


def _count_axis(ax: Any) -> None:
    """Readable large counts on the x axis: at most 5 ticks, 100k and 1M rather than 100000."""
    from matplotlib.ticker import EngFormatter, MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.xaxis.set_major_formatter(EngFormatter(sep=""))


def _titled(fig: Any, title: str) -> None:
    """The figure's title above its panels (room kept for it, however tall the figure)."""
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.25 / fig.get_figheight()))


def _panels(n: int, w: float = 4.6, h: float = 3.4) -> tuple[Any, Any]:
    import matplotlib.pyplot as plt

    cols = min(n, 3)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(w * cols, h * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes


def learning_curves_figure(cfg: Mapping[str, Any], st: Mapping[str, Any],
                           cur: Mapping[str, Any]) -> Any:  # fmt: skip
    """Training return against env steps, one panel per task: evolution's generation best (a
    line per seed, markers at generations), RL's rolling mean of 10 training episodes (a thin
    line per seed, their mean thick), the untrained contenders' held-out return dashed."""
    tasks, colour = [t for t in cfg["tasks"] if st["summary"].get(t)], _colours(cfg)
    fig, axes = _panels(max(len(tasks), 1))
    for ax, task in zip(axes.ravel(), tasks, strict=False):
        for cname, runs in cur.get(task, {}).items():
            evo = stats.family(cfg, cname) == "evolution"
            ys, end = [], max(r["env_steps"][-1] for r in runs)
            grid = np.linspace(0, end, 80)
            for k, r in enumerate(runs):
                x, y = np.asarray(r["env_steps"], float), np.asarray(r["return"], float)
                if not evo and len(y) > 10:
                    y, x = np.convolve(y, np.ones(10) / 10, mode="valid"), x[9:]
                label = (f"{cname} (per seed)" if evo else None) if k == 0 else None
                ax.plot(x, y, "-o" if evo else "-", ms=2, lw=1.0 if evo else 0.8,
                        alpha=0.7 if evo else 0.35, color=colour[cname], label=label)  # fmt: skip
                ys.append(np.interp(grid, x, y, left=np.nan, right=np.nan))
            if not evo:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RuntimeWarning)
                    ax.plot(grid, np.nanmean(ys, 0), color=colour[cname], lw=2,
                            label=f"{cname} (mean of seeds)")  # fmt: skip
        for cname, e in st["summary"][task].items():
            if e["over"] == "episodes" and "nominal" in e["conditions"]:
                ax.axhline(e["conditions"]["nominal"]["episode_return"]["mean"], ls="--", lw=1,
                           color=colour[cname], label=f"{cname} (held-out)")  # fmt: skip
        ax.set(title=task, xlabel="env steps", ylabel="training episode return")
        _count_axis(ax)
    _legend_outside(fig, axes)
    _titled(fig, "Learning curves (evolution: generation best; RL: rolling mean of 10 episodes)")
    return fig


def iqm_over_figure(cfg: Mapping[str, Any], st: Mapping[str, Any],
                    x: str = "env_steps") -> Any:  # fmt: skip
    """Per task, each trained contender's score IQM over seeds with its 95 % CI band at its
    snapshots, against env steps (``x="env_steps"``), training CPU seconds (``"cpu_time"``,
    the training process's own) or wall seconds (``"wall_time"``); the paper at 1 and standing
    at 0 dashed."""
    tasks = list(st["per_task_snapshots"]) or list(cfg["tasks"])
    colour = _colours(cfg)
    fig, axes = _panels(max(len(tasks), 1))
    for ax, task in zip(axes.ravel(), tasks, strict=False):
        for cname, rows in st["per_task_snapshots"].get(task, {}).items():
            xs = np.array([r[x] for r in rows], float)
            m = np.array([r["iqm"] for r in rows])
            lo, hi = np.array([r["ci"] for r in rows]).T
            ax.plot(xs, m, "-o", ms=3, color=colour[cname], label=cname)
            if len(xs) > 1:
                ax.fill_between(xs, lo, hi, color=colour[cname], alpha=0.2, lw=0)
            else:  # one snapshot (a budget at the first one): its CI as an error bar
                ax.errorbar(xs, m, yerr=[m - lo, hi - m], color=colour[cname], capsize=3, lw=1)
        ax.axhline(1, color="k", ls="--", lw=0.8, label="paper (nominal) = 1")
        ax.axhline(0, color="0.5", ls=":", lw=0.8, label="stand = 0")
        ax.set(title=task, ylabel="normalised score IQM (95 % CI)",
               xlabel={"env_steps": "env steps", "cpu_time": "training CPU time (s)"}.get(
                   x, "training wall time (s)"))  # fmt: skip
        _count_axis(ax)
    _legend_outside(fig, axes)
    _titled(fig, "Score IQM over training seeds at the snapshots (band or bar: 95 % bootstrap CI)")
    return fig


def _intervals(ax: Any, names: Sequence[str], est: Mapping[str, Any], colour: Any,
               key: str = "iqm") -> None:  # fmt: skip
    for i, c in enumerate(names):
        e = est[c]
        lo, hi = e["ci"]
        ax.plot([lo, hi], [i, i], lw=6, alpha=0.5, color=colour[c], solid_capstyle="butt")
        ax.plot([e[key]], [i], "|", ms=12, color="k")
    ax.set_yticks(range(len(names)), names)
    ax.set_ylim(-0.6, len(names) - 0.4)


def iqm_figure(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> Any:
    """Score IQM over tasks with its 95 % CI per contender, a panel per condition."""
    conds, colour = list(st["iqm"]), _colours(cfg)
    fig, axes = _panels(max(len(conds), 1), 4.0, 0.4 * len(cfg["contenders"]) + 1.2)
    for ax, cond in zip(axes.ravel(), conds, strict=False):
        names = list(st["iqm"][cond])
        _intervals(ax, names, st["iqm"][cond], colour)
        ax.axvline(1, color="k", ls="--", lw=0.8)
        ax.set(title=cond, xlabel="normalised score IQM")
    _titled(fig, "IQM of the normalised score (bar: 95 % CI; dashed: the paper at nominal)")
    return fig


def profiles_figure(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> Any:
    """Performance profiles (score distributions) at nominal with their 95 % CI bands."""
    import matplotlib.pyplot as plt

    colour = _colours(cfg)
    fig, ax = plt.subplots(figsize=(6, 3.8))
    prof = st.get("profiles") or {}
    tau = np.asarray(prof.get("tau", []))
    for cname, p in (prof.get("contenders") or {}).items():
        ax.plot(tau, p["profile"], color=colour[cname], label=cname)
        ax.fill_between(tau, p["ci"][0], p["ci"][1], color=colour[cname], alpha=0.2, lw=0)
    ax.axvline(1, color="k", ls="--", lw=0.8, label="paper (nominal) = 1")
    agg = ", ".join((st.get("normalisation") or {}).get("aggregated") or [])
    ax.set(xlabel="normalised score τ", ylabel="fraction of runs with score > τ",
           title=f"Performance profiles at nominal (band: 95 % CI)\nover {agg}")  # fmt: skip
    _legend_outside(fig, ax)
    fig.tight_layout()
    return fig


def improvement_figure(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> Any:
    """P(contender > paper) with its 95 % CI, a panel per condition."""
    conds = [c for c in st["improvement"] if st["improvement"][c]] or ["nominal"]
    colour = _colours(cfg)
    fig, axes = _panels(len(conds), 4.0, 0.4 * len(cfg["contenders"]) + 1.2)
    for ax, cond in zip(axes.ravel(), conds, strict=False):
        est = st["improvement"].get(cond, {})
        _intervals(ax, list(est), est, colour, key="p")
        ax.axvline(0.5, color="k", ls="--", lw=0.8)
        ax.set(title=cond, xlabel="P(contender > paper)", xlim=(-0.02, 1.02))
    _titled(fig, "Probability of improvement over the paper (bar: 95 % CI)")
    return fig


def speed_figure(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> Any:
    """Forward speed on the held-out episodes (nominal), per contender and task, ± as in the
    tables; the paper's figure (the real robot) where it has one."""
    import matplotlib.pyplot as plt

    summ, colour = st["summary"], _colours(cfg)
    tasks, names = [t for t in cfg["tasks"] if summ.get(t)], list(cfg["contenders"])
    fig, ax = plt.subplots(figsize=(0.3 * len(names) * len(tasks) + 3, 3.6))
    width = 0.8 / max(len(names), 1)
    for i, cname in enumerate(names):
        xs, ms, ss = [], [], []
        for k, task in enumerate(tasks):
            v = summ[task].get(cname, {}).get("conditions", {}).get("nominal", {})
            if "forward_velocity" in v:
                xs.append(k + i * width)
                ms.append(100 * v["forward_velocity"]["mean"])
                ss.append(100 * np.nan_to_num(v["forward_velocity"]["std"]))
        if xs:  # a contender with no finished job gets no legend entry
            ax.bar(xs, ms, width, yerr=ss, color=colour[cname], label=cname, capsize=2)
    for k, task in enumerate(tasks):
        sp = (cfg["tasks"][task].get("paper") or {}).get("speed")
        if sp:
            ax.hlines(100 * sp, k - 0.1, k + 0.9, colors="k", linestyles=":",
                      label="paper's figure (real robot)")  # fmt: skip
    ax.set_xticks(np.arange(len(tasks)) + 0.4 - width / 2, tasks)
    ax.set(ylabel="forward speed (cm/s)", title="Speed on held-out episodes (nominal)")
    _legend_outside(fig, ax)
    fig.tight_layout()
    return fig


def robustness_figure(cfg: Mapping[str, Any], st: Mapping[str, Any]) -> Any:
    """Task return under each condition (one argument changed at a time), per task; bars: the
    std of the tables (over seeds, or over episodes for the untrained contenders)."""
    summ, colour = st["summary"], _colours(cfg)
    tasks = [t for t in cfg["tasks"] if summ.get(t)]
    fig, axes = _panels(max(len(tasks), 1), 5.0, 3.8)
    for ax, task in zip(axes.ravel(), tasks, strict=False):
        conds = list(next(iter(summ[task].values()))["conditions"])
        n = len(summ[task])
        for i, (cname, e) in enumerate(summ[task].items()):
            r = [e["conditions"].get(c, {}).get("episode_return") for c in conds]
            m = [v["mean"] if v else np.nan for v in r]
            s = [np.nan_to_num(v["std"]) if v else 0.0 for v in r]
            x = np.arange(len(conds)) + 0.6 * (i - (n - 1) / 2) / max(n, 1)
            ax.errorbar(x, m, yerr=s, color=colour[cname], marker="o", ms=3, ls="none",
                        capsize=2, label=cname)  # fmt: skip
        ax.set_xticks(range(len(conds)), conds, rotation=60, ha="right", fontsize=7)
        ax.set(title=task, ylabel="task return (held-out)")
    _legend_outside(fig, axes)
    _titled(fig, "Robustness: one condition changed at a time from the task's nominal")
    return fig


def figures(cfg: Mapping[str, Any], st: Mapping[str, Any], cur: Mapping[str, Any]) -> dict:
    """Every figure of :data:`FIGURES`, by name."""
    return {
        "learning_curves": learning_curves_figure(cfg, st, cur),
        "iqm": iqm_figure(cfg, st),
        "iqm_env_steps": iqm_over_figure(cfg, st, "env_steps"),
        "iqm_cpu_time": iqm_over_figure(cfg, st, "cpu_time"),
        "profiles": profiles_figure(cfg, st),
        "improvement": improvement_figure(cfg, st),
        "speed": speed_figure(cfg, st),
        "robustness": robustness_figure(cfg, st),
    }


def plots(cfg: Mapping[str, Any], st: Mapping[str, Any], cur: Mapping[str, Any],
          out: Path) -> None:  # fmt: skip
    """The figures as ``<name>.png`` in ``out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    for name, fig in figures(cfg, st, cur).items():
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
        plt.close(fig)
        atomic_write(out / f"{name}.png", buf.getvalue())


def legacy(st: Mapping[str, Any]) -> dict[str, Any]:
    """``{task: {contender: {"seeds", "conditions": {cond: {metric: [mean, std]}}, "training":
    {"env_steps": [mean, std], "wall_time": [mean, std]}}}}``: the summary (std ddof 1, over
    seeds or, untrained, over episodes) in the shape of ``results.json``'s format 1."""
    out: dict[str, Any] = {}
    for task, per in st["summary"].items():
        out[task] = {}
        for cname, e in per.items():
            out[task][cname] = {
                "seeds": e["seeds"], "over": e["over"],
                "conditions": {c: {m: [v["mean"], v["std"]] for m, v in ms.items()}
                               for c, ms in e["conditions"].items()},
                "training": {k: [e["training"][k]["mean"], e["training"][k]["std"]]
                             for k in ("env_steps", "wall_time")},
            }  # fmt: skip
    return out


# ---------------------------------------------------------------------------- entry points
def load(out: str | Path) -> dict[str, Any]:
    """A results folder's ``results.json`` (written by :func:`write`)."""
    path = Path(out) / "results.json"
    if not path.is_file():
        raise FileNotFoundError(f"{out} holds no results.json")
    data = json.loads(path.read_text())
    if data.get("format") != "amos-gym/bench":
        raise ValueError(f"{path} is not an amos-gym benchmark result")
    return data


def header(res: Mapping[str, Any]) -> list[str]:
    """The first lines of ``table.md``: command, code, machine, what is missing."""
    cfg = res["config"]
    md = [f"# Benchmark `{cfg['name']}` (profile {cfg.get('profile')})", ""]
    if res["command"]:
        md += [f"Command: `{res['command']}`", ""]
    mc = res["machine"]
    md += [f"Machine: {mc['cpu']}, {mc['cores']} cores; code {res['code_version']}; "
           f"{cfg['evaluation']['episodes']} held-out episodes per job; training seeds "
           f"{cfg['train_seeds']}.", ""]  # fmt: skip
    if res["missing_jobs"]:
        md += [f"**Incomplete**: {len(res['missing_jobs'])} jobs not finished: "
               + ", ".join(res["missing_jobs"]), ""]  # fmt: skip
    return md


def write(cfg: Mapping[str, Any], out: str | Path, command: str | None = None,
          reps: int = 2000, seed: int = 0) -> dict[str, Any]:  # fmt: skip
    """Write the results folder's report files from the finished jobs in ``out``; ``reps``
    and ``seed``: the bootstrap's (:mod:`.stats`)."""
    out = Path(out)
    recs = records(out)
    if not recs:
        raise FileNotFoundError(f"{out} holds no finished job (eval/)")
    st = stats.compute(cfg, recs, reps=reps, seed=seed)
    cur = curves(cfg, out)
    done = {(r["task"], r["contender"], r["seed"]) for r in recs}
    missing = [j for j in expected_jobs(cfg) if j not in done]
    starts_file = out / "starts.json"
    starts = json.loads(starts_file.read_text()) if starts_file.is_file() else []
    results = {
        "format": "amos-gym/bench",
        "format_version": FORMAT_VERSION,
        "name": cfg["name"],
        "profile": cfg.get("profile"),
        "command": starts[0]["command"] if starts else command,
        # the code of the run's first start (and of any resume), else of this report
        "code_version": starts[0]["code_version"] if starts else code_version(),
        "starts": starts,
        "machine": machine(),
        "config": dict(cfg),
        "training_configs": training_configs(cfg, out),
        "complete": not missing,
        "missing_jobs": [f"{t}/{c}/{tag(s)}" for t, c, s in missing],
        "wall_time": {
            "training": float(sum((r.get("training") or {}).get("wall_time") or 0 for r in recs)),
            "evaluation": float(sum(r.get("eval_wall_time") or 0 for r in recs)),
        },
        "statistics": st,
        "findings": findings(st),
        "results": legacy(st),  # the summary as format 1 had it (now with ddof 1)
        "curves": cur,
        "jobs": recs,
    }
    write_json(out / "results.json", results, indent=None)  # compact: every episode is in it
    md = [*header(results), "## Normalisation", "", *normalisation(st), "", table(cfg, st),
          "## Findings", ""]  # fmt: skip
    md += [f"- {s}" for s in results["findings"]]
    atomic_write(out / "table.md", "\n".join(md) + "\n")
    plots(cfg, st, cur, out)
    return results
