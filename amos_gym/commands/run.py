"""``amos run``: walk a robot with a Table 1 pattern; write a video and a Figs. 12-13 plot.

``--pattern`` takes one pattern or a comma-separated sequence that shares ``--seconds``
equally (``marching,forward,lar,fdir`` is Fig. 12's sequence).
"""

from __future__ import annotations

import argparse

from amos_gym.commands import _args as A


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.set_defaults(_parser=p)
    p.add_argument(
        "--robot", type=A.robot, default="wd06", help=f"robot: {', '.join(A.ROBOT_NAMES)}"
    )
    p.add_argument(
        "--pattern",
        type=A.patterns,
        default="forward",
        help="pattern or comma-separated sequence; valid patterns: " + ", ".join(A.PATTERN_NAMES),
    )
    p.add_argument(
        "--seconds",
        type=A.seconds,
        default=20.0,
        help="simulated seconds, shared equally by the patterns of a sequence",
    )
    p.add_argument("--seed", type=A.nonnegative_int, default=0, help="episode seed (>= 0)")
    p.add_argument("--params", type=A.params_file, help="params-v1 JSON (or a best.json)")
    p.add_argument("--video", help="write an MP4 video here")
    p.add_argument("--plot", help="write the joint-signal and gait figure (PNG) here")
    p.add_argument(
        "--leg",
        type=A.leg,
        default="L1",
        help=f"leg whose joint signals are plotted; valid legs: {A.legs_help()}",
    )


def run(args: argparse.Namespace) -> int:
    import math

    import amos_gym  # noqa: F401  (registers the envs)
    from amos_gym.contract import CONTROL_DT
    from amos_gym.experiments.behaviour import pattern_run
    from amos_gym.neural.patterns import pattern_inputs
    from amos_gym.robots import get_robot

    spec = get_robot(args.robot)
    legs = A.ROBOT_LEGS[spec.name]
    if args.leg not in legs:
        A.fail(
            args,
            f"argument --leg: {args.leg!r} is not a leg of {spec.name}; "
            f"valid legs: {', '.join(legs)}",
        )
    patterns = [s.strip() for s in args.pattern.split(",") if s.strip()]
    for name in patterns:
        pattern_inputs(name)  # validates, listing the valid names
    steps = round(args.seconds / CONTROL_DT)
    if steps < len(patterns):
        A.fail(
            args,
            f"argument --seconds: {args.seconds:g} s is under one control step "
            f"({CONTROL_DT:g} s) per pattern of the sequence",
        )
    cuts = [i * steps // len(patterns) for i in range(len(patterns) + 1)]
    segments = [(name, cuts[i + 1] - cuts[i]) for i, name in enumerate(patterns)]
    trace = pattern_run(spec.name, segments, seed=args.seed, params=args.params, video=args.video)
    (x0, y0), (x1, y1) = trace.xy[0], trace.xy[-1]
    turn = (trace.yaw[-1] - trace.start_yaw + math.pi) % (2 * math.pi) - math.pi
    print(
        f"{spec.title} {args.pattern}: {trace.steps * trace.dt:.1f} s, displacement "
        f"({x1 - x0:+.3f}, {y1 - y0:+.3f}) m, heading change {turn:+.2f} rad"
    )
    if args.video:
        print(f"video: {args.video}")
    if args.plot:
        from amos_gym.figures.behaviour import plot_leg_and_gait
        from amos_gym.figures.plotting import save

        title = f"{spec.title}, {args.pattern}: (a) joint signals of leg {args.leg}, (b) gait"
        print(f"plot: {save(plot_leg_and_gait(trace, leg=args.leg, title=title), args.plot)}")
    return 0
