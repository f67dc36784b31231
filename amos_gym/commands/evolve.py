"""``amos evolve``: run or resume an evolution of the controller (the ``evolve`` toolkit)."""

from __future__ import annotations

import argparse


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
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


def run(args: argparse.Namespace) -> int:
    from evolve.cli import run as evolve_run  # the core never imports evolve at import time

    return evolve_run(args)
