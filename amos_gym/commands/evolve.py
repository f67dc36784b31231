"""``amos evolve``: run or resume an evolution of the controller (the ``evolve`` toolkit).

The arguments live in :mod:`amos_gym.commands._args` and the work in :mod:`evolve.cli`, which
this module imports only when the command runs (the core never imports ``evolve``)."""

from __future__ import annotations

import argparse

from amos_gym.commands._args import add_evolve_arguments


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_evolve_arguments(p)


def run(args: argparse.Namespace) -> int:
    from evolve.cli import run as evolve_run  # the core never imports evolve at import time

    return evolve_run(args)
