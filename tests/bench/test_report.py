"""report.write on a synthetic results folder: 5 seeds x 2 tasks x (stand, paper, cmaes, ppo),
with snapshots, learning curves and two conditions."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("rliable", reason="the benchmark statistics need amos-gym[rl]")

METRICS = ("episode_return", "forward_velocity", "distance", "cost_of_transport", "fell",
           "collision_events", "stuck_time", "ground_covered", "duration")  # fmt: skip
TASKS = {"wd06_walk": ("AmosWD06-v0", 290.0), "wd08_walk": ("AmosWD08-v0", 320.0)}
STAND = 180.0
#: mean return per contender on top of the task's paper return (trained: + seed noise)
LEVEL = {"cmaes": 50.0, "ppo": -60.0}
BUDGET = 300_000
SNAPSHOTS = [100_000, 300_000]


def synthetic_config() -> dict[str, Any]:
    tasks = {t: {"env_id": env, "seconds": 10.0, "eval_seconds": 10.0, "controller": "forward",
                 "env_kwargs": {}, "paper": {"speed": 0.065}}
             for t, (env, _) in TASKS.items()}  # fmt: skip
    every = list(TASKS)
    return {
        "name": "synthetic", "profile": "quick", "tasks": tasks,
        "contenders": {
            "stand": {"kind": "stand", "tasks": every, "budgets": {}},
            "paper": {"kind": "paper", "preset": "paper", "tasks": every, "budgets": {}},
            "cmaes": {"kind": "cmaes", "tasks": every, "budgets": dict.fromkeys(every, BUDGET),
                      "popsize": 8, "sigma0": 0.15},
            "ppo": {"kind": "ppo", "tasks": every, "budgets": dict.fromkeys(every, BUDGET),
                    "hyperparams": "configs/rl/ppo.yml", "override": {}},
        },
        "train_seeds": [0, 1, 2, 3, 4], "snapshots": SNAPSHOTS,
        "evaluation": {"episodes": 4, "seed": 10000, "arena_seed": 20000},
        "conditions": {"randomized": {"randomize": True}},
    }  # fmt: skip


def _metrics(rng: np.random.Generator, ret: float, n: int = 4) -> dict[str, list[float]]:
    m = {k: rng.uniform(0, 1, n).round(4).tolist() for k in METRICS}
    m["episode_return"] = (ret + rng.normal(0, 2.0, n)).tolist()
    m["fell"] = [0.0] * n
    m["forward_velocity"] = (0.05 + 0.0001 * (ret - 250) + rng.normal(0, 0.002, n)).tolist()
    return m


def write_synthetic(out: Path) -> dict[str, Any]:
    """A results folder as the suite writes it; its config."""
    import yaml

    cfg = synthetic_config()
    rng = np.random.default_rng(0)
    (out / "eval").mkdir(parents=True)
    (out / "config.yaml").write_text(yaml.safe_dump(cfg))
    (out / "starts.json").write_text(json.dumps([{"time": "2026-01-01T00:00:00+00:00",
        "command": "amos bench synthetic.yaml --out X", "code_version": "abc1234"}]))  # fmt: skip
    for task, (_, paper) in TASKS.items():
        for cname, c in cfg["contenders"].items():
            seeds = cfg["train_seeds"] if c["kind"] in ("cmaes", "ppo") else [None]
            for seed in seeds:
                if seed is None:
                    base = STAND if c["kind"] == "stand" else paper
                    rec = {"task": task, "contender": cname, "seed": None, "kind": c["kind"],
                           "training": {"env_steps": 0, "wall_time": 0.0, "budget": 0},
                           "snapshots": []}  # fmt: skip
                else:
                    base = paper + LEVEL[cname] + rng.normal(0, 5.0)
                    steps = BUDGET + (352 if cname == "ppo" else -2250)
                    rec = {"task": task, "contender": cname, "seed": seed, "kind": c["kind"],
                           "training": {"env_steps": steps, "wall_time": 100.0 + seed,
                                        "budget": BUDGET},
                           "snapshots": [{"budget": b, "env_steps": b + 100,
                                          "wall_time": 30.0 * b / 100_000,
                                          "metrics": _metrics(rng, STAND + (base - STAND) * b
                                                              / BUDGET)}
                                         for b in SNAPSHOTS]}  # fmt: skip
                    _train_dir(out, task, cname, seed, c["kind"], base, rng)
                rec["conditions"] = {
                    cond: {"env_kwargs": {}, "seeds": [10000, 10001, 10002, 10003],
                           "options": None, "env_steps": 2000, "wall_time": 1.0,
                           "metrics": _metrics(rng, base - (0 if cond == "nominal" else 10))}
                    for cond in ("nominal", "randomized")
                }  # fmt: skip
                rec["eval_wall_time"] = 2.0
                tag = "paper" if seed is None else f"seed{seed}"
                f = out / "eval" / task / cname / f"{tag}.json"
                f.parent.mkdir(parents=True, exist_ok=True)
                f.write_text(json.dumps(rec))
    return cfg


def _train_dir(out: Path, task: str, cname: str, seed: int, kind: str, final: float,
               rng: np.random.Generator) -> None:  # fmt: skip
    d = out / "train" / task / cname / f"seed{seed}"
    if kind == "cmaes":
        d.mkdir(parents=True)
        cols = ["generation", "evaluations", "env_steps", "best", "mean", "heldout_best",
                "spread", "wall_time"]  # fmt: skip
        with open(d / "progress.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for g in range(10):
                best = STAND + (final - STAND) * (g + 1) / 10
                w.writerow([g, 17 * (g + 1), 29_750 * (g + 1), best, best - 10, best - 5, 0.1,
                            3.0 * g])  # fmt: skip
    else:
        seg = d / "monitor" / "seg0"
        seg.mkdir(parents=True)
        with open(seg / "0.monitor.csv", "w") as f:
            f.write('#{"t_start": 0.0, "env_id": "x"}\nr,l,t\n')
            for i in range(300):
                r = STAND + (final - STAND) * i / 300 + rng.normal(0, 5)
                f.write(f"{r},1000,{i * 0.5}\n")


@pytest.fixture()
def folder(tmp_path: Path) -> tuple[dict[str, Any], Path]:
    out = tmp_path / "out"
    return write_synthetic(out), out


def test_report_writes_tables_statistics_and_figures(folder) -> None:
    from amos_gym.bench import report

    cfg, out = folder
    res = report.write(cfg, out, "cmd", reps=200)
    assert res["complete"] and res["format_version"] == report.FORMAT_VERSION
    for name in report.FIGURES:
        assert (out / f"{name}.png").stat().st_size > 1000, name
    st = json.loads((out / "results.json").read_text())["statistics"]
    assert set(st["iqm"]) == {"nominal", "randomized"}
    assert st["iqm"]["nominal"]["paper"]["iqm"] == pytest.approx(1.0)
    assert st["iqm"]["nominal"]["stand"]["iqm"] == pytest.approx(0.0)
    for c in ("cmaes", "ppo"):
        e = st["iqm"]["nominal"][c]
        assert e["runs"] == 5 and e["ci"][0] <= e["iqm"] <= e["ci"][1]
        assert set(st["snapshots"][c]) == {str(b) for b in SNAPSHOTS}
        assert [r["budget"] for r in st["per_task_snapshots"]["wd06_walk"][c]] == SNAPSHOTS
    assert st["improvement"]["nominal"]["cmaes"]["p"] == 1.0
    assert len(st["profiles"]["contenders"]["ppo"]["profile"]) == len(st["profiles"]["tau"])
    text = (out / "table.md").read_text()
    for s in ("| paper |", "untrained contenders (`stand`, `paper`)", "return (± over seeds)",
              "return (± over episodes)",
              "score IQM [95 % CI]", "297,750 / 300,000", "### Robustness", "ddof 1",
              "### Score IQM [95 % CI] over tasks at each snapshot",
              "### Probability of improvement over the paper"):  # fmt: skip
        assert s in text, s
    assert "cmaes's IQM" in text and "is above the paper's 1 at nominal" in text
    assert "ppo's IQM" in text and "is below the paper's 1 at nominal" in text
    # the learning-curve study: each snapshot against the paper, and evolution against RL
    pairs = {(e["budget"], e["x"], e["y"]): e for e in st["snapshot_pairs"]}
    assert set(pairs) == {(b, "cmaes", "ppo") for b in SNAPSHOTS}
    for e in pairs.values():  # cmaes's returns are above ppo's on every task and seed
        assert e["p"] == 1.0 and e["runs"] == [5, 5] and e["task_names"] == list(TASKS)
    assert "### Evolution against RL at equal env steps" in text
    assert "| 100,000 | cmaes | ppo | 1.00 [1.00, 1.00] | 5, 5 | wd06_walk, wd08_walk |" in text
    assert ("At 100,000 env steps, P(cmaes > ppo) = 1.00 [1.00, 1.00] at nominal on wd06_walk, "
            "wd08_walk: cmaes improves on ppo (95 % CI above 0.5).") in res["findings"]  # fmt: skip
    # a third of the way to its final return at 100k (below the paper), above it at 300k
    at = {b: [f for f in res["findings"] if f.startswith(f"At {b:,} env steps, cmaes's IQM")]
          for b in SNAPSHOTS}  # fmt: skip
    assert len(at[100_000]) == 1 and at[100_000][0].endswith("is below the paper's 1 (95 % CI "
                                                             "excludes it).")  # fmt: skip
    assert len(at[300_000]) == 1 and "is above the paper's 1" in at[300_000][0]


def test_report_survives_a_partial_run(folder) -> None:
    from amos_gym.bench import report

    cfg, out = folder
    for f in (out / "eval" / "wd08_walk" / "ppo").glob("*.json"):
        f.unlink()
    rec = json.loads((out / "eval" / "wd06_walk" / "cmaes" / "seed0.json").read_text())
    rec.pop("snapshots")
    (out / "eval" / "wd06_walk" / "cmaes" / "seed0.json").write_text(json.dumps(rec))
    res = report.write(cfg, out, reps=50)
    assert not res["complete"] and "wd08_walk/ppo/seed0" in res["missing_jobs"]
    ppo = res["statistics"]["iqm"]["nominal"]["ppo"]
    assert ppo["task_names"] == ["wd06_walk"] and not ppo["all_tasks"]
    assert "(the tasks it runs)" in " ".join(res["findings"])


def test_report_leaves_out_a_task_whose_normaliser_is_not_resolved(folder) -> None:
    """The paper barely above standing on wd08_walk (gap 5, SE 7.4): no score there, every
    aggregate over wd06_walk alone, and the table, the findings and the page say so."""
    from amos_gym.bench import doc, report, stats

    cfg, out = folder
    f = out / "eval" / "wd08_walk" / "paper" / "paper.json"
    rec = json.loads(f.read_text())
    rec["conditions"]["nominal"]["metrics"]["episode_return"] = [175.0, 195.0, 170.0, 200.0]
    f.write_text(json.dumps(rec))
    res = report.write(cfg, out, reps=100)
    st = res["statistics"]
    norm = st["normalisation"]["tasks"]
    se = np.std([175.0, 195.0, 170.0, 200.0], ddof=1) / 2  # stand's own SE is 0.5 here
    assert norm["wd08_walk"]["gap"] == pytest.approx(185.0 - norm["wd08_walk"]["stand"])
    assert norm["wd08_walk"]["se"] == pytest.approx(np.hypot(se, norm["wd08_walk"]["stand_se"]))
    assert not norm["wd08_walk"]["resolved"] and norm["wd06_walk"]["resolved"]
    assert st["normalisation"]["unresolved"] == ["wd08_walk"]
    for cond in ("nominal", "randomized"):
        for c, e in st["iqm"][cond].items():
            assert e["task_names"] == ["wd06_walk"] and e["all_tasks"], (cond, c)
        # the probability of improvement needs no normaliser: wd08_walk counts, on raw returns
        assert st["improvement"][cond]["cmaes"]["task_names"] == ["wd06_walk", "wd08_walk"]
    for v in st["snapshots"].values():
        assert all(e["task_names"] == ["wd06_walk"] for e in v.values())
    # the aggregate is the one of the resolved task alone
    alone = st["per_task"]["nominal"]["wd06_walk"]["cmaes"]
    assert st["iqm"]["nominal"]["cmaes"]["iqm"] == alone["iqm"]
    assert st["iqm"]["nominal"]["cmaes"]["ci"] == alone["ci"]
    assert not st["per_task"]["nominal"]["wd08_walk"] and set(st["per_task_snapshots"]) == {
        "wd06_walk"}  # fmt: skip
    assert "score" not in st["summary"]["wd08_walk"]["cmaes"]["conditions"]["nominal"]
    text = (out / "table.md").read_text()
    w08 = text[text.index("### wd08_walk") : text.index("### Score IQM")]
    assert w08.count(report.NOT_NORMALISED) == 4 and "(one run)" not in w08
    r0 = f"{norm['wd08_walk']['stand']:.2f}"
    assert f"| wd08_walk | {r0} | 185.00 |" in text and "| **no** |" in text
    assert f"not resolved on wd08_walk (R_stand {r0}, R_paper 185.00, gap " in text
    assert "is over the tasks whose normaliser is resolved, wd06_walk (" in text
    assert "it leaves out wd08_walk (no normalised score: see Normalisation)" in text
    assert "| wd06_walk, wd08_walk |" in text  # the improvement table's tasks column
    fs = res["findings"]
    assert any(s.startswith("No score on wd08_walk: its normaliser is not resolved") for s in fs)
    scored = [s for s in fs if ("IQM" in s or "scores" in s) and not s.startswith("No score on")]
    assert scored and not any("wd08_walk" in s for s in scored)
    page = doc.render(out, out.parent / "benchmark.md")
    n = page[page.index("### Normalisation") : page.index("## Results")]
    assert f"R_paper - R_stand > {stats.RESOLVE_SE:g} SE" in n and "not resolved on wd08_walk" in n
    assert "| gap R_paper - R_stand | SE of the gap | 2 SE | resolved |" in n


def _st(cis: dict[str, tuple[float, float, float]]) -> dict[str, Any]:
    iqm = {c: {"iqm": v, "ci": [lo, hi], "runs": 5, "task_names": ["t"], "all_tasks": True}
           for c, (v, lo, hi) in cis.items()}  # fmt: skip
    return {"iqm": {"nominal": iqm}, "improvement": {"nominal": {}}}


def test_findings_state_a_difference_only_where_the_ci_excludes_it() -> None:
    from amos_gym.bench import report

    out = report.findings(_st({"a": (0.42, 0.31, 0.55), "b": (1.1, 0.9, 1.3),
                               "c": (1.4, 1.2, 1.6), "d": (0.95, 0.5, 1.0)}))  # fmt: skip
    assert out[0] == ("a's IQM 0.42 [0.31, 0.55] is below the paper's 1 at nominal on t "
                      "(95 % CI excludes it).")  # fmt: skip
    assert "no difference from the paper's 1 shown" in out[1] and "above" not in out[1]
    assert "is above the paper's 1" in out[2]
    assert "no difference" in out[3]  # the CI reaches 1
    st = _st({"a": (0.42, 0.31, 0.55)})
    st["improvement"]["nominal"] = {"a": {"p": 0.6, "ci": [0.4, 0.8]}}
    assert report.findings(st)[-1].endswith("no difference shown (95 % CI contains 0.5).")
    st["improvement"]["nominal"] = {"a": {"p": 0.9, "ci": [0.7, 1.0]}}
    assert "a improves on the paper" in report.findings(st)[-1]
    # the probability's own runs count (the seeds with a record on all its tasks), not the IQM's
    st["improvement"]["nominal"]["a"].update(runs=3, task_names=["t", "u"])
    assert not any(s.startswith("P(a > paper)") for s in report.findings(st))
    st["improvement"]["nominal"]["a"]["runs"] = 5
    assert report.findings(st)[-1].startswith("P(a > paper) = 0.90 [0.70, 1.00] at nominal on t, u")


def test_findings_compare_no_contender_with_fewer_than_five_seeds() -> None:
    """A run not finished (2 of 5 seeds) gets its estimate and no comparison, even where its
    interval excludes the paper's score."""
    from amos_gym.bench import report

    st = _st({"a": (1.46, 1.33, 1.59)})
    st["iqm"]["nominal"]["a"]["runs"] = 2
    st["improvement"]["nominal"] = {"a": {"p": 1.0, "ci": [1.0, 1.0]}}
    (out,) = report.findings(st)
    assert out == ("a's IQM 1.46 [1.33, 1.59] at nominal on t rests on 2 training seeds, fewer "
                   "than 5: no comparison stated.")  # fmt: skip
    assert "above" in report.findings(st, min_seeds=2)[0]


def test_findings_on_evolution_against_rl_at_a_snapshot() -> None:
    """P(X > Y) at equal env steps states a winner only where its CI excludes 0.5, and no
    comparison where either side has fewer than five seeds."""
    from amos_gym.bench import report

    def pair(p: float, lo: float, hi: float, runs: tuple[int, int] = (5, 5)) -> dict[str, Any]:
        return {"budget": 100_000, "x": "evo", "y": "rl", "p": p, "ci": [lo, hi],
                "runs": list(runs), "task_names": ["t", "u"]}  # fmt: skip

    st = {"iqm": {}, "improvement": {}, "snapshot_pairs": [pair(0.2, 0.1, 0.35)]}
    (s,) = report.findings(st)
    assert s == ("At 100,000 env steps, P(evo > rl) = 0.20 [0.10, 0.35] at nominal on t, u: rl "
                 "improves on evo (95 % CI below 0.5).")  # fmt: skip
    st["snapshot_pairs"] = [pair(0.6, 0.45, 0.8)]
    assert report.findings(st)[0].endswith("no difference shown (95 % CI contains 0.5).")
    # a bound that prints as 0.50 does not exclude 0.5
    st["snapshot_pairs"] = [pair(0.37, 0.26, 0.4999)]
    assert report.findings(st)[0].endswith("[0.26, 0.50] at nominal on t, u: no difference shown "
                                           "(95 % CI contains 0.5).")  # fmt: skip
    st["snapshot_pairs"] = [pair(1.0, 1.0, 1.0, runs=(5, 2))]
    assert report.findings(st)[0].endswith("rests on 2 training seeds of one of them, fewer than "
                                           "5: no comparison stated.")  # fmt: skip
    st = {"iqm": {}, "improvement": {}, "snapshots": {"rl": {"300000": {
        "iqm": 0.56, "ci": [0.48, 0.65], "runs": 5, "task_names": ["t"]}}}}  # fmt: skip
    assert report.findings(st) == [
        "At 300,000 env steps, rl's IQM 0.56 [0.48, 0.65] at nominal on t is below the paper's 1 "
        "(95 % CI excludes it)."]  # fmt: skip


def test_a_snapshot_cell_over_fewer_tasks_names_them() -> None:
    from amos_gym.bench import report

    e = {"iqm": 1.7, "ci": [1.6, 1.8], "task_names": ["wd06_walk"]}
    assert report._snapshot_cell(e, ["wd06_walk"]) == "1.70 [1.60, 1.80]"
    assert report._snapshot_cell(e, ["wd06_walk", "wd08_walk"]) == (
        "1.70 [1.60, 1.80] (on wd06_walk only)")  # fmt: skip
    assert report._snapshot_cell(None, ["wd06_walk"]) == "-"
