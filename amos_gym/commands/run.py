"""``amos run``: walk a robot with a Table 1 pattern; write a video and a Figs. 12-13 plot.

``--pattern`` takes one pattern or a comma-separated sequence that shares ``--seconds``
equally (``marching,forward,lar,fdir`` is Fig. 12's sequence).
"""

from __future__ import annotations

import argparse


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--robot", default="wd06", help="wd06 or wd08")
    p.add_argument("--pattern", default="forward", help="pattern or comma-separated sequence")
    p.add_argument("--seconds", type=float, default=20.0)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--params", help="JSON parameter file (amos-gym/params-v1)")
    p.add_argument("--video", help="write an MP4 video here")
    p.add_argument("--plot", help="write the joint-signal and gait figure (PNG) here")
    p.add_argument("--leg", default="L1", help="leg whose joint signals are plotted")


def run(args: argparse.Namespace) -> int:
    import gymnasium as gym

    import amos_gym  # noqa: F401  (registers the envs)
    from amos_gym.control import LocomotionPolicy
    from amos_gym.experiments.record import rollout
    from amos_gym.neural.patterns import pattern_inputs
    from amos_gym.robots import get_robot

    spec = get_robot(args.robot)
    patterns = [s.strip() for s in args.pattern.split(",") if s.strip()]
    for name in patterns:
        pattern_inputs(name)  # validates, listing the valid names
    steps = round(args.seconds * 25)
    schedule = [(i * steps // len(patterns), name) for i, name in enumerate(patterns)]
    env = gym.make(
        f"Amos{spec.name.upper()}-v0",
        render_mode="rgb_array" if args.video else None,
        terminate_when_upside_down=False,
        max_episode_steps=steps + 1,
    )
    policy = LocomotionPolicy(spec.name, pattern=patterns[0], params=args.params)
    trace = rollout(env, policy, steps, seed=args.seed, video=args.video, schedule=schedule)
    env.close()
    x0, y0, yaw0 = trace.xy_yaw[0]
    x1, y1, yaw1 = trace.xy_yaw[-1]
    secs = len(trace.actions) * trace.dt
    print(
        f"{spec.title} {args.pattern}: {secs:.1f} s, displacement ({x1 - x0:+.3f}, "
        f"{y1 - y0:+.3f}) m, heading change {yaw1 - yaw0:+.2f} rad"
    )
    if args.video:
        print(f"video: {args.video}")
    if args.plot:
        from amos_gym.plotting import plot_leg_and_gait

        title = f"{spec.title}, {args.pattern}: (a) joint signals of leg {args.leg}, (b) gait"
        print(f"plot: {plot_leg_and_gait(trace, args.plot, leg=args.leg, title=title)}")
    return 0
