"""``amos train-np3``: train the NP3 XNOR network (Sect. 6.2) and write its weights."""

from __future__ import annotations

import argparse
import json

from amos_gym.commands import _args as A
from amos_gym.neural.np3_train import SEED, train_np3, write_record


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument(
        "--seed",
        type=A.nonnegative_int,
        default=SEED,
        help="initialisation seed (>= 0; the default is the shipped one)",
    )
    p.add_argument("--lr", type=A.positive_float, default=0.7, help="learning rate (paper: 0.7)")
    p.add_argument(
        "--epochs",
        type=A.positive_int,
        default=2000,
        help="passes over Table 2 (paper: 2000); if the truth table is not reached "
        "by then, training goes on in blocks of 500 passes until it is (at most "
        "50000 passes), and the output's first line says how many were trained",
    )
    p.add_argument("--out", help="write the record to this JSON file")


def run(args: argparse.Namespace) -> int:
    rec = train_np3(seed=args.seed, lr=args.lr, epochs=args.epochs)
    line = f"passes: {args.epochs} requested, {rec['epochs']} trained"
    if not rec["reached_in_requested_epochs"]:
        line += f" (truth table not reached in {args.epochs} passes)"
    print(line)
    if args.out:
        write_record(rec, args.out)
        print(f"wrote {args.out}")
    else:
        print(json.dumps(rec, indent=2))
    return 0 if rec["truth_table_outputs"] else 1
