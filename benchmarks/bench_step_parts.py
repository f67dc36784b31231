"""Where a single env's ``env.step`` spends its time outside the physics, stage by stage.

For each id (default ``AmosWD06-v1`` and ``AmosWD06-v0``) under uniform random actions, in one
run: ``--repeats`` blocks of ``--steps`` steps of ``gym.make``'s env, each stage of
:meth:`amos_gym.envs.core.Rows.step` timed by a wrapper around the functions that make it up
(``time.perf_counter``; each wrapper adds about 0.1-0.3 us, included in its stage):

- ``wrappers``: TimeLimit, OrderEnforcing, PassiveEnvChecker and ``AmosEnv.step`` itself,
  except the stages below (the env's per-step info conversion, ``scalar_info``, is its own);
- ``actuation``: the action check, the servo map and the latency queue;
- ``physics``: ``Physics.step`` except its ``mj_step`` call (writing the controls, the
  divergence checks);
- ``sensing``: the noise-free reading of every group (``Sensing.read_clean``);
- ``task``: the task's hooks (``measure``, ``reward``, ``terminated``, ``info``);
- ``rows``: the rest of ``Rows.step`` (kinematics, the info table, power, the costs, the
  observation);
- ``info``: ``scalar_info``, the batched info as plain Python values;

and, for scale, ``mj_step``: the physics itself. The figures are medians over blocks of the
per-step means. Two references run in the same process: ``floor``, the least a Gymnasium step
with this observation and info costs in Python (check the action, map it, ``mj_step``, one
gather and clip of ``sensordata``, two kernels and an info dict of as many floats as the
env's), from the same states with the same controls, and the raw ``mj_step`` of those steps.

Run: ``python benchmarks/bench_step_parts.py [--steps 300] [--repeats 5] [--ids ...]``.
"""

from __future__ import annotations

import argparse
import functools
import math
import statistics
import time
from collections.abc import Callable
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.envs import base, core, physics

STAGES = ("wrappers", "actuation", "physics", "sensing", "task", "rows", "info", "mj_step")


class Clock:
    """Accumulated seconds per stage, with the stages' nesting subtracted."""

    def __init__(self) -> None:
        self.total: dict[str, float] = dict.fromkeys(STAGES, 0.0)

    def wrap(self, owner: Any, name: str, stage: str) -> Callable[[], None]:
        """Time ``owner.name`` into ``stage``; returns the function that undoes it."""
        original = getattr(owner, name)
        clock, total = time.perf_counter, self.total

        @functools.wraps(original)
        def timed(*args: Any, **kwargs: Any) -> Any:
            t = clock()
            try:
                return original(*args, **kwargs)
            finally:
                total[stage] += clock() - t

        setattr(owner, name, timed)
        return lambda: setattr(owner, name, original)


def floor_step(env: Any) -> Callable[[np.ndarray], tuple]:
    """A minimal Gymnasium step on the env's model and data (see the module docstring)."""
    model, data = env.model, env.data
    rows = env.rows
    act = rows.index.act_ids
    half, mid = env.robot.act_half, env.robot.act_mid
    n_obs = rows.sensing.n
    idx = np.arange(n_obs) % model.nsensordata
    scale, offset = np.ones(n_obs), np.zeros(n_obs)
    low, high = np.full(n_obs, -1.0), np.full(n_obs, 1.0)
    keys = [f"k{i}" for i in range(26)]
    frame_skip = env.frame_skip
    qadr = rows.index.qadr

    def step(action: np.ndarray) -> tuple:
        a = np.asarray(action, dtype=np.float64)
        if not math.isfinite(np.add.reduce(a)):
            raise ValueError("action contains NaN or inf")
        data.ctrl[act] = np.minimum(np.maximum(a, -1.0), 1.0) * half + mid
        mujoco.mj_step(model, data, nstep=frame_skip)
        x, y, _, qw, qx, qy, qz = data.qpos[qadr : qadr + 7].tolist()
        obs = np.minimum(np.maximum(data.sensordata.take(idx) * scale + offset, low), high)
        yaw = math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        k_lin = float(np.exp(-400.0 * (x - 0.06) ** 2))
        k_yaw = float(np.exp(-8.0 * yaw * yaw))
        info = dict(zip(keys, [x, y, yaw, k_lin, k_yaw] * 6, strict=False))
        return obs.copy(), k_lin + 0.5 * k_yaw, False, False, info

    return step


def bench(env_id: str, steps: int, repeats: int, seed: int = 0) -> dict[str, float]:
    wrapped = gym.make(env_id)
    env = wrapped.unwrapped
    model = env.model
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    states = np.empty((steps, mujoco.mj_stateSize(model, kind)))
    actions = np.empty((steps, env.action_space.shape[0]))
    clock = Clock()
    scenario = type(env.rows.scenario)
    undo = [
        clock.wrap(env.rows.actuation, "check", "actuation"),
        clock.wrap(env.rows.actuation, "targets", "actuation"),
        clock.wrap(env.rows.delay, "push", "actuation"),
        clock.wrap(env.rows.sensing, "read_clean", "sensing"),
        clock.wrap(base, "scalar_info", "info"),
        clock.wrap(mujoco, "mj_step", "mj_step"),
    ]
    undo += [clock.wrap(scenario, n, "task") for n in ("measure", "reward", "terminated", "info")]
    physics_step = physics.Physics.step
    undo.append(clock.wrap(physics.Physics, "step", "physics"))
    rows_step = core.Rows.step
    undo.append(clock.wrap(core.Rows, "step", "rows"))
    blocks: dict[str, list[float]] = {k: [] for k in (*STAGES, "env", "raw", "floor")}
    perf = time.perf_counter
    try:
        for r in range(repeats):
            rng = np.random.default_rng(seed + r)
            wrapped.reset(seed=seed + r)
            before = dict(clock.total)
            total = 0.0
            for i in range(steps):
                a = rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
                mujoco.mj_getState(model, env.data, states[i], kind)
                actions[i] = a
                t0 = perf()
                _, _, terminated, truncated, _ = wrapped.step(a)
                total += perf() - t0
                if terminated or truncated:
                    wrapped.reset(seed=seed + r + 1000 * (i + 1))
            spent = {k: (clock.total[k] - before[k]) / steps for k in STAGES}
            # nesting: physics holds mj_step, rows holds all but wrappers and info
            spent["physics"] -= spent["mj_step"]
            spent["rows"] -= sum(spent[k] for k in ("actuation", "physics", "mj_step"))
            spent["rows"] -= spent["sensing"] + spent["task"]
            spent["wrappers"] = total / steps - sum(spent[k] for k in STAGES if k != "wrappers")
            for k in STAGES:
                blocks[k].append(spent[k])
            blocks["env"].append(total / steps)
            # the references, from the same states with the same actions
            for name, fn in (("floor", floor_step(env)), ("raw", None)):
                t = 0.0
                for i in range(steps):
                    mujoco.mj_setState(model, env.data, states[i], kind)
                    if fn is None:
                        env.data.ctrl[env.rows.index.act_ids] = env.robot.activation_to_target(
                            actions[i]
                        )
                        t0 = perf()
                        for _ in range(env.frame_skip):
                            mujoco.mj_step(model, env.data)
                        t += perf() - t0
                    else:
                        t0 = perf()
                        fn(actions[i])
                        t += perf() - t0
                blocks[name].append(t / steps)
            wrapped.reset(seed=seed)
    finally:
        for u in reversed(undo):
            u()
        assert physics.Physics.step is physics_step and core.Rows.step is rows_step
    wrapped.close()
    return {k: statistics.median(v) * 1e6 for k, v in blocks.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--ids", nargs="*", default=["AmosWD06-v1", "AmosWD06-v0"])
    args = parser.parse_args()
    cols = ("env", "raw", "floor", *STAGES)
    print(f"us per step, median of {args.repeats} blocks x {args.steps} random-action steps")
    print(f"{'id':<22}" + "".join(f"{c:>10}" for c in cols) + f"{'ratio':>8}{'floor r':>8}")
    for env_id in args.ids:
        m = bench(env_id, args.steps, args.repeats)
        # the env's ratio against the raw physics, and the floor's
        line = f"{env_id:<22}" + "".join(f"{m[c]:>10.1f}" for c in cols)
        print(line + f"{m['env'] / m['raw']:>8.2f}{m['floor'] / m['raw']:>8.2f}")


if __name__ == "__main__":
    main()
