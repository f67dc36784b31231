"""Where the chunks of a generation are evaluated: in this process, a local pool, or Ray.

A backend maps a picklable function over a list of jobs (fixed chunks of candidates) and returns
the results in job order, so the numbers never depend on the backend or the worker count. A job
that raises, or whose worker dies, is run again (up to ``retries`` times) and the event is logged
in ``events``; only a job that keeps failing fails the generation.

- ``serial``: in this process;
- ``process``: a ``concurrent.futures.ProcessPoolExecutor`` (``forkserver`` start), rebuilt
  when a worker dies;
- ``ray``: ``ray.init()`` locally or ``ray.init(address=...)`` for a cluster, with the
  dashboard off; needs the ``ray`` extra (``pip install -e .[ray]``).
"""

from __future__ import annotations

import multiprocessing as mp
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from typing import Any


class Backend:
    name = "serial"

    def __init__(self, workers: int = 1, retries: int = 2) -> None:
        self.workers = max(1, int(workers))
        self.retries = int(retries)
        self.events: list[str] = []

    def map(self, fn: Callable[[Any], Any], jobs: Sequence[Any]) -> list[Any]:
        out = []
        for i, job in enumerate(jobs):
            for attempt in range(self.retries + 1):
                try:
                    out.append(fn(job))
                    break
                except Exception as e:
                    self.events.append(f"job {i} attempt {attempt + 1} raised {e!r}")
                    if attempt == self.retries:
                        raise
        return out

    def close(self) -> None:
        pass


class ProcessBackend(Backend):
    name = "process"

    def __init__(self, workers: int = 2, retries: int = 2) -> None:
        super().__init__(workers, retries)
        self._pool: ProcessPoolExecutor | None = None

    def _executor(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = mp.get_context("forkserver")
            self._pool = ProcessPoolExecutor(self.workers, mp_context=ctx)
        return self._pool

    def map(self, fn: Callable[[Any], Any], jobs: Sequence[Any]) -> list[Any]:
        results: dict[int, Any] = {}
        tries = dict.fromkeys(range(len(jobs)), 0)
        todo = list(range(len(jobs)))
        while todo:
            pool = self._executor()
            futures = {i: pool.submit(fn, jobs[i]) for i in todo}
            failed, broken = [], False
            for i, f in futures.items():
                try:
                    results[i] = f.result()
                except BrokenProcessPool:
                    broken = True
                    failed.append(i)
                    self.events.append(f"job {i}: a worker died; retrying")
                except Exception as e:
                    failed.append(i)
                    self.events.append(f"job {i} raised {e!r}; retrying")
            if broken:
                self._pool.shutdown(wait=False, cancel_futures=True)
                self._pool = None
            for i in failed:
                tries[i] += 1
                if tries[i] > self.retries:
                    raise RuntimeError(f"job {i} failed {tries[i]} times: {self.events[-1]}")
            todo = failed
        return [results[i] for i in range(len(jobs))]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None


class RayBackend(Backend):
    name = "ray"

    def __init__(self, workers: int = 2, retries: int = 2, address: str | None = None) -> None:
        super().__init__(workers, retries)
        try:
            import ray
        except ModuleNotFoundError:
            raise RuntimeError(
                "backend 'ray' needs Ray: pip install -e '.[ray]' (or pip install 'ray[default]')"
            ) from None
        self.ray = ray
        if not ray.is_initialized():
            if address:
                ray.init(address=address, include_dashboard=False, log_to_driver=False)
            else:
                ray.init(num_cpus=self.workers, include_dashboard=False, log_to_driver=False)
        self._remote: dict[Callable, Any] = {}

    def map(self, fn: Callable[[Any], Any], jobs: Sequence[Any]) -> list[Any]:
        if fn not in self._remote:
            self._remote[fn] = self.ray.remote(max_retries=self.retries, retry_exceptions=True)(fn)
        refs = [self._remote[fn].remote(job) for job in jobs]
        return self.ray.get(refs)

    def close(self) -> None:
        pass  # the Ray session outlives one run (ray.shutdown() ends it)


def make_backend(name: str, workers: int = 1, retries: int = 2, address: str | None = None):
    if name == "serial":
        return Backend(workers, retries)
    if name == "process":
        return ProcessBackend(workers, retries)
    if name == "ray":
        return RayBackend(workers, retries, address)
    raise ValueError(f"backend.name: must be serial, process or ray, got {name!r}")
