"""The shipped evolution experiments, measured against the paper's hand-set controller.

``python -m evolve.report [--runs docs/evolution] [--out docs/evolution.md]`` reads the
``best.json`` of the runs made with the shipped configs (``amos evolve configs/<name>.yaml --out
docs/evolution/<name>``: the committed run folders, without their checkpoints) and evaluates
them, beside the paper's parameters, with :func:`amos_gym.rollout.evaluate` on held-out seeds
and arenas that no run trained on:

1. **speed** (``configs/speed_wd06.yaml``, ``speed_wd08.yaml``): forward speed, cost of
   transport, support and falls over ``SPEED_SEEDS``, and the oscillator frequency of the
   evolved CPG (o_NP2 = 0 and 1) against the paper's (Fig. 7f: 0.785 Hz, 2.2 Hz at o_NP2 = 1);
2. **obstacles** (``configs/obstacles_cmaes.yaml``, ``obstacles_ens3.yaml``): stuck arenas,
   stuck time, ground covered and collision events over the held-out arenas
   ``ARENAS`` (60 s each), with and without IR noise, for the paper's controller, the
   ``np4.bias = -1`` preset, the memoryless ablation and the two evolved controllers;
3. **both robots** (``configs/both_robots.yaml``): one parameter set evolved on WD06 and WD08
   together against the sets evolved for each robot alone, on both robots.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from amos_gym.experiments.presets import np4_unlocked
from amos_gym.neural import LocomotionController, ParameterSet
from amos_gym.neural.ablation import threshold_ablation
from amos_gym.neural.analysis import frequency_hz
from amos_gym.neural.best import load_best
from amos_gym.records import atomic_write, code_version
from amos_gym.rollout import Task, evaluate

SPEED_SEEDS = tuple(range(2000, 2010))
ARENAS = tuple(range(100, 120))
NOISE = (0.0, 0.05)


def cpg_frequency(params: ParameterSet, modulation: float, steps: int = 600) -> float:
    """Frequency (Hz) of H1 of the locomotion network with ``params`` at o_NP2 = modulation."""
    c = LocomotionController(6, params=params, pattern="forward")
    c.set_modulation(modulation)
    h1 = []
    for _ in range(steps):
        c.step()
        h1.append(c.signal("H1")[0])
    return frequency_hz(np.array(h1[steps // 3 :]))


def speed_section(runs: Path) -> list[str]:
    lines = [
        "## 1. Speed: CPG and motor layer evolved for forward walking",
        "",
        f"Held-out seeds {SPEED_SEEDS[0]}..{SPEED_SEEDS[-1]}, 10 s each, Table 1 `forward`, no "
        "noise. Speed = mean forward velocity; CoT = positive mechanical work / (m g path "
        "length) (`rollout.metrics.cost_of_transport`); support = share of steps with at least "
        "half the feet down; fell = episodes with UD > 0.75. Frequency: H1 of the evolved "
        "CPG at o_NP2 = 0 and 1.",
        "",
        "| robot | controller | speed (cm/s) | CoT | support | fell | CPG (Hz) "
        "| CPG at o_NP2 = 1 (Hz) | training fitness (cm/s) | held-out in the run (cm/s) |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for robot in ("wd06", "wd08"):
        path = runs / f"speed_{robot}" / "best.json"
        if not path.is_file():
            lines.append(f"| {robot} | (no run: `amos evolve configs/speed_{robot}.yaml`) |")
            continue
        best = load_best(path)
        task = Task(f"Amos{robot.upper()}-v0", 10.0, "forward")
        for name, ps in (("paper", ParameterSet()), ("CMA-ES", best.params)):
            ev = evaluate(task, [ps], SPEED_SEEDS)
            m = {k: v[0] for k, v in ev.metrics.items()}
            fit = held = ""
            if name != "paper":
                fit = f"{100 * best.meta['fitness']:.2f}"
                held = f"{100 * best.meta['heldout_fitness']:.2f}"
            lines.append(
                f"| {robot} | {name} | {100 * m['forward_velocity'].mean():.2f} +- "
                f"{100 * m['forward_velocity'].std():.2f} | {m['cost_of_transport'].mean():.2f} | "
                f"{m['support_fraction'].mean():.0%} | {int(m['fell'].sum())}/{len(SPEED_SEEDS)} | "
                f"{cpg_frequency(ps, 0.0):.3f} | {cpg_frequency(ps, 1.0):.3f} | {fit} | {held} |"
            )
    return lines


def both_section(runs: Path) -> list[str]:
    lines = [
        "## 3. One parameter set for both robots",
        "",
        "Forward speed (cm/s, mean +- std over the held-out seeds of section 1) of each "
        "parameter set on each robot: the paper's, those evolved for one robot alone "
        "(section 1), and one evolved on both robots together (`configs/both_robots.yaml`, "
        "fitness: the mean of the two robots' speeds).",
        "",
        "| parameters | AMOS-WD06 | AMOS-WD08 | fell (WD06, WD08) |",
        "|---|---:|---:|---:|",
    ]
    sets: list[tuple[str, ParameterSet]] = [("paper", ParameterSet())]
    for name, run in (("evolved on WD06", "speed_wd06"), ("evolved on WD08", "speed_wd08"),
                      ("evolved on both", "both_robots")):  # fmt: skip
        path = runs / run / "best.json"
        if path.is_file():
            sets.append((name, load_best(path).params))
        else:
            lines.append(f"| {name} | (no run: `amos evolve configs/{run}.yaml`) | | |")
    for name, ps in sets:
        cells, falls = [], []
        for robot in ("WD06", "WD08"):
            ev = evaluate(Task(f"Amos{robot}-v0", 10.0, "forward"), [ps], SPEED_SEEDS)
            v = 100 * ev.metrics["forward_velocity"][0]
            cells.append(f"{v.mean():.2f} +- {v.std():.2f}")
            falls.append(str(int(ev.metrics["fell"][0].sum())))
        lines.append(f"| {name} | {cells[0]} | {cells[1]} | {', '.join(falls)} |")
    return lines


def obstacle_variants(runs: Path) -> list[tuple[str, object]]:
    out: list[tuple[str, object]] = [
        ("paper", ParameterSet()),
        ("np4.bias = -1 (preset, deviation)", np4_unlocked()),
        ("memoryless ablation", threshold_ablation()),
    ]
    for name, run in (("CMA-ES on NP3, NP4", "obstacles_cmaes"), ("ENS3 from empty NP3, NP4",
                                                                   "obstacles_ens3")):  # fmt: skip
        path = runs / run / "best.json"
        if path.is_file():
            out.append((name, load_best(path)))
    return out


def obstacles_section(runs: Path) -> list[str]:
    lines = [
        "## 2. Obstacle avoidance under noise: NP3 and NP4 evolved",
        "",
        f"Held-out arenas {ARENAS[0]}..{ARENAS[-1]} (`arena_seed`, reset seed = arena seed), "
        "60 s each, AMOS-WD06, the sensor-driven controller. Training ran on other arenas "
        "(reset seeds 0..3, 30 s, IR noise 0.05). Stuck: `envs.stuck` (a 20 s window whose "
        "positions all lie within 10 cm of their mean); an arena counts as stuck when its "
        "stuck time is > 0. Ground covered: distinct 10 cm cells visited x cell area.",
        "",
        "| controller | IR noise | stuck arenas | stuck time (s, mean) | ground covered (m^2) | "
        "collision events (mean) | path length (m) |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]
    options = [{"arena_seed": a} for a in ARENAS]
    for name, cand in obstacle_variants(runs):
        for noise in NOISE:
            task = Task("AmosWD06Obstacles-v0", 60.0, env_kwargs={"sensor_noise": noise})
            ev = evaluate(task, [cand], ARENAS, options=options)
            m = {k: v[0] for k, v in ev.metrics.items()}
            lines.append(
                f"| {name} | {noise:g} | {int((m['stuck_time'] > 0).sum())}/{len(ARENAS)} | "
                f"{m['stuck_time'].mean():.1f} | {m['ground_covered'].mean():.2f} +- "
                f"{m['ground_covered'].std():.2f} | {m['collision_events'].mean():.1f} | "
                f"{m['path_length'].mean():.2f} |"
            )
    ens3 = runs / "obstacles_ens3" / "best.json"
    if ens3.is_file():
        m = load_best(ens3).meta
        lines += [
            "",
            "The ENS3 controller is the network its own selection ranks first (fitness minus "
            f"the size cost): training fitness {m['fitness']:.4f} minus {m['size_cost']:.4f} "
            f"for {m['hidden_neurons']} hidden neurons and {m['evolvable_synapses']} evolvable "
            f"synapses = {m['selection_score']:.4f} (`best.json` meta).",
        ]
    return lines


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="Measure the shipped evolution experiments.")
    ap.add_argument("--runs", default="docs/evolution", help="folder holding the run folders")
    ap.add_argument("--out", default=None, help="write the markdown here (default: print)")
    args = ap.parse_args(argv)
    runs = Path(args.runs)
    text = [
        "# Evolved controllers against the paper's hand-set parameters",
        "",
        f"Generated by `python -m evolve.report --runs {runs} --out docs/evolution.md` (code "
        f"version `{code_version()}`) from the runs of `amos evolve configs/speed_wd06.yaml "
        f"--out {runs}/speed_wd06`, `configs/speed_wd08.yaml`, `configs/obstacles_cmaes.yaml`, "
        "`configs/obstacles_ens3.yaml` and `configs/both_robots.yaml` (each `--out "
        f"{runs}/<name>`; the run folders are committed without their checkpoints). No number "
        "below is typed by hand.",
        "",
        *speed_section(runs),
        "",
        *obstacles_section(runs),
        "",
        *both_section(runs),
        "",
    ]
    out = "\n".join(text)
    if args.out:
        atomic_write(args.out, out)
    else:
        print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
