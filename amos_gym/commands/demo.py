"""``amos demo``: the sensor-driven AMOS-WD06 in an obstacle arena (paper Sect. 7.3).

Writes a video, a figure of the sensors, the preprocessing outputs and the motor signals
(as in Figs. 23-25) and a plot of the trunk path, and prints where they are.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from amos_gym.commands import _args as A


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.formatter_class = argparse.ArgumentDefaultsHelpFormatter
    p.add_argument(
        "--robot", type=A.robot, default="wd06", help=f"robot: {', '.join(A.ROBOT_NAMES)}"
    )
    p.add_argument("--arena", type=A.nonnegative_int, default=0, help="arena seed (>= 0)")
    p.add_argument("--seconds", type=A.seconds, default=40.0, help="simulated seconds")
    p.add_argument("--out", default="out/demo", help="output folder")
    p.add_argument("--params", type=A.controller_file, help="params-v1 JSON or a best.json")
    p.add_argument(
        "--sensor-noise", type=A.nonnegative_float, default=0.0, help="IR and UD noise std (>= 0)"
    )
    p.add_argument("--no-video", action="store_true", help="skip the video")
    p.add_argument("--width", type=A.positive_int, default=320, help="video frame width")
    p.add_argument("--height", type=A.positive_int, default=240, help="video frame height")
    p.add_argument(
        "--frame-every",
        type=A.positive_int,
        default=2,
        help="write every N-th control step as a video frame (1: all 25 per second)",
    )


def _expected_seconds(env, steps: int, video, args: argparse.Namespace) -> float:
    """A quick probe of this machine: one control step and, with a video, one frame."""
    import time

    import numpy as np

    env.reset(seed=0)
    t = time.perf_counter()
    for _ in range(5):
        env.step(np.zeros(env.action_space.shape))
    per_step = (time.perf_counter() - t) / 5
    per_frame = 0.0
    if video is not None:
        env.render()  # the first frame also creates the GL context
        t = time.perf_counter()
        for _ in range(3):
            env.render()
        per_frame = (time.perf_counter() - t) / 3
    return steps * per_step + (steps / args.frame_every) * per_frame * 1.2 + 5.0


def run(args: argparse.Namespace) -> int:
    import gymnasium as gym

    import amos_gym  # noqa: F401
    from amos_gym.contract import CONTROL_DT
    from amos_gym.control import SensorDrivenPolicy
    from amos_gym.figures.plotting import plot_path, plot_sensor_driven, save
    from amos_gym.robots import get_robot
    from amos_gym.rollout import run_episode

    spec = get_robot(args.robot)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    steps = round(args.seconds / CONTROL_DT)
    env = gym.make(
        f"Amos{spec.name.upper()}Obstacles-v0",
        arena_seed=args.arena,
        sensor_noise=args.sensor_noise,
        render_mode=None if args.no_video else "rgb_array",
        width=args.width,
        height=args.height,
        max_episode_steps=steps,
    )
    try:
        policy = SensorDrivenPolicy.from_env(env, params=args.params)
        video = None if args.no_video else out / "demo.mp4"
        print(f"expected run time: about {_expected_seconds(env, steps, video, args):.0f} s")
        trace = run_episode(
            env,
            policy,
            args.arena,
            steps,
            video=video,
            video_every=args.frame_every,
            progress=True,
        )
        footprints = env.unwrapped.arena.footprints()
    finally:
        env.close()
    title = f"{spec.title}, sensor-driven control in arena {args.arena} (compare Figs. 23-25)"
    fig = save(plot_sensor_driven(trace, title=title), out / "demo_signals.png")
    path = save(
        plot_path(trace, f"{spec.title} path, arena {args.arena}", footprints),
        out / "demo_path.png",
    )
    if video:
        print(f"video:   {video}")
    print(f"signals: {fig}")
    print(f"path:    {path}")
    return 0
