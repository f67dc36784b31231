"""``amos train-np3``: train the NP3 XNOR network (Sect. 6.2) and write its weights."""

from __future__ import annotations

import argparse
import json

from amos_gym.neural.np3_train import SEED, train_np3, write_record


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", type=int, default=SEED, help="initialisation seed (default: shipped)")
    p.add_argument("--lr", type=float, default=0.7, help="learning rate (paper: 0.7)")
    p.add_argument("--epochs", type=int, default=2000, help="passes over Table 2 (paper: 2000)")
    p.add_argument("--out", help="write the record to this JSON file")


def run(args: argparse.Namespace) -> int:
    rec = train_np3(seed=args.seed, lr=args.lr, epochs=args.epochs)
    if not rec["reached_in_requested_epochs"]:
        print(f"truth table not reached in {args.epochs} passes; trained {rec['epochs']} passes")
    if args.out:
        write_record(rec, args.out)
        print(f"wrote {args.out}")
    else:
        print(json.dumps(rec, indent=2))
    return 0 if rec["truth_table_outputs"] else 1
