"""``amos params``: the parameter table (docs/parameters.md) or a JSON file of defaults."""

from __future__ import annotations

import argparse
import sys

from amos_gym.neural.params import ParameterSet

SOURCES = {
    "paper": "stated in the paper's text",
    "lineage": "the AMOSII code line that descends from the paper",
    "derived": "computed from lineage numbers (e.g. rescaled from AMOS II's 10 Hz to 25 Hz)",
    "trained": "computed by this project (see the note)",
    "chosen": "this project's choice; the note gives the reason",
}


def parameter_table(ps: ParameterSet | None = None) -> str:
    ps = ps or ParameterSet()
    lines = [
        "# Controller parameters",
        "",
        "Every number of the controller, as held by `amos_gym.neural.ParameterSet`. Generated",
        "by `amos params --markdown`; a test keeps this file equal to the generated table.",
        "",
        "Sources: " + "; ".join(f"**{k}**: {v}" for k, v in SOURCES.items()) + ".",
        "",
        "| name | value | bounds | source | note |",
        "|---|---:|---|---|---|",
    ]
    for p, v in zip(ps.specs, ps.values, strict=True):
        bounds = f"[{p.low:.6g}, {p.high:.6g}]"
        lines.append(f"| `{p.name}` | {v:.6g} | {bounds} | {p.source} | {p.doc} |")
    return "\n".join(lines) + "\n"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    g = p.add_mutually_exclusive_group()
    g.add_argument("--markdown", action="store_true", help="print the markdown table (default)")
    g.add_argument("--json", metavar="FILE", help="write the default parameters as JSON")


def run(args: argparse.Namespace) -> int:
    if args.json:
        ParameterSet().to_json(args.json)
        print(f"wrote {args.json}")
    else:
        sys.stdout.write(parameter_table())
    return 0
