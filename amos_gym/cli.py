"""The ``amos`` command line: one entry point with a subcommand per job.

Each subcommand lives in its own module and registers itself through ``COMMANDS``:
a name mapped to ``(module, help)``; the module provides ``add_arguments(parser)`` and
``run(args) -> int``.
"""

from __future__ import annotations

import argparse
import importlib
import sys

COMMANDS: dict[str, tuple[str, str]] = {
    "figures": ("amos_gym.commands.figures", "draw the module figures (Figs. 7-10, 18, 20)"),
    "run": ("amos_gym.commands.run", "walk a robot with a pattern; video and Figs. 12-13 plot"),
    "demo": ("amos_gym.commands.demo", "the sensor-driven WD06 in an obstacle arena"),
    "table": ("amos_gym.commands.table", "the behaviour table of the Table 1 actions (markdown)"),
    "params": ("amos_gym.commands.params", "print the parameter table or write a JSON file"),
    "train-np3": ("amos_gym.commands.train_np3", "train the NP3 XNOR network by backpropagation"),
    "evolve": ("amos_gym.commands.evolve", "evolve controller weights or structure (configs/)"),
    "bench": ("amos_gym.commands.bench", "the paper's controller vs evolution vs RL (configs/)"),
    "show": ("amos_gym.commands.show", "draw a controller network (paper, params or best.json)"),
    "export": ("amos_gym.commands.export", "the controller as an ONNX model and/or C source"),
}


def build_parser() -> argparse.ArgumentParser:
    from amos_gym import __version__

    parser = argparse.ArgumentParser(prog="amos", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"amos-gym {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        importlib.import_module(module).add_arguments(p)
        p.set_defaults(_module=module)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(importlib.import_module(args._module).run(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
