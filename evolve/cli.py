"""``amos evolve CONFIG.yaml [--out RUN_DIR] [--backend B] [--workers N] [--seed S]
[--resume RUN_DIR] [--set KEY=VALUE ...]``: run or resume an evolution."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from evolve.config import ConfigError, load_config


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="amos evolve",
        description="Evolve controller parameters (CMA-ES, random search) or structure (ENS3).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("config", nargs="?", help="YAML config (see configs/); not with --resume")
    p.add_argument("--out", help="run folder (default: runs/<config name>)")
    p.add_argument("--backend", choices=("serial", "process", "ray"), help="override backend.name")
    p.add_argument("--workers", type=int, help="override backend.workers")
    p.add_argument("--address", help="Ray cluster address (backend ray)")
    p.add_argument("--seed", type=int, help="override seed")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue the run in RUN_DIR exactly")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value, e.g. strategy.sigma0=0.3")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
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
