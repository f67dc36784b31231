"""Throughput of the evaluation floor against raw physics and against Gymnasium's vector envs.

For WD06 walking (``AmosWD06-v1``, the locomotion controller) and the obstacle task
(``AmosWD06Obstacles-v0``, the sensor-driven controller, IR noise 0.05), in one run on one
machine, B = 64 candidates x 1 seed:

- control steps per second of :func:`amos_gym.rollout.evaluate` with 1 and 2 threads;
- the raw physics rate of the same steps: ``mj_step(nstep=frame_skip)`` from states recorded
  during an evaluation, replayed with their controls on one core (``mj_setState`` included),
  once on a single ``MjData`` (it stays in the CPU caches) and once on 64 ``MjData`` in the
  evaluation's order (the evaluation's own memory traffic);
- a plain loop of ``env.step`` on one env (the paper's policy in the loop);
- ``gym.make_vec(..., vectorization_mode="async")`` with 2 and 8 envs (random actions);
- the batched vector env (``gym.make_vec``) with 8 and 64 envs on 2 threads (random actions).

Each figure is the best of ``--repeats`` runs (this VM's timings vary). The targets printed at
the end are those of the evaluation-floor issue.

Run: ``python benchmarks/bench_evaluate.py [--seconds 4] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import platform
import threading
import time

import gymnasium as gym
import mujoco
import numpy as np

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.envs.core import Rows
from amos_gym.neural import ParameterSet
from amos_gym.rollout import Task, evaluate
from amos_gym.rollout.evaluate import make_policy, steps_of

B = 64
TASKS = {
    "walking": Task("AmosWD06-v1", seconds=4.0, controller="forward"),
    "obstacles": Task("AmosWD06Obstacles-v0", seconds=4.0, env_kwargs={"sensor_noise": 0.05}),
}


def population(n: int) -> list[ParameterSet]:
    ps = ParameterSet()
    lo, hi = ps.bounds(["cpg"])
    rng = np.random.default_rng(0)
    x = np.clip(ps.to_vector(["cpg"]) + 0.03 * (hi - lo) * rng.standard_normal((n, 10)), lo, hi)
    return [ps.from_vector(v, ["cpg"]) for v in x]


def best(fn, repeats: int) -> float:
    """Best (largest) rate of ``repeats`` calls of ``fn`` (which returns a rate)."""
    return max(fn() for _ in range(repeats))


def evaluate_rate(task: Task, threads: int) -> float:
    ev = evaluate(task, population(B), seeds=[0], threads=threads)
    return ev.env_steps / ev.wall_time


def raw_rates(task: Task) -> tuple[float, float, float]:
    """Replay the physics of a recorded evaluation on one core: (on one MjData, on the B rows'
    own MjData in the evaluation's order, on two threads over those MjData). One MjData stays
    in the CPU caches; B of them do not, as in the evaluation itself."""
    rows = Rows(task.scenario(), B, threads=2)
    values = np.stack([p.values for p in population(B)])
    policy = make_policy(task, rows, values, None)
    idx = np.arange(B)
    obs, _ = rows.reset(idx, [np.random.default_rng(i) for i in range(B)])
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    size = mujoco.mj_stateSize(rows.model, spec)
    states, ctrls = [], []
    for _ in range(steps_of(task.seconds, rows.dt)):
        for d in rows.datas:
            s = np.empty(size)
            mujoco.mj_getState(rows.model, d, s, spec)
            states.append(s)
        act, _ = policy.predict(obs)
        obs, *_ = rows.step(idx, act)
        ctrls.extend(d.ctrl.copy() for d in rows.datas)
    rows.close()
    m, n = rows.model, task.scenario().frame_skip
    out = []
    for datas in ([mujoco.MjData(m)] * B, [mujoco.MjData(m) for _ in range(B)]):
        t = time.perf_counter()
        for i, (s, c) in enumerate(zip(states, ctrls, strict=True)):
            d = datas[i % B]
            mujoco.mj_setState(m, d, s, spec)
            d.ctrl[:] = c
            mujoco.mj_step(m, d, nstep=n)
        out.append(len(states) / (time.perf_counter() - t))
    # The physics ceiling of two threads: each replays half of the rows on their own MjData.
    datas = [mujoco.MjData(m) for _ in range(B)]

    def half(rows: range) -> None:
        for i, (s, c) in enumerate(zip(states, ctrls, strict=True)):
            if i % B in rows:
                d = datas[i % B]
                mujoco.mj_setState(m, d, s, spec)
                d.ctrl[:] = c
                mujoco.mj_step(m, d, nstep=n)

    threads = [threading.Thread(target=half, args=(r,)) for r in (range(B // 2), range(B // 2, B))]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    out.append(len(states) / (time.perf_counter() - t))
    return out[0], out[1], out[2]


def raw_batch_rate(task: Task, threads: int) -> float:
    """The raw physics of an evaluation's own steps on ``threads`` native threads: the rows of
    an evaluation (B = 64 x 1 seed) on a ``mujoco.batch.Batch`` with ``nthread=threads``, reset
    as :func:`evaluate` resets them, then only ``Batch.step`` of the rows that were live at each
    step with the controls the evaluation applied (recorded in a first pass on the same rows;
    the reset is deterministic, so the replay is the same trajectory). No per-row Python runs in
    the timed region: the ceiling of :func:`evaluate` on that many threads."""
    values = np.stack([p.values for p in population(B)])
    rows = Rows(task.scenario(), B, threads=threads)
    physics = rows.physics
    policy = make_policy(task, rows, values, None)
    steps = steps_of(task.seconds, rows.dt)

    def reset() -> np.ndarray:
        obs, _ = rows.reset(np.arange(B), [gym.utils.seeding.np_random(0)[0] for _ in range(B)])
        policy.reset()
        return obs

    obs, live, record = reset(), np.arange(B), []
    for _ in range(steps):
        act, _ = policy.predict(obs, deterministic=True)
        step_obs, _, terminated, truncated, _ = rows.step(live, act[live])
        record.append((live.copy(), physics._ctrl[live].copy()))
        obs[live] = step_obs
        live = live[~(terminated | truncated | (rows.steps[live] >= steps))]
        if not len(live):
            break
    reset()
    batch, ctrl, n = physics.batch, physics._ctrl, physics.frame_skip
    t = time.perf_counter()
    for ids, c in record:
        ctrl[ids] = c
        batch.step(None if len(ids) == B else ids, n)
    dt = time.perf_counter() - t
    rows.close()
    return sum(len(ids) for ids, _ in record) / dt


def interleaved_ratios(task: Task, runs: int) -> dict[str, list[float]]:
    """``runs`` rounds of evaluate and its raw batch physics, on 1 and then 2 threads, one after
    the other in each round (the second vCPU's speed varies from minute to minute): the rates
    and the ratios of each round."""
    out: dict[str, list[float]] = {
        k: [] for k in ("evaluate_1", "raw_1", "evaluate_2", "raw_2", "ratio_1", "ratio_2")
    }
    for _ in range(runs):
        for threads in (1, 2):
            ev, raw = evaluate_rate(task, threads), raw_batch_rate(task, threads)
            out[f"evaluate_{threads}"].append(ev)
            out[f"raw_{threads}"].append(raw)
            out[f"ratio_{threads}"].append(ev / raw)
    return out


def env_loop_rate(task: Task) -> float:
    env = task.make_env()
    if task.controller == "sensor":
        policy = SensorDrivenPolicy.from_env(env)
    else:
        policy = LocomotionPolicy(env.unwrapped.robot.name, pattern=task.controller)
    obs, _ = env.reset(seed=0)
    n = 0
    t = time.perf_counter()
    for _ in range(task.steps):
        a, _ = policy.predict(obs)
        obs, _, term, trunc, _ = env.step(a)
        n += 1
        if term or trunc:
            break
    rate = n / (time.perf_counter() - t)
    env.close()
    return rate


def vector_rate(task: Task, n: int, mode: str | None, steps: int = 100) -> float:
    kw = dict(task.env_kwargs)
    if mode is None:
        env = gym.make_vec(task.env_id, num_envs=n, threads=2, **kw)
    else:
        env = gym.make_vec(task.env_id, num_envs=n, vectorization_mode=mode, **kw)
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    acts = rng.uniform(-1, 1, (steps, *env.action_space.shape)).astype(np.float32)
    env.step(acts[0])
    t = time.perf_counter()
    for a in acts:
        env.step(a)
    rate = steps * n / (time.perf_counter() - t)
    env.close()
    return rate


def measure(task: Task, repeats: int) -> dict[str, float]:
    """Every figure of one task (control steps per second)."""
    raw = [raw_rates(task) for _ in range(repeats)]
    return {
        "raw physics, 1 core, 1 MjData": max(r[0] for r in raw),
        "raw physics, 1 core, 64 MjData": max(r[1] for r in raw),
        "raw physics, 2 threads, 64 MjData": max(r[2] for r in raw),
        "evaluate, 1 thread": best(lambda: evaluate_rate(task, 1), repeats),
        "evaluate, 2 threads": best(lambda: evaluate_rate(task, 2), repeats),
        "env.step loop, 1 env": best(lambda: env_loop_rate(task), repeats),
        "async vector env, 2 envs": best(lambda: vector_rate(task, 2, "async"), repeats),
        "async vector env, 8 envs": best(lambda: vector_rate(task, 8, "async"), repeats),
        "AmosVectorEnv, 8 envs, 2 threads": best(lambda: vector_rate(task, 8, None), repeats),
        "AmosVectorEnv, 64 envs, 2 threads": best(lambda: vector_rate(task, 64, None), repeats),
    }


def script_cost(env_id: str, n: int = 64, steps: int = 100) -> dict[str, float]:
    """Microseconds per row and step of the task's per-row Python (script and reward, which
    loop over rows) against the physics of the same rows (one thread)."""
    task = Task(env_id, steps * 0.04, controller="sensor", env_kwargs={"sensor_noise": 0.05})
    rows = Rows(task.scenario(), n, threads=1)
    sc, ph = rows.scenario, rows.physics
    spent = {"script": 0.0, "reward": 0.0, "physics": 0.0}

    def timed(key: str, fn):
        def wrapper(*a, **k):
            t = time.perf_counter()
            out = fn(*a, **k)
            spent[key] += time.perf_counter() - t
            return out

        return wrapper

    sc.pre_step = timed("script", sc.pre_step)
    sc.reward = timed("reward", sc.reward)
    ph.step = timed("physics", ph.step)
    values = np.stack([p.values for p in population(n)])
    policy = make_policy(task, rows, values, None)
    idx = np.arange(n)
    obs, _ = rows.reset(idx, [np.random.default_rng(i) for i in range(n)])
    for _ in range(steps):
        act, _ = policy.predict(obs)
        obs, *_ = rows.step(idx, act)
    rows.close()
    return {k: 1e6 * v / (n * steps) for k, v in spent.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=4.0, help="episode length (s)")
    ap.add_argument("--repeats", type=int, default=3, help="runs per figure (best is kept)")
    ap.add_argument("--scripts-only", action="store_true", help="only the task-script costs")
    args = ap.parse_args()
    print(
        f"{platform.processor() or platform.machine()}, {platform.python_version()}, "
        f"mujoco {mujoco.__version__}, gymnasium {gym.__version__}; B = {B} x 1 seed, "
        f"best of {args.repeats}; control steps per second"
    )
    for name, t in TASKS.items() if not args.scripts_only else ():
        task = Task(t.env_id, args.seconds, t.controller, t.objective, t.env_kwargs)
        r = measure(task, args.repeats)
        print(f"\n{name} ({task.env_id}, controller {task.controller!r})")
        for k, v in r.items():
            print(f"  {k:36s} {v:9.0f}")
        raw, raw_b = r["raw physics, 1 core, 1 MjData"], r["raw physics, 1 core, 64 MjData"]
        ev1, ev2 = r["evaluate, 1 thread"], r["evaluate, 2 threads"]
        vec8, async8 = r["AmosVectorEnv, 8 envs, 2 threads"], r["async vector env, 8 envs"]
        raw2 = r["raw physics, 2 threads, 64 MjData"]
        checks = [
            ("raw physics 2 threads / (2 x raw, 64 MjData)", raw2 / (2 * raw_b), 0.8, ">="),
            ("evaluate 2 threads / raw physics 2 threads", ev2 / raw2, 0.8, ">="),
            ("evaluate 2 threads / (2 x raw, 1 MjData)", ev2 / (2 * raw), 0.8, ">="),
            ("evaluate 2 threads / (2 x raw, 64 MjData)", ev2 / (2 * raw_b), 0.8, ">="),
            ("evaluate 2 threads / env.step loop", ev2 / r["env.step loop, 1 env"], 2.0, ">="),
            ("evaluate 1 thread cost / raw cost, 1 MjData", raw / ev1, 1.15, "<="),
            ("evaluate 1 thread cost / raw cost, 64 MjData", raw_b / ev1, 1.15, "<="),
            ("AmosVectorEnv 8 / async 8", vec8 / async8, 2.0, ">="),
        ]
        for label, value, target, op in checks:
            ok = value >= target if op == ">=" else value <= target
            print(
                f"  {label:44s} {value:6.2f}  (target {op} {target}: {'met' if ok else 'NOT met'})"
            )

    print("\nper-row task scripts (loops over rows), us per row and step, 64 rows, 1 thread")
    for env_id in ("AmosWD06-v1", "AmosWD06Obstacles-v0", "AmosWD06Escape-v0", "AmosWD06Reflex-v0"):
        c = script_cost(env_id)
        share = (c["script"] + c["reward"]) / c["physics"]
        print(
            f"  {env_id:24s} script {c['script']:5.1f}  reward {c['reward']:5.1f}  "
            f"physics {c['physics']:6.1f}  ({share:.1%} of the physics)"
        )


if __name__ == "__main__":
    main()
