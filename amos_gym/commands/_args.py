"""Argument types shared by the subcommands: bad values become one-line argparse errors.

Each type raises :class:`argparse.ArgumentTypeError`, so argparse prints
``amos run: error: argument --seconds: must be > 0, got -5`` and exits with status 2.
"""

from __future__ import annotations

import argparse
import math
import sys

from amos_gym.contract import CONTROL_DT
from amos_gym.neural.patterns import CURVES, PATTERNS
from amos_gym.robots import ROBOTS, get_robot

#: every name ``--pattern`` accepts: the Table 1 actions, then the Fig. 15 curves
PATTERN_NAMES = (*PATTERNS, *CURVES)
ROBOT_NAMES = tuple(ROBOTS)
#: leg names of each robot, e.g. {"wd06": ("R1", ..., "L3"), ...}
ROBOT_LEGS = {name: tuple(leg.name for leg in get_robot(name).legs) for name in ROBOT_NAMES}
ALL_LEGS = tuple(dict.fromkeys(leg for legs in ROBOT_LEGS.values() for leg in legs))


def _number(kind, text: str):
    try:
        value = kind(text)
    except ValueError:
        what = "an integer" if kind is int else "a number"
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}") from None
    if kind is float and not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text}")
    return value


def positive_float(text: str) -> float:
    value = _number(float, text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def nonnegative_float(text: str) -> float:
    value = _number(float, text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def seconds(text: str) -> float:
    """Simulated seconds: > 0 and at least one control step (1 / 25 s)."""
    value = positive_float(text)
    if round(value / CONTROL_DT) < 1:
        raise argparse.ArgumentTypeError(
            f"must be at least one control step ({CONTROL_DT:g} s), got {text}"
        )
    return value


def positive_int(text: str) -> int:
    value = _number(int, text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0, got {text}")
    return value


def nonnegative_int(text: str) -> int:
    value = _number(int, text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {text}")
    return value


def int_at_least(low: int):
    def check(text: str) -> int:
        value = _number(int, text)
        if value < low:
            raise argparse.ArgumentTypeError(f"must be >= {low}, got {text}")
        return value

    check.__name__ = f"int >= {low}"
    return check


def robot(text: str) -> str:
    key = text.strip().lower()
    if key not in ROBOT_NAMES:
        raise argparse.ArgumentTypeError(
            f"unknown robot {text!r}; valid robots: {', '.join(ROBOT_NAMES)}"
        )
    return key


def patterns(text: str) -> str:
    """One pattern or a comma-separated sequence; every name must be a valid pattern."""
    names = [s.strip().lower() for s in text.split(",") if s.strip()]
    if not names:
        raise argparse.ArgumentTypeError(
            f"no pattern given; valid patterns: {', '.join(PATTERN_NAMES)}"
        )
    for name in names:
        if name not in PATTERN_NAMES:
            raise argparse.ArgumentTypeError(
                f"unknown walking pattern {name!r}; valid patterns: {', '.join(PATTERN_NAMES)}"
            )
    return ",".join(names)


def leg(text: str) -> str:
    """A leg name of either robot; ``check_leg`` then checks it against the chosen robot."""
    key = text.strip().upper()
    if key not in ALL_LEGS:
        raise argparse.ArgumentTypeError(f"unknown leg {text!r}; valid legs: {legs_help()}")
    return key


def legs_help() -> str:
    return "; ".join(f"{name}: {', '.join(legs)}" for name, legs in ROBOT_LEGS.items())


def params_file(text: str) -> str:
    """A parameter file whose values are the whole controller: params-v1, or a ``best.json``
    whose network did not evolve (one with a network is refused, naming ``from_best``: its
    values alone would run the paper's network). For commands that run the paper's network."""
    from amos_gym.control.policies import load_params

    try:
        load_params(text)
    except (OSError, ValueError) as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def controller_file(text: str) -> str:
    """A params-v1 file or any ``best.json`` (with its evolved network, if it has one)."""
    from amos_gym.neural.best import is_best_file, load_best

    try:
        load_best(text) if is_best_file(text) else params_file(text)
    except (OSError, ValueError) as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return text


def fail(args: argparse.Namespace, message: str) -> None:
    """Report a bad combination of arguments as argparse does: one line, exit status 2."""
    parser = getattr(args, "_parser", None)
    if parser is None:  # run() called with a hand-built Namespace
        sys.stderr.write(f"error: {message}\n")
        raise SystemExit(2)
    parser.error(message)


def add_evolve_arguments(p: argparse.ArgumentParser) -> None:
    """The arguments of ``amos evolve`` (= ``python -m evolve.cli``); here, not in ``evolve/``,
    so that ``amos --help`` never imports the toolkit and the toolkit never imports
    ``amos_gym.commands.evolve``."""
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument("config", nargs="?", help="YAML config (see configs/); not with --resume")
    p.add_argument("--out", help="run folder (default: runs/<config name>)")
    p.add_argument("--backend", choices=("serial", "process", "ray"), help="override backend.name")
    p.add_argument("--workers", type=positive_int, help="override backend.workers")
    p.add_argument("--address", help="Ray cluster address (backend ray)")
    p.add_argument("--seed", type=nonnegative_int, help="override seed")
    p.add_argument("--resume", metavar="RUN_DIR", help="continue the run in RUN_DIR exactly")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a config value, e.g. strategy.sigma0=0.3")  # fmt: skip
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("--schema", action="store_true",
                   help="print the config's JSON schema and exit")  # fmt: skip
