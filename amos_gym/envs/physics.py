"""Batched physics: every row's own ``MjData`` stepped in one call, on a persistent thread pool.

``mujoco.mj_step`` releases the GIL, so threads over contiguous chunks of rows run the physics
in parallel. Each row's ``MjData`` persists between calls (warm start, contacts, time), so a row
steps exactly as a single env does, whatever its neighbours and whatever the thread count.
After its steps a row's raw outputs are copied into shared buffers (sensordata, root pose,
qvel norm, actuator force and velocity, instability warnings) for the batched code.
"""

from __future__ import annotations

import itertools
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import mujoco
import numpy as np

_WARN = [
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQACC),
]


def default_threads() -> int:
    """Threads used when none are asked for: the CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


class Physics:
    """Steps the ``MjData`` rows of one model (see the module docstring)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        datas: list[mujoco.MjData],
        qadr: int,
        act_ids: np.ndarray,
        frame_skip: int,
        threads: int = 1,
    ) -> None:
        self.model = model
        self.datas = datas
        self.frame_skip = int(frame_skip)
        self._qadr = int(qadr)
        ids = np.asarray(act_ids, dtype=np.intp)
        contiguous = np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids)))
        self._act: Any = slice(int(ids[0]), int(ids[0]) + len(ids)) if contiguous else ids
        n = len(datas)
        self.sensordata = np.zeros((n, model.nsensordata))
        self.root = np.zeros((n, 7))  # x, y, z, qw, qx, qy, qz
        self.qvel2 = np.zeros(n)  # squared norm of qvel
        self.force = np.zeros((n, model.nu))
        self.velocity = np.zeros((n, model.nu))
        self.unstable = np.zeros(n, dtype=bool)  # MuJoCo reported a bad qpos / qvel / qacc
        self.threads = max(1, int(threads))
        self._pool = ThreadPoolExecutor(self.threads) if self.threads > 1 else None

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None

    def __del__(self) -> None:  # pragma: no cover (interpreter shutdown)
        pool = getattr(self, "_pool", None)
        if pool is not None:
            pool.shutdown(wait=False)

    def capture(self, rows: np.ndarray) -> None:
        """Copy the current raw outputs of ``rows`` into the buffers (after a reset)."""
        for row in rows.tolist():
            self._capture(row, self.datas[row])

    def _capture(self, row: int, d: mujoco.MjData) -> None:
        self.sensordata[row] = d.sensordata
        a = self._qadr
        self.root[row] = d.qpos[a : a + 7]
        qv = d.qvel
        self.qvel2[row] = qv @ qv
        self.force[row] = d.actuator_force
        self.velocity[row] = d.actuator_velocity
        counts = d.warning.number
        bad = bool(counts[_WARN[0]] or counts[_WARN[1]] or counts[_WARN[2]])
        if bad:
            for i in _WARN:  # cleared once reported
                d.warning[i].number = 0
        self.unstable[row] = bad

    def _run(self, rows: list[int], ctrl: np.ndarray, start: int) -> None:
        m, n, act = self.model, self.frame_skip, self._act
        for i, row in enumerate(rows, start):
            d = self.datas[row]
            d.ctrl[act] = ctrl[i]
            mujoco.mj_step(m, d, nstep=n)
            self._capture(row, d)

    def step(self, rows: np.ndarray, ctrl: np.ndarray) -> None:
        """Write ``ctrl`` (len(rows), n_act) into the rows' servos and step each ``frame_skip``
        times; the buffers then hold the new raw outputs of those rows."""
        rl = rows.tolist()
        if self._pool is None or len(rl) < 2:
            self._run(rl, ctrl, 0)
            return
        k = min(self.threads, len(rl))
        bounds = np.linspace(0, len(rl), k + 1).astype(int).tolist()
        futures = [
            self._pool.submit(self._run, rl[a:b], ctrl, a) for a, b in itertools.pairwise(bounds)
        ]
        for f in futures:
            f.result()
