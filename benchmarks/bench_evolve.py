"""Throughput of the evolution toolkit against ``evaluate`` alone, in one sitting.

One fixed small configuration: CMA-ES on the ``cpg`` group of AMOS-WD06 forward walking,
population 16, one episode seed of 4 s (100 control steps), chunks of 8 candidates. For each
setting, the median over ``--repeats`` generations (after one warm-up generation) of:

- evaluations (episodes) and environment steps per second of one generation of the toolkit
  (ask, evaluate through the backend, tell, the held-out episode of the generation's best) on
  the process backend with 1 and 2 workers, and on Ray with 1 and 2 workers (``--no-ray``
  skips it), each worker's ``evaluate`` on one thread;
- the same for ``evaluate`` called directly on the same 16 + 1 episodes, on 1 and 2 threads,
  so that the backend's overhead shows.

Targets (the evolution issue): 2 workers at least 1.8x one worker; the toolkit's overhead at
most 10 % over ``evaluate`` alone with as many threads as workers.

Run: ``python benchmarks/bench_evolve.py [--repeats 5] [--no-ray]``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from amos_gym.neural import ParameterSet
from amos_gym.rollout import evaluate
from evolve.backends import ProcessBackend, RayBackend
from evolve.config import resolve
from evolve.run import Run, make_task

CONFIG = {
    "name": "bench",
    "generations": 1000,
    "task": {"env_id": "AmosWD06-v1", "seconds": 4.0, "controller": "forward"},
    "search": {"params": ["cpg"]},
    "strategy": {"name": "cmaes", "popsize": 16, "sigma0": 0.1},
    "evaluation": {"seeds": [0], "heldout_seeds": [1000], "chunk_size": 8},
}


def toolkit(backend, repeats: int) -> tuple[float, float]:
    """(evaluations / s, env steps / s): medians over generations."""
    with tempfile.TemporaryDirectory() as d:
        run = Run.create(resolve(CONFIG), Path(d) / "run", backend)
        run.step()  # warm-up: workers start, imports
        evals, steps = [], []
        for _ in range(repeats):
            e0, s0, t = run.evaluations, run.env_steps, time.perf_counter()
            run.step()
            dt = time.perf_counter() - t
            evals.append((run.evaluations - e0 + 1) / dt)  # + the held-out episode
            steps.append((run.env_steps - s0) / dt)
        backend.close()
    return statistics.median(evals), statistics.median(steps)


def direct(threads: int, repeats: int) -> tuple[float, float]:
    task = make_task(resolve(CONFIG), ParameterSet())
    pop = [ParameterSet()] * 17
    evaluate(task, pop, [0], threads=threads)
    evals, steps = [], []
    for _ in range(repeats):
        ev = evaluate(task, pop, [0], threads=threads)
        evals.append(17 / ev.wall_time)
        steps.append(ev.env_steps / ev.wall_time)
    return statistics.median(evals), statistics.median(steps)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--no-ray", action="store_true")
    args = ap.parse_args()
    r = {
        "evaluate, 1 thread": direct(1, args.repeats),
        "evaluate, 2 threads": direct(2, args.repeats),
        "process backend, 1 worker": toolkit(ProcessBackend(1), args.repeats),
        "process backend, 2 workers": toolkit(ProcessBackend(2), args.repeats),
    }
    if not args.no_ray:
        try:
            import ray

            for w in (1, 2):
                r[f"ray backend, {w} worker{'s' if w > 1 else ''}"] = toolkit(
                    RayBackend(w), args.repeats
                )
                ray.shutdown()
        except (ImportError, RuntimeError) as e:
            print(f"(ray skipped: {e})")
    print(f"population 16 x 1 seed x 100 steps; medians of {args.repeats} generations")
    print(f"{'setting':32s} {'evals/s':>9s} {'env steps/s':>12s}")
    for k, (e, s) in r.items():
        print(f"{k:32s} {e:9.1f} {s:12.0f}")
    p1, p2 = r["process backend, 1 worker"][1], r["process backend, 2 workers"][1]
    d1, d2 = r["evaluate, 1 thread"][1], r["evaluate, 2 threads"][1]
    checks = [
        ("process: 2 workers / 1 worker", p2 / p1, 1.8, ">="),
        ("overhead, 1 worker vs evaluate 1 thread", d1 / p1 - 1, 0.10, "<="),
        ("overhead, 2 workers vs evaluate 2 threads", d2 / p2 - 1, 0.10, "<="),
    ]
    if "ray backend, 2 workers" in r:
        ray1, ray2 = r["ray backend, 1 worker"][1], r["ray backend, 2 workers"][1]
        checks.append(("ray: 2 workers / 1 worker", ray2 / ray1, 1.8, ">="))
        checks.append(("ray overhead, 1 worker vs evaluate 1 thread", d1 / ray1 - 1, 0.10, "<="))
    for label, value, target, op in checks:
        ok = value >= target if op == ">=" else value <= target
        print(f"{label:44s} {value:6.2f}  (target {op} {target}: {'met' if ok else 'NOT met'})")


if __name__ == "__main__":
    main()
