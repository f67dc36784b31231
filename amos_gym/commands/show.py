"""``amos show NETWORK``: draw a controller network as in the paper's Figs. 26-28 (SVG or PNG).

``NETWORK`` is ``paper`` (the locomotion network, Figs. 26/27), ``paper-sensor`` (the
sensor-driven network, Fig. 28), a params-v1 file (``amos params --json``; drawn on the
sensor-driven network unless ``--topology locomotion``), a ``best.json`` (CMA-ES: its values on
the paper's network of its task; ENS3: its evolved network, the neurons and synapses evolution
added or removed marked) or a JSON file of network data (``Network.to_dict``). See
:mod:`amos_gym.figures.network`.
"""

from __future__ import annotations

import argparse

from amos_gym.commands import _args as A


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.set_defaults(_parser=p)
    p.add_argument(
        "network",
        metavar="NETWORK",
        help="paper, paper-sensor, a params-v1 file, a best.json or a network JSON file",
    )
    p.add_argument("--out", default="out/network.svg", help="output file (.svg, .png or .pdf)")
    p.add_argument(
        "--robot",
        type=A.robot,
        help=f"robot of paper / paper-sensor / a params file (default wd06): "
        f"{', '.join(A.ROBOT_NAMES)}; a best.json names its own",
    )
    p.add_argument(
        "--topology",
        choices=("locomotion", "sensor"),
        help="the paper's network a params file or a CMA-ES best.json is drawn on "
        "(default: sensor for a params file, the run's controller for a best.json)",
    )
    p.add_argument("--no-labels", action="store_true", help="leave out the neuron names")


def run(args: argparse.Namespace) -> int:
    from pathlib import Path

    if Path(args.out).suffix.lower() not in (".svg", ".png", ".pdf"):
        A.fail(args, f"argument --out: {args.out!r} must end in .svg, .png or .pdf")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from amos_gym.figures.network import draw_network, save

    try:
        fig = draw_network(
            args.network, robot=args.robot, topology=args.topology, labels=not args.no_labels
        )
    except (OSError, ValueError, KeyError) as e:
        A.fail(args, f"argument NETWORK: {e}")
    print(save(fig, args.out))
    plt.close(fig)
    return 0
