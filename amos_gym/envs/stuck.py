"""The project's one definition of *stuck*, offline (:func:`stuck_steps`) and online
(:class:`StuckTracker`).

**Definition.** The robot is stuck during any window of ``window`` seconds (default
:data:`STUCK_WINDOW`, 20 s) in which every trunk (x, y) position lies within ``radius`` (default
:data:`STUCK_RADIUS`, 0.10 m) of the window's mean position. Positions are sampled once per control
step ``dt``, the reset position included, so a window is ``n = round(window / dt) + 1`` consecutive
samples spanning exactly ``window`` seconds. Step ``k`` is the interval between samples ``k - 1``
and ``k``; it is *stuck* if some qualifying window contains both of its samples, and
``stuck_time = dt * (number of stuck steps)``. A robot frozen for a whole 60 s episode is stuck
for 60 s, one frozen for exactly 20 s for 20 s, one never still for 20 s for 0 s.

**What it replaces.** The old rule (``AmosObstaclesEnv``) anchored a 10 cm disc at one position and
re-anchored it at the current position whenever the robot left it, counting the robot stuck once
it had stayed 10 s in the disc. A robot ping-ponging by +-8 cm in a gap leaves a disc anchored at
one end of its swing at every swing and restarts the clock, so it was never stuck; here the disc
is centred on the window's mean, and the same robot (every position within 8 cm of the mean) is
stuck. The old rule also counted only the time after the first 10 s in the disc; here the whole
qualifying window counts.

The predicate is :func:`window_is_stuck`, written once; the offline and the online code both call
it on chronological windows, which it copies into one layout before summing, and so agree bit for
bit. Online, a window is only known stuck once its last sample is seen: the first qualifying
window marks its ``n - 1`` steps (``window`` seconds) at once, later ones one step each.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from amos_gym.contract import CONTROL_DT

#: Length (s) of a stuck window.
STUCK_WINDOW = 20.0
#: Radius (m) around the window's mean position that every position of a stuck window lies in.
STUCK_RADIUS = 0.10

# Offline windows are evaluated in blocks of about this many samples (bounds the memory).
_BLOCK_SAMPLES = 1 << 20


def window_samples(dt: float, window: float = STUCK_WINDOW) -> int:
    """Samples ``n = round(window / dt) + 1`` in a window of ``window`` seconds."""
    return round(window / dt) + 1


def window_spread(windows: np.ndarray) -> np.ndarray:
    """Largest distance (m) of a window's positions to the window's mean, (..., n, 2) -> (...,).

    The windows are copied into one C-contiguous (..., 2, n) array first, so each mean is the
    same sum over the same contiguous ``n`` samples whatever the layout and batch shape of the
    input: the result of one window does not depend on the windows it is evaluated with.
    """
    c = np.ascontiguousarray(np.swapaxes(np.asarray(windows, dtype=float), -1, -2))
    d = c - c.sum(axis=-1, keepdims=True) / c.shape[-1]
    return np.sqrt((d[..., 0, :] ** 2 + d[..., 1, :] ** 2).max(axis=-1))


def window_is_stuck(windows: np.ndarray, radius: float = STUCK_RADIUS) -> np.ndarray:
    """The stuck predicate: every position of the window within ``radius`` of the window's mean.

    ``windows`` (..., n, 2) -> bool (...,).
    """
    return window_spread(windows) <= radius


def stuck_steps(
    xy: np.ndarray, dt: float, window: float = STUCK_WINDOW, radius: float = STUCK_RADIUS
) -> np.ndarray:
    """Stuck mask per step of one episode: ``xy`` (T + 1, 2) trunk positions including the reset
    sample -> bool (T,). An episode shorter than the window has no stuck steps."""
    xy = np.asarray(xy, dtype=float)
    steps, n = xy.shape[0] - 1, window_samples(dt, window)
    if steps < n - 1:
        return np.zeros(max(steps, 0), dtype=bool)
    views = np.swapaxes(sliding_window_view(xy, n, axis=0), -1, -2)  # (W, n, 2), W = T - n + 2
    block = max(1, _BLOCK_SAMPLES // n)
    q = np.concatenate(
        [window_is_stuck(views[i : i + block], radius) for i in range(0, len(views), block)]
    )
    # Window w (samples w .. w + n - 1) makes steps w .. w + n - 2 (0-based) stuck.
    c = np.concatenate([[0], np.cumsum(q)])
    i = np.arange(steps)
    return c[np.minimum(i + 1, len(q))] > c[np.maximum(i - n + 2, 0)]


class StuckTracker:
    """Online :func:`stuck_steps` for ``rows`` episodes at once, each with its own clock.

    Each row keeps its trunk positions in chronological order (growing past ``capacity``). On
    :meth:`update`, each active row appends a sample; when it has at least ``n`` samples, the
    window of its last ``n`` samples is evaluated with :func:`window_is_stuck` and, if stuck, its
    ``n - 1`` steps are marked. After any number of samples, a row's :attr:`stuck_time` equals
    ``stuck_steps(samples, dt, window, radius).sum() * dt`` on the samples seen since its reset.
    A row's first sample (from :meth:`reset_rows`, or else its first :meth:`update`) is its reset
    position.
    """

    def __init__(
        self,
        rows: int = 1,
        dt: float = CONTROL_DT,
        window: float = STUCK_WINDOW,
        radius: float = STUCK_RADIUS,
        capacity: int | None = None,
    ) -> None:
        self.dt, self.window, self.radius = float(dt), float(window), float(radius)
        self.n = window_samples(self.dt, self.window)
        self._xy = np.zeros((rows, max(int(capacity or 2 * self.n), 1), 2))  # (R, capacity, 2)
        self._len = np.zeros(rows, dtype=np.int64)  # samples since reset
        self._marked = np.zeros(rows, dtype=np.int64)  # last stuck step (1-based), 0: none
        self._count = np.zeros(rows, dtype=np.int64)  # stuck steps

    @property
    def rows(self) -> int:
        return self._xy.shape[0]

    @property
    def capacity(self) -> int:
        return self._xy.shape[1]

    @property
    def stuck_time(self) -> np.ndarray:
        """Seconds stuck per row since its reset, (R,)."""
        return self._count * self.dt

    def _index(self, rows: np.ndarray | None) -> np.ndarray:
        if rows is None:
            return np.arange(self.rows)
        rows = np.asarray(rows)
        return np.flatnonzero(rows) if rows.dtype == bool else rows.astype(np.int64).ravel()

    def reset_rows(self, rows: np.ndarray | None, xy0: np.ndarray) -> None:
        """Restart the rows (bool mask (R,) or indices; None: all) at positions ``xy0`` (k, 2)."""
        idx = self._index(rows)
        self._xy[idx, 0] = np.broadcast_to(np.asarray(xy0, dtype=float), (len(idx), 2))
        self._len[idx] = 1
        self._marked[idx] = 0
        self._count[idx] = 0

    def update_rows(self, idx: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        """:meth:`update` for the rows ``idx`` at the positions ``x``, ``y`` (len(idx),): the
        seconds newly marked stuck of those rows, (len(idx),)."""
        active = np.zeros(self.rows, dtype=bool)
        active[idx] = True
        xy = np.zeros((self.rows, 2))
        xy[idx] = np.stack([x, y], axis=1)
        return self.update(xy, active)[idx]

    def update(self, xy: np.ndarray, active: np.ndarray | None = None) -> np.ndarray:
        """Append the positions ``xy`` (R, 2) of the ``active`` rows (bool (R,) or indices; None:
        all) and return the seconds newly marked stuck per row, (R,): up to ``window`` s when a
        stuck window completes after a stretch that was not stuck, ``dt`` while it stays stuck."""
        idx = self._index(active)
        if len(idx) and self._len[idx].max() >= self.capacity:
            grown = np.zeros((self.rows, 2 * self.capacity, 2))
            grown[:, : self.capacity] = self._xy
            self._xy = grown
        self._xy[idx, self._len[idx]] = np.asarray(xy, dtype=float)[idx]
        self._len[idx] += 1
        new = np.zeros(self.rows, dtype=np.int64)
        idx = idx[self._len[idx] >= self.n]
        if len(idx):
            last = self._len[idx] - 1  # newest sample = newest step (1-based)
            # (k, 2, n) copy of each row's last n samples, passed as (k, n, 2)
            windows = sliding_window_view(self._xy, self.n, axis=1)[idx, last - self.n + 1]
            windows = np.swapaxes(windows, -1, -2)
            hit = idx[window_is_stuck(windows, self.radius)]
            last = self._len[hit] - 1
            new[hit] = last - np.maximum(last - self.n + 1, self._marked[hit])
            self._marked[hit] = last
            self._count[hit] += new[hit]
        return new * self.dt
