"""``amos evolve CONFIG.yaml [--out RUN_DIR] [--backend B] [--workers N] [--seed S]
[--resume RUN_DIR] [--set KEY=VALUE ...] [--schema]``: run or resume an evolution.

Exit status: 0 done; 2 a bad config or command line (nothing is written); 130 interrupted
(Ctrl-C): the folder keeps its last checkpointed generation and one line names the command
that resumes it.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from amos_gym.commands._args import add_evolve_arguments
from evolve.config import ConfigError, load_config, schema


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="amos evolve",
        description="Evolve controller parameters (CMA-ES, random search) or structure (ENS3).",
    )
    add_evolve_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    return run(parser().parse_args(argv))


def _interrupted(out: Path, saved: int, total: int | None) -> str:
    if saved == 0:
        return (f"amos evolve: interrupted before the first generation was saved; nothing to "
                f"resume in {out} (start it again with --out {out})")  # fmt: skip
    of = f" of {total}" if total is not None else ""
    return (f"amos evolve: interrupted; generation {saved}{of} is saved in {out}; "
            f"resume with: amos evolve --resume {out}")  # fmt: skip


def run(args: argparse.Namespace) -> int:
    if getattr(args, "schema", False):
        print(json.dumps(schema(), indent=1))
        return 0
    run = None
    try:
        from evolve.run import Run

        try:
            if args.resume:
                if args.config or args.set:
                    raise ConfigError(
                        "--resume takes the run folder's own config; drop CONFIG/--set"
                    )
                run = Run.resume(args.resume)
            else:
                if not args.config:
                    raise ConfigError("give a CONFIG.yaml (or --resume RUN_DIR)")
                sets = list(args.set)
                for key, value in (
                    ("backend.name", args.backend),
                    ("backend.workers", args.workers),
                    ("backend.address", args.address),
                    ("seed", args.seed),
                ):
                    if value is not None:
                        sets.append(f"{key}={value}")
                cfg = load_config(args.config, sets)
                out = Path(args.out) if args.out else Path("runs") / cfg.name
                run = Run.create(cfg, out)
        except (ConfigError, FileExistsError, FileNotFoundError, RuntimeError) as e:
            print(f"amos evolve: error: {e}", file=sys.stderr)
            return 2
        best = run.run(progress=not args.quiet)
    except KeyboardInterrupt:
        if run is None:
            print("amos evolve: interrupted before the run started", file=sys.stderr)
        else:
            print(_interrupted(run.out, run.saved, run.cfg.generations), file=sys.stderr)
        return 130
    print(
        f"{run.out}: best fitness {best.meta['fitness']:.6g} "
        f"(held-out {best.meta['heldout_fitness']:.6g}), generation {best.meta['generation']}; "
        f"{run.env_steps} env steps; best.json, progress.csv, config.yaml in {run.out}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
