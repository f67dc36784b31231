"""``amos bench CONFIG.yaml [--profile quick|full] [--out DIR] [--resume DIR]``: the benchmark
suite (:mod:`amos_gym.bench`): train and evaluate every contender, then write the results
folder (``table.md``, ``results.json``, plots)."""

from __future__ import annotations

import argparse
import shlex
import sys
import time
from pathlib import Path


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument("config", nargs="?", help="benchmark YAML (configs/bench*.yaml); not with "
                   "--resume")  # fmt: skip
    p.add_argument("--profile", choices=("quick", "full"),
                   help="budget profile (default: the config's own)")  # fmt: skip
    p.add_argument("--out", help="results folder (default: runs/<config name>_<profile>)")
    p.add_argument("--resume", metavar="DIR", help="continue the stopped run in DIR")
    p.add_argument("--workers", type=int, help="parallel jobs (default: the config's)")
    p.add_argument("--report-only", action="store_true",
                   help="write the report from the finished jobs, train nothing")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    import yaml

    from amos_gym.bench import report, suite
    from amos_gym.bench.config import ConfigError, dump, load_config

    command = "amos bench " + shlex.join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else None
    try:
        if args.workers is not None and args.workers < 1:
            raise ConfigError(f"--workers must be >= 1, got {args.workers}")
        if args.resume:
            if args.config or args.profile:
                raise ConfigError("--resume takes the folder's own config; drop CONFIG/--profile")
            out = Path(args.resume)
            if not (out / "config.yaml").is_file():
                raise ConfigError(f"{out} holds no benchmark run (config.yaml)")
            cfg = yaml.safe_load((out / "config.yaml").read_text())
        else:
            if not args.config:
                raise ConfigError("give a CONFIG.yaml (or --resume DIR)")
            cfg = load_config(args.config, args.profile)
            out = Path(args.out) if args.out else Path("runs") / f"{cfg['name']}_{cfg['profile']}"
            if (out / "config.yaml").is_file() and not args.report_only:
                raise ConfigError(f"{out} holds a run already; continue it with --resume {out}")
            out.mkdir(parents=True, exist_ok=True)
            (out / "config.yaml").write_text(dump(cfg))
        if args.workers is not None:
            cfg["workers"] = args.workers
    except ConfigError as e:
        print(f"amos bench: error: {e}", file=sys.stderr)
        return 2
    if not args.report_only:
        report.log_start(out, command)
    n = len(suite.jobs(cfg))
    print(f"{cfg['name']} (profile {cfg['profile']}): {n} jobs, budget {cfg['budget']:,} env "
          f"steps per training run, {cfg['workers']} workers -> {out}")  # fmt: skip
    t0 = time.perf_counter()
    failures = [] if args.report_only else suite.run(cfg, out, progress=not args.quiet)
    for job, err in failures:
        print(f"job {job.task}/{job.contender}/{job.tag} failed:\n{err}", file=sys.stderr)
    try:
        res = report.write(cfg, out, command)
    except FileNotFoundError as e:
        print(f"amos bench: error: {e}", file=sys.stderr)
        return 1
    state = "" if res["complete"] else "; INCOMPLETE"
    print(f"{out}: table.md, results.json, learning_curves.png, speed.png, robustness.png "
          f"({time.perf_counter() - t0:.0f} s{state})")  # fmt: skip
    return 1 if failures else 0
