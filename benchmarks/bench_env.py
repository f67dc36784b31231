"""Cost of ``env.step`` against the raw physics of the same control step.

For every registered id, in one run on one machine:

- ``env.step`` per second of the bare env (``env.unwrapped``) and of ``gym.make``'s wrapped env;
- the raw time of ``frame_skip`` ``mujoco.mj_step`` calls on the same model, from the same
  states, with the same controls;
- the overhead of ``env.step`` over that raw time, in microseconds (median of the per-step
  differences) and as a ratio;
- the time ``env.step`` spends outside its own ``mj_step`` call (``mujoco.mj_step`` wrapped by
  a timer while the env steps): the env's Python cost without the cache and replay effects
  that the raw comparison also holds;
- the real-time factor (simulated seconds per wall-clock second) of ``env.step``;
- for reference, the same figures of a bare ``MujocoEnv`` subclass on the WD06 scene and of
  Gymnasium's ``Ant-v5`` (``--no-reference`` skips them).

Each step is timed on its own (``time.perf_counter``); a block's figure is the median over its
``--steps`` steps, and the one printed is the median over ``--repeats`` blocks.

Run: ``python benchmarks/bench_env.py [--steps 300] [--repeats 7]``.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium.envs.mujoco import MujocoEnv
from gymnasium.spaces import Box

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.envs import env_ids
from amos_gym.robots import asset_path

REFERENCES = ("amos-bench/BareWD06-v0", "Ant-v5")


class BareEnv(MujocoEnv):
    """Reference: a bare ``MujocoEnv`` subclass on the same scene (qpos, qvel observation)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}  # noqa: RUF012

    def __init__(self, robot: str = "wd06") -> None:
        path = str(asset_path(f"scene_{robot}.xml"))
        MujocoEnv.__init__(self, path, 8, observation_space=None)
        n = self.model.nq + self.model.nv
        self.observation_space = Box(-np.inf, np.inf, (n,), np.float64)

    def step(self, action: np.ndarray) -> tuple:
        self.do_simulation(action, self.frame_skip)
        return self.state_vector(), 0.0, False, False, {}

    def reset_model(self) -> np.ndarray:
        self.set_state(self.init_qpos, self.init_qvel)
        return self.state_vector()


def bench(env_id: str, steps: int, repeats: int, seed: int = 0) -> dict[str, float]:
    """Per-step timings of one id; see the module docstring."""
    wrapped = gym.make(env_id)
    env = wrapped.unwrapped
    env.action_space.seed(seed)
    actions = np.array([env.action_space.sample() for _ in range(steps)])
    model, frame_skip = env.model, env.frame_skip
    raw = mujoco.MjData(model)
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    states = np.empty((steps, mujoco.mj_stateSize(model, kind)))
    ctrls = np.empty((steps, model.nu))
    clock = time.perf_counter
    mj_step = mujoco.mj_step
    inner: list[float] = []

    def timed_mj_step(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
        t = clock()
        mj_step(m, d, nstep=nstep)
        inner.append(clock() - t)

    t_env, t_raw, t_wrapped, overhead, outside = [], [], [], [], []
    for r in range(repeats):
        # Each env.step is timed, then frame_skip raw mj_steps from the state and with the
        # controls of that same step (interleaved, so both see the same machine conditions).
        env.reset(seed=seed + r)
        te = np.empty(steps)
        tr = np.empty(steps)
        tin = np.empty(steps)
        for i in range(steps):
            mujoco.mj_getState(model, env.data, states[i], kind)
            inner.clear()
            mujoco.mj_step = timed_mj_step
            try:
                t0 = clock()
                env.step(actions[i])
                te[i] = clock() - t0
            finally:
                mujoco.mj_step = mj_step
            tin[i] = te[i] - sum(inner)
            ctrls[i] = env.data.ctrl
            mujoco.mj_setState(model, raw, states[i], kind)
            raw.ctrl[:] = ctrls[i]
            t0 = clock()
            mj_step(model, raw, nstep=frame_skip)
            tr[i] = clock() - t0
        # The env as gym.make returns it (TimeLimit, OrderEnforcing, PassiveEnvChecker).
        wrapped.reset(seed=seed + r)
        tw = np.empty(steps)
        for i in range(steps):
            t0 = clock()
            wrapped.step(actions[i])
            tw[i] = clock() - t0
        t_wrapped.append(float(np.median(tw)))
        t_env.append(float(np.median(te)))
        t_raw.append(float(np.median(tr)))
        overhead.append(float(np.median(te - tr)))
        outside.append(float(np.median(tin)))
    wrapped.close()
    te_, tr_, tw_, ov_, out_ = (
        statistics.median(t) for t in (t_env, t_raw, t_wrapped, overhead, outside)
    )
    return {
        "env_step_per_s": 1.0 / te_,
        "wrapped_step_per_s": 1.0 / tw_,
        "raw_us": tr_ * 1e6,
        "env_us": te_ * 1e6,
        "overhead_us": ov_ * 1e6,
        "outside_us": out_ * 1e6,
        "ratio": te_ / tr_,
        "realtime_factor": env.dt / te_,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="control steps per block")
    parser.add_argument("--repeats", type=int, default=7, help="blocks; the median is reported")
    parser.add_argument("--ids", nargs="*", default=None, help="env ids (default: all)")
    parser.add_argument(
        "--no-reference",
        action="store_true",
        help="skip the reference rows (a bare MujocoEnv subclass on the WD06 scene, Ant-v5)",
    )
    args = parser.parse_args()
    ids = args.ids or env_ids()
    if not args.no_reference:
        if REFERENCES[0] not in gym.registry:
            gym.register(REFERENCES[0], entry_point=BareEnv, max_episode_steps=1000)
        ids = [*ids, *REFERENCES]
    print(
        f"mujoco {mujoco.__version__}, gymnasium {gym.__version__}; "
        f"median of {args.repeats} x {args.steps} steps"
    )
    header = (
        f"{'id':24s} {'step/s':>8s} {'wrapped/s':>9s} {'raw us':>8s} {'env us':>8s} "
        f"{'overhead us':>11s} {'outside us':>10s} {'ratio':>6s} {'RTF':>6s}"
    )
    print(header)
    print("-" * len(header))
    print(
        "raw: frame_skip x mj_step from the same states and controls; overhead: median of\n"
        "(env.step - raw) per step; outside: env.step time outside its own mj_step call;\n"
        "ratio: env / raw; RTF: simulated s per wall-clock s; wrapped: gym.make's env."
    )
    for env_id in ids:
        r = bench(env_id, args.steps, args.repeats)
        print(
            f"{env_id:24s} {r['env_step_per_s']:8.0f} {r['wrapped_step_per_s']:9.0f} "
            f"{r['raw_us']:8.1f} {r['env_us']:8.1f} {r['overhead_us']:11.1f} "
            f"{r['outside_us']:10.1f} {r['ratio']:6.3f} {r['realtime_factor']:6.1f}"
        )


if __name__ == "__main__":
    main()
