"""``amos table``: the behaviour table of every Table 1 action on a robot, as markdown."""

from __future__ import annotations

import argparse

from amos_gym.commands import _args as A


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument(
        "--robot", type=A.robot, default="wd06", help=f"robot: {', '.join(A.ROBOT_NAMES)}"
    )
    p.add_argument("--params", type=A.params_file, help="params-v1 JSON (or a best.json)")
    p.add_argument(
        "--seconds", type=A.seconds, default=20.0, help="measured simulated seconds per action"
    )
    p.add_argument(
        "--settle", type=A.nonnegative_float, default=2.0, help="settling seconds per action (>= 0)"
    )
    p.add_argument("--no-curves", action="store_true", help="leave out Fig. 15's curves")
    p.add_argument("--plane", metavar="PNG", help="also map the (I4, I5) plane (Fig. 11) here")
    p.add_argument(
        "--plane-grid", type=A.int_at_least(2), default=9, help="grid points per axis (>= 2)"
    )


def run(args: argparse.Namespace) -> int:
    import amos_gym  # noqa: F401
    from amos_gym.experiments.behaviour import behaviour_table, check, curve_rows, to_markdown
    from amos_gym.neural.patterns import ACTIONS
    from amos_gym.robots import get_robot

    spec = get_robot(args.robot)
    kw = {"params": args.params, "seconds": args.seconds, "settle": args.settle}
    rows = behaviour_table(spec.name, **kw)
    if not args.no_curves:
        rows += curve_rows(spec.name, **kw)
    print(f"### {spec.title}: {args.seconds:g} s per action after {args.settle:g} s settling\n")
    print(to_markdown(rows))
    if args.plane:
        from amos_gym.experiments.behaviour import input_plane
        from amos_gym.figures.behaviour import plot_input_plane
        from amos_gym.figures.plotting import save

        plane = input_plane(spec.name, n=args.plane_grid, params=args.params)
        title = f"{spec.title}: Fig. 11, the (I4, I5) plane (I1 = 0, I2 = 1, I3 = 1)"
        print(f"plane: {save(plot_input_plane(plane, title=title), args.plane)}")
    fwd = next(r.vx for r in rows if r.action == "forward")
    fails = [f for r in rows if r.action in ACTIONS for f in check(r, fwd)]
    return 1 if fails else 0
