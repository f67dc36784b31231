"""Statistics of a benchmark's eval records, after Agarwal et al. 2021 (``rliable``).

- **Normalised score** of a job on a task: ``(R - R_stand) / (R_paper - R_stand)``, where ``R``
  is the job's mean held-out return and ``R_stand``, ``R_paper`` the mean returns of the
  ``stand`` contender (holds the start posture) and of the contender ``paper`` (the paper's
  hand-set controller) at the nominal condition. Standing scores 0 and the paper's controller
  at nominal 1, as Atari scores are normalised by random and human play. The same (nominal)
  normalisers serve every condition and every snapshot.
- **Resolved normaliser**: a task's normaliser is used only where the data resolve its
  denominator, ``R_paper - R_stand > RESOLVE_SE * SE`` with ``SE = sqrt(SE_paper**2 +
  SE_stand**2)`` and each contender's ``SE = std(ddof = 1) / sqrt(n)`` over its held-out
  episodes at nominal (:data:`RESOLVE_SE` = 2; strictly above; an SE that cannot be estimated,
  fewer than 2 episodes, resolves nothing). A task whose normaliser is not resolved (the paper
  not clearly above standing) gets no normalised score: no score matrix, IQM or profile
  counts it, and its tables keep the raw returns only (:func:`normalisers` says which tasks and
  why). The probability of improvement needs no normaliser (it compares runs per task, so any
  positive rescaling of a task leaves it unchanged): it runs on the raw returns of every task.
- **Score matrices**: per contender, (runs = training seeds, tasks), over the tasks it runs
  (a contender that skips a task is aggregated over its own tasks; :class:`Scores` names them).
  An untrained contender (``paper``, ``stand``) is one run.
- **IQM** (the 25 % trimmed mean over runs and tasks) with 95 % stratified-bootstrap CIs
  (:func:`rliable.library.get_interval_estimates`, resampling runs within each task), per
  condition, per snapshot budget and per task (nominal); **performance profiles** (score
  distributions, the fraction of runs and tasks above each threshold) with CIs; the **probability of
  improvement** over the paper. Every bootstrap draws from numpy's global generator, seeded
  with ``seed`` afresh (and restored after): the same records give the same intervals.
- **Probability of improvement over the paper**: the paper's controller is deterministic and
  untrained, so it is one run per task whose score is 1 at nominal (its normalised score
  elsewhere). rliable's :func:`~rliable.metrics.probability_of_improvement` with that (1, tasks)
  matrix is, per task, the Mann-Whitney U over ``n x 1`` pairs: the fraction of the
  contender's runs that score above the paper's, ties counting one half, averaged over tasks.
  The bootstrap (:class:`rliable.library.StratifiedIndependentBootstrap`) resamples the
  contender's runs; resampling the paper's single run changes nothing, so the CI is the
  uncertainty over training seeds only: the paper's episode-to-episode spread is not in it (it
  is in the tables, over episodes). :func:`improvement` computes the same number as rliable
  (``tests/bench/test_stats.py``) without its per-resample SciPy call.
- **Evolution against RL at equal env steps** (:func:`snapshot_pairs`): at each snapshot
  budget, the probability of improvement of every evolution contender over every RL one, on
  the raw returns of the tasks both have there, with both contenders' runs resampled.
- **Mean +- std**: over training seeds (``ddof = 1``) of each job's mean over its episodes; an
  untrained contender's spread is the std over its episodes (``ddof = 1``), marked
  ``over: episodes``.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: The contender whose nominal mean return scores 1.
UPPER = "paper"
#: The kind whose nominal mean return scores 0.
LOWER_KIND = "stand"
#: Confidence of every interval.
CONFIDENCE = 0.95
#: Thresholds of the performance profiles (normalised score).
TAU = tuple(np.round(np.linspace(-0.5, 2.0, 51), 3).tolist())
#: A task's normaliser is resolved only where ``R_paper - R_stand`` exceeds this many standard
#: errors of that difference (:func:`normalisers`).
RESOLVE_SE = 2.0


# ---------------------------------------------------------------------------- the records
def family(cfg: Mapping[str, Any], contender: str) -> str:
    """``baseline`` (stand), ``paper``, ``evolution`` or ``rl``."""
    from amos_gym.bench.contenders import KINDS

    kind = cfg["contenders"][contender]["kind"]
    if kind == LOWER_KIND:
        return "baseline"
    k = KINDS.get(kind)
    return k.family if k is not None else "baseline"


def trains(cfg: Mapping[str, Any], contender: str) -> bool:
    """Whether a contender is trained (one job per training seed)."""
    return family(cfg, contender) in ("evolution", "rl")


def lower_contender(cfg: Mapping[str, Any]) -> str | None:
    """The first contender of kind ``stand`` (the normaliser's 0), if any."""
    return next((n for n, c in cfg["contenders"].items() if c["kind"] == LOWER_KIND), None)


def episode_mean(metrics: Mapping[str, Sequence[float]], metric: str = "episode_return") -> float:
    """The mean of a metric over a job's episodes (finite values), NaN if it has none."""
    v = np.asarray(metrics.get(metric, []), dtype=float)
    v = v[np.isfinite(v)]
    return float(v.mean()) if v.size else float("nan")


def mean_std(values: Iterable[float]) -> tuple[float, float, int]:
    """``(mean, std with ddof = 1, n)`` of the finite values; std NaN below 2 values."""
    v = np.asarray(list(values), dtype=float)
    v = v[np.isfinite(v)]
    if not v.size:
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else float("nan"), int(v.size)


def _or(value: Any, fallback: Any) -> float:
    v = value if value is not None else fallback
    return float("nan") if v is None else float(v)


def points(rec: Mapping[str, Any]) -> list[dict[str, Any]]:
    """A trained job's evaluations along training: its snapshots, then the final evaluation
    (nominal) at the training budget unless a snapshot has that budget; by budget."""
    pts = [dict(s) for s in rec.get("snapshots") or []]
    tr = rec.get("training") or {}
    nominal = (rec.get("conditions") or {}).get("nominal")
    if nominal and tr.get("budget") and all(p["budget"] != tr["budget"] for p in pts):
        pts.append({"budget": tr["budget"], "env_steps": tr.get("env_steps"),
                    "wall_time": tr.get("wall_time"), "cpu_time": tr.get("cpu_time"),
                    "metrics": nominal["metrics"]})  # fmt: skip
    return sorted(pts, key=lambda p: p["budget"])


def by_job(recs: Iterable[Mapping[str, Any]]) -> dict[tuple[str, str], dict[Any, Any]]:
    """``{(task, contender): {seed: record}}``."""
    out: dict[tuple[str, str], dict[Any, Any]] = {}
    for r in recs:
        out.setdefault((r["task"], r["contender"]), {})[r["seed"]] = r
    return out


# ---------------------------------------------------------------------------- normalisation
def mean_se(values: Iterable[float]) -> tuple[float, float, int]:
    """``(mean, standard error, n)`` of the finite values: the SE is ``std(ddof = 1) /
    sqrt(n)``, NaN below 2 values."""
    mu, sd, n = mean_std(values)
    return mu, float(sd / np.sqrt(n)) if n > 1 else float("nan"), n


def resolved(gap: float, se: float, k: float = RESOLVE_SE) -> bool:
    """Whether a normaliser's gap ``R_paper - R_stand`` is above ``k`` standard errors
    (strictly; False where either is not finite)."""
    return bool(np.isfinite(gap) and np.isfinite(se) and gap > k * se)


def is_resolved(norm: Mapping[str, Any] | None) -> bool:
    """Whether a task's normaliser (an entry of :func:`normalisers`) may normalise: it exists
    and is resolved (a hand-made ``{"stand", "paper"}`` without ``resolved`` counts as one)."""
    return norm is not None and bool(norm.get("resolved", True))


def normalisers(cfg: Mapping[str, Any], recs: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """``{task: {"stand", "paper", "gap", "se", "stand_se", "paper_se", "stand_n", "paper_n",
    "resolved"}}`` at nominal, for the tasks that have a record of both: the mean returns
    ``R_stand``, ``R_paper`` over their held-out episodes, ``gap = R_paper - R_stand``, the
    standard error of each mean (:func:`mean_se`), the gap's ``se`` (the two in quadrature) and
    ``resolved``: ``gap > RESOLVE_SE * se`` (:func:`resolved`). Only a resolved normaliser
    normalises (:func:`is_resolved`); the others say why a task has no score."""
    jobs, lower = by_job(recs), lower_contender(cfg)
    out: dict[str, Any] = {}
    for task in cfg["tasks"]:
        lo, hi = jobs.get((task, lower or "")), jobs.get((task, UPPER))
        if not lo or not hi:
            continue
        rlo, slo, nlo = mean_se(_returns(next(iter(lo.values()))))
        rhi, shi, nhi = mean_se(_returns(next(iter(hi.values()))))
        if not (np.isfinite(rlo) and np.isfinite(rhi)):
            continue
        gap, se = rhi - rlo, float(np.hypot(shi, slo))
        out[task] = {"stand": rlo, "paper": rhi, "gap": gap, "se": se, "stand_se": slo,
                     "paper_se": shi, "stand_n": nlo, "paper_n": nhi,
                     "resolved": resolved(gap, se)}  # fmt: skip
    return out


def _returns(rec: Mapping[str, Any]) -> list[float]:
    return list(rec["conditions"]["nominal"]["metrics"].get("episode_return", []))


def aggregated(cfg: Mapping[str, Any], norm: Mapping[str, Any]) -> list[str]:
    """The tasks that every aggregate over tasks is over: those with a resolved normaliser."""
    return [t for t in cfg["tasks"] if is_resolved(norm.get(t))]


def normalise(value: float | np.ndarray, norm: Mapping[str, float]) -> Any:
    """The normalised score of a return (or an array of them)."""
    return (np.asarray(value, dtype=float) - norm["stand"]) / (norm["paper"] - norm["stand"])


@dataclass
class Scores:
    """A contender's normalised scores, ``values[run, task]``; ``all_tasks``: whether it has
    every task with a resolved normaliser (:func:`aggregated`); ``missing`` says what was left
    out (tasks without normaliser or record, seeds without a record on every task),
    ``excluded`` names its tasks whose normaliser is not resolved."""

    contender: str
    tasks: list[str]
    seeds: list[Any]
    values: np.ndarray
    all_tasks: bool
    missing: list[str] = field(default_factory=list)
    excluded: list[str] = field(default_factory=list)


def _metrics_at(rec: Mapping[str, Any], condition: str, budget: int | None) -> Any:
    if budget is None:
        c = (rec.get("conditions") or {}).get(condition)
        return c["metrics"] if c else None
    return next((p["metrics"] for p in points(rec) if p["budget"] == budget), None)


def scores(cfg: Mapping[str, Any], recs: Sequence[Mapping[str, Any]],
           norm: Mapping[str, Any], condition: str = "nominal",
           budget: int | None = None) -> dict[str, Scores]:  # fmt: skip
    """Every contender's :class:`Scores` under ``condition`` at the end of training, or (with
    ``budget``) at that snapshot (nominal; trained contenders only)."""
    jobs, out = by_job(recs), {}
    for cname, c in cfg["contenders"].items():
        if budget is not None and not trains(cfg, cname):
            continue
        tasks, missing, excluded, table = [], [], [], {}
        for task in c["tasks"]:
            if task not in norm:
                missing.append(f"{task}: no normaliser")
                continue
            if not is_resolved(norm[task]):
                excluded.append(task)
                missing.append(f"{task}: normaliser not resolved")
                continue
            per = {}
            for seed, r in (jobs.get((task, cname)) or {}).items():
                m = _metrics_at(r, condition, budget)
                if m is not None:
                    per[seed] = float(normalise(episode_mean(m), norm[task]))
            if not per:
                missing.append(f"{task}: no record")
                continue
            tasks.append(task)
            table[task] = per
        if not tasks:
            continue
        seeds = sorted(set.intersection(*(set(table[t]) for t in tasks)), key=str)
        for t in tasks:
            gone = sorted(set(table[t]) - set(seeds), key=str)
            if gone:
                missing.append(f"{t}: seeds {gone} lack another task")
        if not seeds:
            continue
        vals = np.array([[table[t][s] for t in tasks] for s in seeds], dtype=float)
        out[cname] = Scores(cname, tasks, seeds, vals, set(tasks) == set(aggregated(cfg, norm)),
                            missing, excluded)  # fmt: skip
    return out


# ---------------------------------------------------------------------------- estimates
def _rliable() -> tuple[Any, Any]:
    """``(rliable.library, rliable.metrics)``, or an error that says how to install them."""
    try:
        from rliable import library, metrics
    except ImportError as e:
        raise ImportError(f"the benchmark statistics need rliable ({e}): pip install "
                          "'amos-gym[rl]'") from e  # fmt: skip
    return library, metrics


def iqm(values: np.ndarray) -> float:
    """The interquartile mean (25 % trimmed mean) of every run and task
    (:func:`rliable.metrics.aggregate_iqm`)."""
    _, metrics = _rliable()
    return float(metrics.aggregate_iqm(np.asarray(values, dtype=float)))


def bootstrap(data: np.ndarray | list[np.ndarray], func: Callable[..., np.ndarray],
              reps: int = 2000, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """``(point, ci)`` of ``func`` by rliable's stratified bootstrap (percentile, 95 %);
    ``ci[0]`` the lower bounds, ``ci[1]`` the upper ones; a fixed ``seed``."""
    library, _ = _rliable()

    # rliable 1.2 draws its resamples from numpy's global generator (``np.random.choice`` in
    # ``StratifiedBootstrap.update_indices``), whatever ``random_state`` says: seed that one
    # here and put it back after.
    state = np.random.get_state()  # noqa: NPY002  (rliable reads the legacy global one)
    np.random.seed(seed)  # noqa: NPY002
    try:
        return _bootstrap(library, data, func, reps, seed)
    finally:
        np.random.set_state(state)  # noqa: NPY002


def _bootstrap(library: Any, data: Any, func: Any, reps: int, seed: int) -> Any:
    with warnings.catch_warnings():  # arch: random_state is deprecated (still what rliable passes)
        warnings.simplefilter("ignore", FutureWarning)
        warnings.simplefilter("ignore", RuntimeWarning)
        p, c = library.get_interval_estimates({"x": data}, func, reps=reps,
                                              confidence_interval_size=CONFIDENCE,
                                              random_state=np.random.RandomState(seed))  # fmt: skip
    return np.asarray(p["x"], dtype=float), np.asarray(c["x"], dtype=float)


def iqm_ci(values: np.ndarray, reps: int = 2000, seed: int = 0) -> dict[str, Any]:
    """``{"iqm", "ci": [lo, hi], "runs", "tasks"}`` of a (runs, tasks) matrix. One run (an
    untrained contender): no bootstrap, the CI is the point (no training seeds to vary)."""
    values = np.asarray(values, dtype=float)
    point = iqm(values)
    if values.shape[0] < 2:
        return {"iqm": point, "ci": [point, point], "runs": int(values.shape[0]),
                "tasks": int(values.shape[1])}  # fmt: skip
    _, ci = bootstrap(values, lambda x: np.array([iqm(x)]), reps, seed)
    return {"iqm": point, "ci": [float(ci[0, 0]), float(ci[1, 0])],
            "runs": int(values.shape[0]), "tasks": int(values.shape[1])}  # fmt: skip


def improvement(x: np.ndarray, y: np.ndarray) -> float:
    """P(X > Y) averaged over tasks, for score matrices (runs, tasks): per task the fraction of
    run pairs where X's is above Y's, ties one half; :func:`rliable.metrics.
    probability_of_improvement`'s value (its Mann-Whitney U over ``n_x * n_y``)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    gt = (x[:, None, :] > y[None, :, :]).mean(axis=(0, 1))
    eq = (x[:, None, :] == y[None, :, :]).mean(axis=(0, 1))
    return float(np.mean(gt + 0.5 * eq))


def improvement_ci(x: np.ndarray, y: np.ndarray, reps: int = 2000,
                   seed: int = 0) -> dict[str, Any]:  # fmt: skip
    """``{"p", "ci"}``: :func:`improvement` of ``x`` over ``y`` with the 95 % CI of rliable's
    independent stratified bootstrap of both matrices."""
    point = improvement(x, y)
    if x.shape[0] < 2 and y.shape[0] < 2:
        return {"p": point, "ci": [point, point]}
    _, ci = bootstrap([x, y], lambda a, b: np.array([improvement(a, b)]), reps, seed)
    return {"p": point, "ci": [float(ci[0, 0]), float(ci[1, 0])]}


def profile(values: np.ndarray, tau: Sequence[float] = TAU, reps: int = 2000,
            seed: int = 0) -> dict[str, Any]:  # fmt: skip
    """The score distribution (fraction of runs and tasks scoring above each ``tau``,
    :func:`rliable.library.score_distributions`) with its 95 % CI band."""
    library, _ = _rliable()

    tau = np.asarray(tau, dtype=float)
    values = np.asarray(values, dtype=float)

    def func(s: np.ndarray) -> np.ndarray:
        return np.asarray(library.score_distributions(s, tau), dtype=float)

    point = func(values)
    if values.shape[0] < 2:
        return {"profile": point.tolist(), "ci": [point.tolist(), point.tolist()]}
    _, ci = bootstrap(values, func, reps, seed)
    return {"profile": point.tolist(), "ci": ci.tolist()}


# ---------------------------------------------------------------------------- everything
def _matrix(s: Scores) -> dict[str, Any]:
    return {"tasks": s.tasks, "seeds": s.seeds, "values": s.values.tolist(),
            "all_tasks": s.all_tasks, "missing": s.missing, "excluded": s.excluded}  # fmt: skip


def summary(cfg: Mapping[str, Any], recs: Sequence[Mapping[str, Any]],
            norm: Mapping[str, Any]) -> dict[str, Any]:  # fmt: skip
    """``{task: {contender: {"over", "seeds", "conditions": {cond: {metric: {"mean", "std",
    "n"}}}, "training": {...}}}}``: over seeds (ddof 1) of the job means for trained
    contenders, over episodes (ddof 1) for untrained ones; ``score`` is the normalised return
    (on the tasks with a resolved normaliser only)."""
    jobs, out = by_job(recs), {}
    for task in cfg["tasks"]:
        out[task] = {}
        for cname in cfg["contenders"]:
            rs = list((jobs.get((task, cname)) or {}).values())
            if not rs:
                continue
            over = "seeds" if trains(cfg, cname) else "episodes"
            conds: dict[str, Any] = {}
            for cond in rs[0]["conditions"]:
                per = {}
                for m in rs[0]["conditions"][cond]["metrics"]:
                    if over == "episodes":
                        vals = rs[0]["conditions"][cond]["metrics"][m]
                    else:
                        vals = [episode_mean(r["conditions"][cond]["metrics"], m) for r in rs
                                if cond in r["conditions"]]  # fmt: skip
                    mu, sd, n = mean_std(vals)
                    per[m] = {"mean": mu, "std": sd, "n": n}
                if is_resolved(norm.get(task)) and "episode_return" in per:
                    r = per["episode_return"]
                    scale = abs(norm[task]["paper"] - norm[task]["stand"])
                    per["score"] = {"mean": float(normalise(r["mean"], norm[task])),
                                    "std": r["std"] / scale, "n": r["n"]}  # fmt: skip
                conds[cond] = per
            tr = [r.get("training") or {} for r in rs]
            training = {k: dict(zip(("mean", "std", "n"), mean_std(t.get(k, np.nan) for t in tr),
                                    strict=True))
                        for k in ("env_steps", "wall_time", "cpu_time", "budget")}  # fmt: skip
            out[task][cname] = {"over": over, "seeds": [r["seed"] for r in rs],
                                "conditions": conds, "training": training}  # fmt: skip
    return out


def snapshot_pairs(cfg: Mapping[str, Any], recs: Sequence[Mapping[str, Any]],
                   norm: Mapping[str, Any], budgets: Sequence[int], reps: int = 2000,
                   seed: int = 0) -> list[dict[str, Any]]:  # fmt: skip
    """Evolution against RL at equal env steps: for every snapshot budget, every evolution
    contender X and RL contender Y with a snapshot there, ``P(X > Y)`` (:func:`improvement_ci`,
    both matrices resampled) on the raw nominal returns of the tasks both have at that budget
    (rank-based per task, so it needs no normaliser and counts every task)."""
    raw = {t: {"stand": 0.0, "paper": 1.0} for t in norm}
    evo = [c for c in cfg["contenders"] if family(cfg, c) == "evolution"]
    rl = [c for c in cfg["contenders"] if family(cfg, c) == "rl"]
    out = []
    for b in budgets:
        sc = scores(cfg, recs, raw, "nominal", budget=b)
        for x in (c for c in evo if c in sc):
            for y in (c for c in rl if c in sc):
                shared = [t for t in sc[x].tasks if t in sc[y].tasks]
                if not shared:
                    continue
                vx = sc[x].values[:, [sc[x].tasks.index(t) for t in shared]]
                vy = sc[y].values[:, [sc[y].tasks.index(t) for t in shared]]
                out.append({"budget": int(b), "x": x, "y": y,
                            **improvement_ci(vx, vy, reps, seed), "task_names": shared,
                            "runs": [int(vx.shape[0]), int(vy.shape[0])]})  # fmt: skip
    return out


def compute(cfg: Mapping[str, Any], recs: Sequence[Mapping[str, Any]], reps: int = 2000,
            seed: int = 0) -> dict[str, Any]:  # fmt: skip
    """The ``statistics`` section of ``results.json`` (plain JSON types)."""
    norm = normalisers(cfg, recs)
    agg = aggregated(cfg, norm)
    conds = list(dict.fromkeys(c for r in recs for c in r.get("conditions", {})))
    res: dict[str, Any] = {
        "reps": reps, "seed": seed, "confidence": CONFIDENCE,
        "normalisation": {"lower": lower_contender(cfg), "upper": UPPER, "condition": "nominal",
                          "resolve_se": RESOLVE_SE, "tasks": norm,
                          "unnormalised": [t for t in cfg["tasks"] if t not in norm],
                          "unresolved": [t for t in norm if not is_resolved(norm[t])],
                          "aggregated": agg,
                          # contenders with no task to aggregate over (no score matrix)
                          "no_aggregate": [c for c, v in cfg["contenders"].items()
                                           if not set(v["tasks"]) & set(agg)]},
        "summary": summary(cfg, recs, norm),
        "scores": {}, "iqm": {}, "improvement": {}, "per_task": {}, "profiles": {},
        "snapshots": {}, "per_task_snapshots": {}, "snapshot_pairs": [],
    }  # fmt: skip
    for cond in conds:
        sc = scores(cfg, recs, norm, cond)
        res["scores"][cond] = {c: _matrix(s) for c, s in sc.items()}
        res["iqm"][cond] = {c: {**iqm_ci(s.values, reps, seed), "task_names": s.tasks,
                                "all_tasks": s.all_tasks}
                            for c, s in sc.items()}  # fmt: skip
        # the probability of improvement is per task and rank-based, so it needs no
        # normaliser: it runs on the raw returns of every task with a record of both
        raw = scores(cfg, recs, {t: {"stand": 0.0, "paper": 1.0} for t in norm}, cond)
        ref = raw.get(UPPER)
        res["improvement"][cond] = {}
        if ref is not None:
            for c, s in raw.items():
                if c == UPPER:
                    continue
                shared = [t for t in s.tasks if t in ref.tasks]
                if not shared:
                    continue
                x = s.values[:, [s.tasks.index(t) for t in shared]]
                y = ref.values[:, [ref.tasks.index(t) for t in shared]]
                res["improvement"][cond][c] = {**improvement_ci(x, y, reps, seed),
                                               "task_names": shared,
                                               "runs": int(x.shape[0])}  # fmt: skip
        if cond == "nominal":  # per task at nominal only (the task tables): bootstraps cost
            res["per_task"][cond] = {
                t: {c: {**iqm_ci(s.values[:, [k]], reps, seed), "seeds": s.seeds}
                    for c, s in sc.items() for k, tt in enumerate(s.tasks) if tt == t}
                for t in cfg["tasks"]
            }  # fmt: skip
            res["profiles"] = {"tau": list(TAU), "condition": cond,
                               "contenders": {c: {**profile(s.values, TAU, reps, seed),
                                                  "task_names": s.tasks}
                                              for c, s in sc.items()}}  # fmt: skip
    budgets = sorted({p["budget"] for r in recs for p in points(r)} if recs else set())
    for b in budgets:
        sc = scores(cfg, recs, norm, "nominal", budget=b)
        for c, s in sc.items():
            res["snapshots"].setdefault(c, {})[str(b)] = {
                **iqm_ci(s.values, reps, seed),
                "task_names": s.tasks,
                "all_tasks": s.all_tasks,
            }
    res["snapshot_pairs"] = snapshot_pairs(cfg, recs, norm, budgets, reps, seed)
    jobs = by_job(recs)
    for task in cfg["tasks"]:
        if not is_resolved(norm.get(task)):
            continue
        res["per_task_snapshots"][task] = {}
        for cname in cfg["contenders"]:
            if not trains(cfg, cname) or not jobs.get((task, cname)):
                continue
            rows = []
            for b in budgets:
                at = [next((p for p in points(r) if p["budget"] == b), None)
                      for r in jobs[(task, cname)].values()]  # fmt: skip
                at = [p for p in at if p is not None]
                if not at:
                    continue
                v = np.array([[float(normalise(episode_mean(p["metrics"]), norm[task]))]
                              for p in at])  # fmt: skip
                est = iqm_ci(v, reps, seed)
                steps = mean_std(p.get("env_steps", np.nan) for p in at)[0]
                wall = mean_std(p.get("wall_time", np.nan) for p in at)[0]
                # CPU seconds of the training process (older records: wall seconds)
                cpu = mean_std(_or(p.get("cpu_time"), p.get("wall_time")) for p in at)[0]
                rows.append({"budget": b, **est, "env_steps": steps, "wall_time": wall,
                             "cpu_time": cpu})  # fmt: skip
            if rows:
                res["per_task_snapshots"][task][cname] = rows
    return res
