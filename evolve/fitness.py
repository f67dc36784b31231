"""Fitness of a generation through :func:`amos_gym.rollout.evaluate`, in fixed chunks.

Candidates (ParameterSets, or Networks for structure evolution) are cut into chunks of
``chunk_size`` in their order (Networks first grouped by topology, since one ``evaluate`` call
runs one topology); each chunk is one job for the backend. A candidate's numbers never depend on
its chunk neighbours (the evaluation floor's invariant), so the result is the same on every
backend and with any number of workers. The fitness is the task's objective averaged over the
episode seeds; no survival bonus is added unless the objective asks for one.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from amos_gym.neural import Network, ParameterSet
from amos_gym.rollout import Task, evaluate


@dataclass(frozen=True)
class Job:
    task: Task
    population: tuple[Any, ...]  # ParameterSets or Networks of one topology
    seeds: tuple[int, ...]
    threads: int


def run_job(job: Job) -> tuple[np.ndarray, dict[str, np.ndarray], int]:
    """(fitness (n,), metrics name -> (n, S), env steps) of one chunk (runs in a worker)."""
    ev = evaluate(job.task, list(job.population), job.seeds, threads=job.threads)
    return ev.fitness, ev.metrics, ev.env_steps


def topology_groups(pop: Sequence[Any]) -> list[list[int]]:
    """Indices of the candidates, grouped by network topology (one group for ParameterSets)."""
    if not pop or not isinstance(pop[0], Network):
        return [list(range(len(pop)))]
    from evolve.ens3 import group_by_topology

    return group_by_topology(list(pop))


@dataclass
class Result:
    fitness: np.ndarray  # (n,)
    metrics: dict[str, np.ndarray]  # name -> (n, S)
    env_steps: int


class Fitness:
    """Evaluates populations on fixed seeds through a backend. With several tasks (one
    parameter set for several robots), the fitness is the mean of the tasks' fitness and the
    metrics are those of the first task."""

    def __init__(
        self, task: Task | Sequence[Task], backend: Any, chunk_size: int = 4, threads: int = 1
    ) -> None:
        self.tasks = [task] if isinstance(task, Task) else list(task)
        self.backend = backend
        self.chunk_size = int(chunk_size)
        self.threads = int(threads)

    def __call__(self, pop: Sequence[ParameterSet | Network], seeds: Sequence[int]) -> Result:
        seeds = tuple(int(s) for s in seeds)
        chunks = []
        for group in topology_groups(pop):
            for a in range(0, len(group), self.chunk_size):
                chunks.append(group[a : a + self.chunk_size])
        jobs = [
            Job(task, tuple(pop[i] for i in c), seeds, self.threads)
            for task in self.tasks
            for c in chunks
        ]
        results = self.backend.map(run_job, jobs)
        n = len(pop)
        fitness = np.zeros((len(self.tasks), n))
        metrics: dict[str, np.ndarray] = {}
        steps = 0
        for j, (f, m, s) in enumerate(results):
            t, c = divmod(j, len(chunks))
            fitness[t, chunks[c]] = f
            if t == 0:
                for k, v in m.items():
                    metrics.setdefault(k, np.zeros((n, len(seeds))))[chunks[c]] = v
            steps += s
        return Result(fitness.mean(axis=0), metrics, steps)
