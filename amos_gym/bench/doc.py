"""``docs/benchmark.md`` from a results folder: ``python -m amos_gym.bench.doc RESULTS_DIR --out
docs/benchmark.md``.

Every number of the page comes from the folder's ``results.json`` (written by
:func:`.report.write`): the run (command, code version, machine, wall time), the protocol
rendered from the resolved config, the tables and findings of :mod:`.report`, the figures of
the folder, and the observations each contender reads (built from the envs and the paper's
policy classes). The prose between them states the design and no number.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from amos_gym.bench import report, stats

INTRO = """\
How good is the paper's controller, and can learning beat it? Every contender runs on the same
tasks, is evaluated by the same code (`amos_gym.rollout.evaluate` / `evaluate_policy`) on the
same held-out seeds and arenas, deterministically (SB3 agents with their mean action), and every
learner of a task gets the same budget of environment steps, for evolution and RL alike."""

DESIGN = """\
- The config is validated before anything runs (`amos_gym.bench.config.BenchConfig`, whose
  `model_json_schema()` is its schema): a misspelt key or env argument is an error that names
  its dotted path and the valid keys. A stopped run continues with `amos bench --resume DIR`,
  the command that Ctrl-C prints; `--time-limit MINUTES` starts no job that its estimate (the
  wall time of the run's finished jobs of its task and contender, else its kind's rate) says
  would end after the limit, so a session ends between jobs. Each start of the run is
  recorded with its code version and machine, and each job with its start and times.
- Evolution (`cmaes`, `ens3`) runs through `evolve.api.evolve` (what `amos evolve` runs) and
  maximises the task return over its training episodes, as RL does; a run ends with the
  generation whose env steps reach its budget (the whole budget is used), each generation
  ending with its best candidate on a check seed of its own. CMA-ES starts from the paper's
  values; ENS3 grows and prunes the network's structure, on obstacles from NP3/NP4 emptied to
  their resting outputs (`search.empty_outputs: rest`), a network that walks.
- Every training run keeps its controller at the config's snapshots (RL: the model after the
  first update that reached the snapshot's env steps; evolution: the best after the first
  generation that reached them), and each snapshot is evaluated on the same held-out episodes
  as the final controller.
- No contender had a hyperparameter search: the RL files are the zoo's MuJoCo-style settings,
  untuned for these robots, and evolution runs with its defaults (popsize 8, CMA-ES's sigma0
  0.15).
- The learners (`ppo`, `sac`, `residual`) are SB3 `MlpPolicy` agents with hyperparameters in the
  RL Zoo's format (`configs/rl/`; `rl_zoo3` reads the same files), trained on the batched vector
  env (`amos_gym.envs.sb3.make_sb3_vec_env`, SB3's `VecMonitor` for the learning curves,
  `VecNormalize` where the file asks). The residual learner acts on top of the paper's
  controller: the action is the controller's output plus a learned, bounded correction
  (`amos_gym.bench.residual`). An override of `n_envs` rescales the file
  (`zoo.scale_to_envs`); the budget stays in env steps (transitions).
- Training never sees the evaluation seeds, arenas or terrains: training seed k's runs draw
  their env seeds from a range of their own, [1e6 (k + 1), 1e6 (k + 2)), disjoint from every
  other seed's and from the held-out seeds below it (`tests/bench/test_protocol.py`); the
  obstacle arenas of the evaluation are held out, and rough terrain is evaluated on the
  terrains of the eval split, which no training seed can draw.
- Held-out episodes differ in more than their start noise: walking episodes start at a heading
  and a position drawn from the episode seed, and every controller's CPG starts at a phase
  drawn from it (`policy.reset(seed=...)`); obstacle episodes each have their own arena.
- Robustness: every contender is evaluated again under each condition, one env argument
  changed at a time from the task's nominal value (what it was trained on), and under
  `randomized`, where each episode draws its friction, masses and servo strength from ranges
  that no contender trained on (`amos_gym.envs.randomize`).
- Rough terrain: random blocks at the height where the terrain sweep (`docs/terrain.md`) found
  the paper's controller challenged but not hopeless (its reasons, with the sweep's numbers, in
  the comment of `configs/bench.yaml`).
- Metrics (`amos_gym.rollout.metrics`): task return (the env's reward summed over the
  episode), mean forward speed, cost of transport (positive work over m g distance), falls (the
  UD reading past its threshold), collision events (contacts with an obstacle that start), stuck
  time (seconds inside a sliding window in which the trunk stays within a small radius), ground
  covered, progress (rough terrain: the trunk's final x over the task's episode length, so an
  episode that ends early, off the lane, keeps only the x it reached, while its speed is the
  mean over the steps it ran), and the environment steps and wall time of training.
- Statistics (`amos_gym.bench.stats`, after Agarwal et al. 2021, with `rliable`): scores
  normalised per task so that standing still (`stand`) scores 0 and the paper's controller at
  nominal 1; the interquartile mean over training seeds and tasks with 95 % stratified-bootstrap
  confidence intervals, performance profiles and the probability of improvement over the paper;
  at each snapshot, the IQM against the paper's 1 and, at equal env steps, the probability of
  improvement of each evolution contender over each RL one (raw returns, both sides' seeds
  resampled). A task is scored only where the paper's controller is resolvably above standing
  (the rule under Normalisation); the aggregates leave the other tasks out and say so. A
  finding is stated only where its interval shows it."""


def _kv(d: Mapping[str, Any] | None) -> str:
    return ", ".join(f"{k}={v}" for k, v in (d or {}).items()) or "defaults"


def _table(head: Sequence[str], rows: Sequence[Sequence[Any]]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return out + ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]


def update_ratio(section: Mapping[str, Any]) -> str:
    """Gradient steps per env step (transition) of an SB3 off-policy section: ``gradient_steps``
    per ``train_freq`` steps of each of the ``n_envs`` envs."""
    freq = section.get("train_freq", 1)
    if isinstance(freq, list | tuple):
        if len(freq) > 1 and str(freq[1]) != "step":
            return f"train_freq {freq}"
        freq = freq[0]
    n_envs = int(section.get("n_envs", 1))
    grad = section.get("gradient_steps", 1)
    if int(grad) == -1:
        return "1 (gradient_steps -1: as many as env steps collected)"
    return f"{int(grad) / (int(freq) * n_envs):g} ({grad} per {freq} steps x {n_envs} envs)"


def starts_table(
    starts: Sequence[Mapping[str, Any]], jobs: Sequence[Mapping[str, Any]]
) -> list[str]:
    """Every start of the run (``starts.json``) with its code, machine and the jobs that
    finished under it (each job's ``run.start``; jobs from before that record are counted
    apart)."""
    under = [(j.get("run") or {}).get("start") for j in jobs]
    rows = []
    for k, s in enumerate(starts):
        m = s.get("machine")
        rows.append([k, s["time"], s["code_version"],
                     f"{m['cpu']}, {m['cores']} cores" if m else "not recorded",
                     under.count(k) if m else "not recorded"])  # fmt: skip
    lines = _table(["start", "time (UTC)", "code", "machine", "jobs finished"], rows)
    early = under.count(None)
    if early:
        lines += ["", f"{early} of the finished jobs ran before jobs recorded their start, "
                  "times and machine (`run` in their eval record): the starts without a "
                  "machine above."]  # fmt: skip
    return lines


def run_section(res: Mapping[str, Any], results_dir: str, command: str) -> list[str]:
    mc, st = res["machine"], res["statistics"]
    pkgs = ("numpy", "mujoco", "gymnasium", "torch", "stable-baselines3", "rliable")
    libs = ", ".join(f"{k} {mc[k]}" for k in pkgs if k in mc)
    starts = res.get("starts") or []
    wall = res.get("wall_time") or {}
    lines = [
        f"Generated by `{command}` from the results folder `{results_dir}`; do not edit by hand.",
        "",
        f"- **Run**: `{res['command']}`" + (f", started {starts[0]['time']}" if starts else "")
        + (f", resumed {len(starts) - 1} times" if len(starts) > 1 else "") + ".",
        f"- **Code**: {res['code_version']} (the commit the run started from; every start's "
        "below).",
        f"- **Machine** (of the report): {mc['cpu']}, {mc['cores']} cores, Python "
        f"{mc['python']}; {libs}.",
        f"- **Wall time**: {wall.get('training', 0):,.0f} s of training and "
        f"{wall.get('evaluation', 0):,.0f} s of evaluation, summed over the jobs.",
        f"- **Complete**: {'yes' if res['complete'] else 'no'}"
        + ("" if res["complete"] else f" ({len(res['missing_jobs'])} jobs missing: "
           + ", ".join(res["missing_jobs"]) + ")") + ".",
        f"- **Statistics**: 95 % CIs from {st['reps']} bootstrap resamples (seed {st['seed']}).",
    ]  # fmt: skip
    if starts:
        lines += ["", *starts_table(starts, res.get("jobs") or [])]
    profile = (res.get("config") or {}).get("profile")
    if profile == "quick":
        lines += ["", "**This is the quick profile**: a smoke run of the pipeline with budgets of "
                  "a few thousand env steps, not a result; its numbers say nothing about which "
                  "contender is better."]  # fmt: skip
    elif not res["complete"]:
        lines += ["", f"**The run is not complete**: {len(res['missing_jobs'])} of "
                  f"{len(res['missing_jobs']) + len(res.get('jobs') or [])} jobs are still to run "
                  "(`amos bench --resume`); the tables hold the finished jobs only, and a "
                  "contender missing a task or seeds is reported over what it has."]  # fmt: skip
    return lines


def protocol(res: Mapping[str, Any]) -> list[str]:
    """The protocol rendered from the resolved config."""
    cfg = res["config"]
    lines = ["## Protocol", "", DESIGN, "", "### Tasks", ""]
    lines += _table(["task", "env", "env arguments", "held-out only", "training episode (s)",
                     "evaluation episode (s)", "the paper's controller"],
                    [[t, f"`{v['env_id']}`", _kv(v.get("env_kwargs")),
                      _kv(v.get("eval_kwargs")) if v.get("eval_kwargs") else "-",
                      f"{v['seconds']:g}", f"{v.get('eval_seconds', v['seconds']):g}",
                      v["controller"]]
                     for t, v in cfg["tasks"].items()])  # fmt: skip
    lines += ["", "### Contenders and budgets (env steps per training run)", ""]
    rows = []
    for name, c in cfg["contenders"].items():
        fam = stats.family(cfg, name)
        budgets = ", ".join(f"{t}: {b:,}" for t, b in (c.get("budgets") or {}).items())
        keys = {"baseline": (), "paper": ("preset", "reflexes"), "evolution": ("popsize",
                "sigma0") if c["kind"] == "cmaes" else ("popsize",),
                "rl": ("hyperparams", "override")}.get(fam, ())  # fmt: skip
        extra = {k: v for k, v in c.items() if k in keys and v}
        rows.append([f"`{name}`", c["kind"], fam, ", ".join(c["tasks"]),
                     budgets if stats.trains(cfg, name) else "untrained", _kv(extra)])  # fmt: skip
    lines += _table(["contender", "kind", "family", "tasks", "budget", "settings"], rows)
    ratios = []
    for name, c in cfg["contenders"].items():
        if c["kind"] != "sac":
            continue
        for task, section in (res.get("training_configs") or {}).get(name, {}).items():
            if "error" not in section:
                ratios.append(f"- `{name}` on {task}: {update_ratio(section)} gradient steps "
                              "per env step.")  # fmt: skip
    if ratios:
        lines += ["", "SAC's update ratio (from the RL Zoo section it trained with):", "", *ratios]
    ev = cfg["evaluation"]
    lines += ["", "### Seeds and evaluation", "",
              f"- **Training seeds**: {', '.join(str(s) for s in cfg['train_seeds'])} for every "
              "trained contender; the untrained ones (`paper`, its variants, `stand`) are one job "
              "per task.",
              f"- **Evaluation**: {_kv(ev)}: each job's held-out episodes; a job's value is the "
              "mean over them.",
              f"- **Snapshots**: the trained contenders are evaluated at nominal after "
              f"{', '.join(f'{b:,}' for b in cfg.get('snapshots') or [])} env steps of training "
              "(where the budget reaches them) and at the end.",
              f"- **Conditions**: {', '.join(cfg.get('conditions') or {}) or 'nominal only'} "
              "(besides nominal): " + "; ".join(f"{k}: {_kv(v) if isinstance(v, dict) else v}"
                                               for k, v in (cfg.get("conditions") or {}).items())
              + "."]  # fmt: skip
    dr = cfg.get("randomized")
    if dr:
        ranges = _kv(dr) if isinstance(dr, dict) else dr
        lines.append(
            f"- **Randomized condition** (`randomized`): per episode, {ranges} (masses "
            "and servo strength as factors on the nominal values, friction absolute)."
        )
    norm = res["statistics"]["normalisation"]
    lines += ["", "### Normalisation", "",
              f"A job's score on a task is (R - R_{norm['lower']}) / (R_{norm['upper']} - "
              f"R_{norm['lower']}): R its mean held-out return, R_{norm['lower']} and "
              f"R_{norm['upper']} the mean returns of `{norm['lower']}` and `{norm['upper']}` at "
              "nominal, the same for every condition and snapshot:", ""]  # fmt: skip
    return lines + report.normalisation(res["statistics"])


def reads(cfg: Mapping[str, Any], task: str, groups: Sequence[str],
          contender: str = stats.UPPER) -> str:  # fmt: skip
    """What a hand-set contender (``kind: paper``; by default ``paper``) reads of the
    observation on ``task``: :class:`~amos_gym.control.policies.SensorDrivenPolicy`
    (``controller: sensor``) the ``ir`` and ``ud`` groups,
    :class:`~amos_gym.control.policies.LocomotionPolicy` (a Table 1 pattern) nothing; with
    reflexes (the task's, else the contender's) both add ``foot_contacts`` (and the backbone the
    front IR of ``ir``)."""
    t = cfg["tasks"][task]
    own = cfg["contenders"].get(contender, {})
    reflexes = t.get("reflexes", own.get("reflexes", False))
    read = ["ir", "ud"] if t["controller"] == "sensor" else []
    if reflexes:
        read.append("foot_contacts")
        if str(reflexes) in ("backbone", "all") and "ir" not in read:
            read.append("ir (front IR only)")
    cls = "SensorDrivenPolicy" if t["controller"] == "sensor" else "LocomotionPolicy"
    what = ", ".join(f"`{g}`" for g in read) or "nothing (its inputs are fixed)"
    return f"`{cls}` reads {what}"


def hand_set(cfg: Mapping[str, Any], task: str, groups: Sequence[str]) -> str:
    """:func:`reads` of every hand-set contender (``kind: paper``) that runs ``task``."""
    names = [c for c, v in cfg["contenders"].items()
             if v.get("kind") == "paper" and task in v.get("tasks", ())]  # fmt: skip
    return "; ".join(f"`{c}`: {reads(cfg, task, groups, c)}" for c in names) or "-"


def observations(cfg: Mapping[str, Any]) -> list[str]:
    """Per task, the observation groups the learners get (the env's ``observation_structure``)
    and what the hand-set controller reads."""
    import gymnasium as gym

    import amos_gym  # noqa: F401  (registers the envs)

    lines = ["## Observations side by side", "",
             "The learners (`ppo`, `sac`, the residual's correction) get the whole observation; "
             "the hand-set controller reads only the groups below. Evolution keeps the "
             "controller's inputs: it reads what the paper's controller on that task reads "
             "(ENS3 runs the sensor-driven network).", ""]  # fmt: skip
    rows = []
    for task, t in cfg["tasks"].items():
        try:
            env = gym.make(t["env_id"], **dict(t.get("env_kwargs") or {}))
            struct = env.unwrapped.observation_structure
            env.close()
            groups = ", ".join(f"`{k}` ({v.stop - v.start})" for k, v in struct.items())
        except Exception as e:  # the page still renders; it says why
            struct, groups = {}, f"(could not build the env: {type(e).__name__})"
        rows.append([task, groups, hand_set(cfg, task, list(struct))])
    return lines + _table(["task", "learners: observation groups (size)",
                           "the hand-set controllers (kind paper)"], rows)  # fmt: skip


def render(results_dir: str | Path, out: str | Path, command: str | None = None) -> str:
    """The page for the results folder ``results_dir``, links relative to ``out``."""
    res = report.load(results_dir)
    if res.get("format_version", 1) < report.FORMAT_VERSION:
        raise ValueError(f"{results_dir}: results.json has format_version "
                         f"{res.get('format_version', 1)}; re-run `amos bench --resume "
                         f"{results_dir} --report-only` with this code")  # fmt: skip
    cfg, st = res["config"], res["statistics"]
    rel = Path(os.path.relpath(Path(results_dir), Path(out).parent)).as_posix()
    command = command or f"python -m amos_gym.bench.doc {results_dir} --out {out}"
    title = (
        "# Benchmark: the paper's hand-set controller against evolution and reinforcement learning"
    )
    lines = [title, "", *run_section(res, str(results_dir), command), "", INTRO, ""]
    lines += protocol(res)
    lines += ["", "## Results", "", report.table(cfg, st).rstrip(), "", "## Findings", ""]
    lines += [f"- {s}" for s in res.get("findings") or report.findings(st)]
    from amos_gym.bench.stochastic import compare

    sampled = compare(results_dir)
    if len(sampled) > 2:
        lines += ["", "## Side check: SB3 agents with sampled actions", "",
                  "The protocol evaluates every contender deterministically (SB3: the mean "
                  "action). The suite also evaluated each final SB3 agent (the residual ones "
                  "aside) at nominal with its action noise, torch seeded, on the same held-out "
                  "episodes (`python -m amos_gym.bench.stochastic` prints this table); return, "
                  "mean ± std (ddof 1) over training seeds:", "", *sampled]  # fmt: skip
    lines += ["", "## Figures", ""]
    for name in report.FIGURES:
        if (Path(results_dir) / f"{name}.png").is_file():
            lines.append(f"![{name.replace('_', ' ')}]({rel}/{name}.png)")
    lines += ["", *observations(cfg)]
    return "\n".join(lines).rstrip() + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m amos_gym.bench.doc", description=__doc__)
    p.add_argument("results", help="a results folder (with results.json)")
    p.add_argument("--out", default="docs/benchmark.md", help="the page to write")
    a = p.parse_args(argv)
    command = "python -m amos_gym.bench.doc " + " ".join([a.results, "--out", a.out])
    try:
        text = render(a.results, a.out, command)
    except (FileNotFoundError, ValueError) as e:
        print(f"amos_gym.bench.doc: error: {e}", file=sys.stderr)
        return 2
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    Path(a.out).write_text(text)
    print(f"{a.out}: from {a.results}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
