"""Batched physics: R rows of one model stepped in one call, on MuJoCo's own batch API.

Two backends behind one interface (``sensordata``, ``root``, ``qvel2``, ``force``, ``velocity``
and ``unstable`` buffers, :meth:`Physics.capture`, :meth:`Physics.step`, the row access of
:meth:`Physics.field`, :meth:`Physics.open` / :meth:`Physics.commit`, the resets):

- **live data** (:class:`Physics` built on a list of ``MjData``): every row is its own live
  ``MjData``, stepped by ``mujoco.mj_step`` in a Python loop on the caller's thread. The single
  env (``AmosEnv``: R = 1, ``env.unwrapped.data``) and any ``Rows`` given ``datas=`` or of one
  row use it, so that ``env.unwrapped.data`` stays the live ``MjData`` that users, renderers,
  tests and experiments read and write (mocap bodies, ``mj_forward``) between steps.
- **batch** (:meth:`Physics.batched`): a persistent ``mujoco.batch.Batch`` (one ``MjData`` per
  simulation, kept between calls: warm start, contacts, time) stepped on ``threads`` native
  threads with the GIL released (``nthread``). ``Rows`` of more than one row without
  ``datas=`` (the vector env, :func:`amos_gym.rollout.evaluate`) use it. The buffers are the
  batch's bound arrays (``sensordata``, ``actuator_force``, ``actuator_velocity`` refreshed
  after every call on a row; ``root`` a view of the state's ``qpos``); there is no live
  ``MjData`` per row: :meth:`field` gives the row's slice of a bound array (state fields are
  writable views: ``mocap_pos``, ``qpos``, ...), :meth:`open` a copy of the row's whole
  ``MjData`` (contacts; one scratch ``MjData``, reused) that :meth:`commit` writes back
  (``qpos``, ``qvel``, then ``forward``).

Both give the same bits: the batch runs ``mj_step`` on each simulation's own ``MjData`` exactly
as the loop does, whatever its neighbours and whatever the thread count
(``benchmarks/bench_batch.py`` checks it, and ``tests/envs/test_physics_batch.py`` checks whole
episodes of every task against the live-data backend).

Divergence: MuJoCo's own warnings (bad qpos, qvel, qacc; it then resets the row), read from
``MjData.warning`` in the live-data backend and from ``Batch.warning`` (the per-simulation
warning counters, ``(nsim, mjNWARNING, 2)``) in the batch one, cleared once reported; a row
whose call raised (``mujoco.batch.SimulationError``: it keeps its state) is unstable too.
A row whose squared ``qvel`` norm is above ``max_qvel2`` (``Rows``
sets it from the task's ``max_qvel``; NaN included) is unstable too.
"""

from __future__ import annotations

import os
from typing import Any

import mujoco
import mujoco.batch
import numpy as np

_WARN = [
    int(mujoco.mjtWarning.mjWARN_BADQPOS),
    int(mujoco.mjtWarning.mjWARN_BADQVEL),
    int(mujoco.mjtWarning.mjWARN_BADQACC),
]
_STAGE_NONE = int(mujoco.mjtStage.mjSTAGE_NONE)
# derived fields bound when the batch is made (a field bound later is zero until the next call)
_OUTPUTS = ("sensordata", "actuator_force", "actuator_velocity", "site_xpos")


def default_threads() -> int:
    """Threads used when none are asked for: the CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


def _sorted(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(rows sorted, the order that sorts them or None if they already are)."""
    if rows.size < 2 or bool((rows[1:] > rows[:-1]).all()):
        return rows, None
    order = np.argsort(rows, kind="stable")
    return rows[order], order


class Physics:
    """Steps the rows of one model (see the module docstring)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        datas: list[mujoco.MjData],
        qadr: int,
        act_ids: np.ndarray,
        frame_skip: int,
        threads: int = 1,
    ) -> None:
        """The live-data backend over ``datas`` (``threads`` is accepted and unused: the rows
        step on the caller's thread)."""
        self._setup(model, len(datas), qadr, act_ids, frame_skip, threads)
        self.datas: list[mujoco.MjData] | None = datas
        # each row's model (domain randomization may give a row its own, :mod:`.randomize`)
        self.models: list[mujoco.MjModel] | None = [model] * self.n
        self.batch: mujoco.batch.Batch | None = None
        # each row's live qvel and warning counts (views into its MjData: read every step)
        self._live = [(d.qvel, d.warning.number) for d in datas]
        n = self.n
        # One row (the single env): the buffers are (1, ...) views of its live MjData, so no
        # step copies them; several rows: (R, ...) copies, refreshed after each row's step.
        self._views = n == 1
        if self._views:
            d, a = datas[0], self._qadr
            self.sensordata = d.sensordata[None]
            self.root = d.qpos[a : a + 7][None]  # x, y, z, qw, qx, qy, qz
            self.force = d.actuator_force[None]
            self.velocity = d.actuator_velocity[None]
            return
        self.sensordata = np.zeros((n, model.nsensordata))
        self.root = np.zeros((n, 7))
        self.force = np.zeros((n, model.nu))
        self.velocity = np.zeros((n, model.nu))

    @classmethod
    def batched(
        cls,
        model: mujoco.MjModel,
        n: int,
        qadr: int,
        act_ids: np.ndarray,
        frame_skip: int,
        threads: int = 1,
    ) -> Physics:
        """The batch backend: ``n`` rows on a persistent ``mujoco.batch.Batch`` with
        ``nthread=threads``."""
        self = cls.__new__(cls)
        self._setup(model, n, qadr, act_ids, frame_skip, threads)
        self.datas = self.models = None
        b = self.batch = mujoco.batch.Batch(model, self.n, nthread=self.threads, persistent=True)
        for name in _OUTPUTS:
            b.bind(name)
        self.sensordata = b.bind("sensordata")
        self.force = b.bind("actuator_force")
        self.velocity = b.bind("actuator_velocity")
        self._qpos, self._qvel, self._ctrl = b.bind("qpos"), b.bind("qvel"), b.bind("ctrl")
        self.root = self._qpos[:, self._qadr : self._qadr + 7]
        self._warn = b.warning  # (n, mjNWARNING, 2): last info, count
        self._scratch = mujoco.MjData(model)
        self._bound: dict[str, np.ndarray] = {}
        return self

    def _setup(self, model, n, qadr, act_ids, frame_skip, threads) -> None:
        self.model = model
        self.n = int(n)
        self.frame_skip = int(frame_skip)
        self._qadr = int(qadr)
        ids = np.asarray(act_ids, dtype=np.intp)
        contiguous = np.array_equal(ids, np.arange(ids[0], ids[0] + len(ids)))
        self._act: Any = slice(int(ids[0]), int(ids[0]) + len(ids)) if contiguous else ids
        self.qvel2 = np.zeros(self.n)  # squared norm of qvel
        # bad qpos / qvel / qacc, an error, or a squared qvel norm above max_qvel2
        self.unstable = np.zeros(self.n, dtype=bool)
        self.max_qvel2 = np.inf
        self.threads = max(1, int(threads))

    def close(self) -> None:
        self.batch = None

    # ------------------------------------------------------------------------- row access
    def field(self, row: int, name: str) -> np.ndarray:
        """The row's ``MjData`` field ``name`` (live-data: the field itself; batch: the row of
        the bound array, a writable view for state fields, read-only for derived ones)."""
        if self.datas is not None:
            return getattr(self.datas[row], name)
        bound = self._bound.get(name)
        if bound is None:  # Batch.bind makes a new view of a state field at every call
            bound = self._bound[name] = self.batch.bind(name)
        return bound[row]

    def open(self, row: int) -> mujoco.MjData:
        """The row's whole ``MjData``: live-data: the row's own; batch: a copy (one scratch
        ``MjData``, overwritten by the next ``open``). Call :meth:`commit` after editing it."""
        if self.datas is not None:
            return self.datas[row]
        return self.batch.get_data(int(row), self._scratch)

    def commit(self, row: int) -> None:
        """After editing :meth:`open`'s ``MjData``: batch: write its ``qpos`` and ``qvel`` into
        the row and run ``mj_forward`` on it; live-data: nothing."""
        if self.batch is None:
            return
        d = self._scratch
        self._qpos[row] = d.qpos
        self._qvel[row] = d.qvel
        self.batch.forward(np.array([row]))

    def snapshot(self, row: int) -> mujoco.MjData:
        """A new ``MjData`` holding the row (a copy in either backend; for rendering)."""
        if self.datas is not None:
            d = mujoco.MjData(self.model)
            mujoco.mj_copyData(d, self.model, self.datas[row])
            return d
        return self.batch.get_data(int(row))

    # ----------------------------------------------------------------------------- resets
    def reset_rows(self, rows: np.ndarray) -> None:
        """``mj_resetData`` on the rows (the model's defaults; no forward)."""
        if self.datas is not None:
            for row in rows.tolist():
                mujoco.mj_resetData(self.models[row], self.datas[row])
            return
        ids, _ = _sorted(rows)
        self.batch.reset(ids, stage=_STAGE_NONE)

    def set_state(self, row: int, qpos: np.ndarray, qvel: np.ndarray) -> None:
        self.field(row, "qpos")[:] = qpos
        self.field(row, "qvel")[:] = qvel

    def forward(self, rows: np.ndarray) -> None:
        """``mj_forward`` on the rows."""
        if self.datas is not None:
            for row in rows.tolist():
                mujoco.mj_forward(self.models[row], self.datas[row])
            return
        ids, _ = _sorted(rows)
        self._call(self.batch.forward, ids)

    def set_ctrl(self, rows: np.ndarray, ctrl: np.ndarray) -> None:
        """Every control of the rows to ``ctrl`` (nu,)."""
        if self.datas is not None:
            for row in rows.tolist():
                self.datas[row].ctrl[:] = ctrl
            return
        self._ctrl[rows] = ctrl

    # ---------------------------------------------------------------------------- outputs
    def capture(self, rows: np.ndarray) -> None:
        """Copy the current raw outputs of ``rows`` into the buffers (after a reset)."""
        if self.datas is None:
            self._capture_batch(rows)
            return
        for row in rows.tolist():
            self._capture(row, self.datas[row])

    def _capture(self, row: int, d: mujoco.MjData) -> None:
        if not self._views:
            self.sensordata[row] = d.sensordata
            a = self._qadr
            self.root[row] = d.qpos[a : a + 7]
            self.force[row] = d.actuator_force
            self.velocity[row] = d.actuator_velocity
        qv, counts = self._live[row]
        self.qvel2[row] = qv2 = qv @ qv
        bad = bool(counts[_WARN[0]] or counts[_WARN[1]] or counts[_WARN[2]])
        if bad:
            counts[_WARN] = 0  # cleared once reported
        self.unstable[row] = bad or not qv2 <= self.max_qvel2

    def _capture_batch(self, rows: np.ndarray | None, failed: np.ndarray | None = None) -> None:
        if rows is None:  # every row
            qv = self._qvel
            self.qvel2[:] = np.einsum("ij,ij->i", qv, qv)
            counts = self._warn[:, _WARN, 1]
            bad = counts.any(axis=1)
            self.unstable[:] = bad
        else:
            qv = self._qvel[rows]
            self.qvel2[rows] = np.einsum("ij,ij->i", qv, qv)
            bad = self._warn[rows][:, _WARN, 1].any(axis=1)
            self.unstable[rows] = bad
        if bad.any():  # cleared once reported
            hit = np.flatnonzero(bad) if rows is None else rows[bad]
            self._warn[hit[:, None], _WARN, 1] = 0
        if failed is not None and failed.size:
            self.unstable[failed] = True
        if rows is None:
            self.unstable |= ~(self.qvel2 <= self.max_qvel2)
        else:
            self.unstable[rows] |= ~(self.qvel2[rows] <= self.max_qvel2)

    def _call(self, method, ids: np.ndarray | None, *args) -> np.ndarray | None:
        """``method(ids, *args)``; the ids of the simulations that raised (which kept their
        state, the others having run), or None."""
        try:
            method(ids, *args)
        except mujoco.batch.SimulationError as e:
            return np.asarray(e.ids)
        return None

    # ------------------------------------------------------------------------------- step
    def _run(self, rows: list[int], ctrl: np.ndarray) -> None:
        models, n, act = self.models, self.frame_skip, self._act
        for i, row in enumerate(rows):
            d = self.datas[row]
            d.ctrl[act] = ctrl[i]
            mujoco.mj_step(models[row], d, nstep=n)
            self._capture(row, d)

    def step(self, rows: np.ndarray, ctrl: np.ndarray) -> None:
        """Write ``ctrl`` (len(rows), n_act) into the rows' servos and step each ``frame_skip``
        times; the buffers then hold the new raw outputs of those rows."""
        if self.datas is not None:
            self._run(rows.tolist(), ctrl)
            return
        rows = np.asarray(rows, dtype=np.intp)
        if rows.size == self.n and (self.n == 1 or bool((rows[1:] > rows[:-1]).all())):
            self._ctrl[:, self._act] = ctrl
            failed = self._call(self.batch.step, None, self.frame_skip)
            self._capture_batch(None, failed)
            return
        ids, order = _sorted(rows)
        if order is not None:
            ctrl = ctrl[order]
        if isinstance(self._act, slice):
            self._ctrl[ids, self._act] = ctrl
        else:
            self._ctrl[ids[:, None], self._act] = ctrl
        failed = self._call(self.batch.step, ids, self.frame_skip)
        self._capture_batch(ids, failed)
