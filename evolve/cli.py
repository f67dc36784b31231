"""``amos evolve CONFIG.yaml [--out RUN_DIR] [--backend B] [--workers N] [--seed S]
[--resume RUN_DIR] [--set KEY=VALUE ...]``: run or resume an evolution."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from amos_gym.commands.evolve import add_arguments
from evolve.config import ConfigError, load_config


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="amos evolve",
        description="Evolve controller parameters (CMA-ES, random search) or structure (ENS3).",
    )
    add_arguments(p)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    return run(parser().parse_args(argv))


def run(args: argparse.Namespace) -> int:
    from evolve.run import Run

    try:
        if args.resume:
            if args.config or args.set:
                raise ConfigError("--resume takes the run folder's own config; drop CONFIG/--set")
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
            out = Path(args.out) if args.out else Path("runs") / cfg["name"]
            run = Run.create(cfg, out)
    except (ConfigError, FileExistsError, FileNotFoundError, RuntimeError) as e:
        print(f"amos evolve: error: {e}", file=sys.stderr)
        return 2
    best = run.run(progress=not args.quiet)
    print(
        f"{run.out}: best fitness {best.meta['fitness']:.6g} "
        f"(held-out {best.meta['heldout_fitness']:.6g}), generation {best.meta['generation']}; "
        f"{run.env_steps} env steps; best.json, progress.csv, config.yaml in {run.out}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
