"""``amos figures``: draw the paper's module figures (Figs. 7-10, 18e-f, 20c) as PNG files."""

from __future__ import annotations

import argparse


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument("--out", default="out/figures", help="output folder")


def run(args: argparse.Namespace) -> int:
    from amos_gym.figures import draw_all  # imports matplotlib; only when the command runs

    for path in draw_all(args.out):
        print(path)
    return 0
