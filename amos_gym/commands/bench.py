"""``amos bench CONFIG.yaml [--profile quick|full] [--out DIR] [--resume DIR]``: the benchmark
suite (:mod:`amos_gym.bench`): train and evaluate every contender, then write the results
folder (``table.md``, ``results.json``, plots).

Exit status: 0 done, 1 a job failed (the others are reported), 2 a bad command or config
(nothing written), 130 stopped by Ctrl-C (one line says what was saved and how to resume).
"""

from __future__ import annotations

import argparse
import math
import shlex
import sys
import time
from pathlib import Path
from typing import Any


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
    p.add_argument(
        "--time-limit",
        type=float,
        metavar="MINUTES",
        help="start no job after MINUTES, nor one whose estimated training time "
        "would end after it (the running jobs finish; resume the rest later)",
    )


def _setup(args: argparse.Namespace) -> tuple[dict[str, Any], Path]:
    """The validated config and the results folder of the command (a new run's folder is
    created with its ``config.yaml``); a :class:`ConfigError` before anything is written."""
    from amos_gym.bench.config import ConfigError, dump, load_config, resolve
    from amos_gym.config import load_yaml
    from amos_gym.records import atomic_write

    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    if args.resume:
        if args.config or args.profile:
            raise ConfigError("--resume takes the folder's own config; drop CONFIG/--profile")
        out = Path(args.resume)
        if not (out / "config.yaml").is_file():
            raise ConfigError(f"{out} holds no benchmark run (config.yaml)")
        # validated again (its files are relative to the working directory, as recorded)
        saved = load_yaml(out / "config.yaml")
        cfg = resolve(saved, Path.cwd(), saved.get("profile"))
    else:
        if not args.config:
            raise ConfigError("give a CONFIG.yaml (or --resume DIR)")
        cfg = load_config(args.config, args.profile)
        out = Path(args.out) if args.out else Path("runs") / f"{cfg['name']}_{cfg['profile']}"
        if (out / "config.yaml").is_file() and not args.report_only:
            raise ConfigError(f"{out} holds a run already; continue it with --resume {out}")
        atomic_write(out / "config.yaml", dump(cfg))
    if args.workers is not None:
        cfg["workers"] = args.workers
    return cfg, out


def interrupted(cfg: dict[str, Any], out: Path, shown: int = 8) -> str:
    """The one line that Ctrl-C prints: the finished jobs, the folder, the resume command."""
    from amos_gym.bench import suite

    done = suite.finished(cfg, out)
    names = [f"{j.task}/{j.contender}/{j.tag}" for j in done[:shown]]
    if len(done) > shown:
        names.append(f"{len(done) - shown} more")
    which = f" ({', '.join(names)})" if names else ""
    return (f"amos bench: interrupted; {len(done)} of {len(suite.jobs(cfg))} jobs finished"
            f"{which}, saved in {out}; resume with: amos bench --resume {out}")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    from amos_gym.bench import report, suite
    from amos_gym.bench.config import ConfigError

    command = "amos bench " + shlex.join(sys.argv[2:]) if sys.argv[1:2] == ["bench"] else None
    limit = args.time_limit
    if limit is not None and not (math.isfinite(limit) and limit >= 0):
        print(f"amos bench: error: --time-limit must be a number of minutes >= 0, got {limit}",
              file=sys.stderr)  # fmt: skip
        return 2
    try:
        cfg, out = _setup(args)
    except ConfigError as e:
        print(f"amos bench: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("amos bench: interrupted before anything ran", file=sys.stderr)
        return 130
    try:
        start = None if args.report_only else report.log_start(out, command)
        n = len(suite.jobs(cfg))
        print(f"{cfg['name']} (profile {cfg['profile']}): {n} jobs, budget {cfg['budget']:,} env "
              f"steps per training run, {cfg['workers']} workers -> {out}")  # fmt: skip
        t0 = time.perf_counter()
        left: list[suite.Job] = []
        seconds = None if limit is None else 60.0 * limit
        failures = [] if args.report_only else suite.run(
            cfg, out, progress=not args.quiet, time_limit=seconds, left=left,
            start=start)  # fmt: skip
        for job, err in failures:
            print(f"job {job.task}/{job.contender}/{job.tag} failed:\n{err}", file=sys.stderr)
        if left:
            print(f"amos bench: the time limit left {len(left)} jobs not started (the next: "
                  f"{left[0].task}/{left[0].contender}/{left[0].tag}); resume with: amos bench "
                  f"--resume {out}", file=sys.stderr)  # fmt: skip
        try:
            res = report.write(cfg, out, command)
        except FileNotFoundError as e:
            print(f"amos bench: error: {e}", file=sys.stderr)
            return 1
    except KeyboardInterrupt:
        print(interrupted(cfg, out), file=sys.stderr)
        return 130
    state = "" if res["complete"] else "; INCOMPLETE"
    figures = ", ".join(f"{name}.png" for name in report.FIGURES)
    print(f"{out}: table.md, results.json, {figures} ({time.perf_counter() - t0:.0f} s{state})")
    return 1 if failures else 0
