"""Seeded uneven ground built from a fixed pool of mocap boxes (the rough-terrain task).

A terrain is a pure function of its kind, its parameters and a terrain id,
:func:`make_terrain`: a list of identical boxes in order of x. The robot walks on them through
a fixed pool of :data:`POOL_SIZE` (72) box bodies that holds the terrain's boxes in a window
around the trunk (:meth:`Terrain.window`, from ``BEHIND`` = 0.35 m behind it to 0.7 m or more
ahead), moved on as the trunk moves: the pool's poses are a pure function of the terrain and
the trunk's x, so they are the same for a row alone and in any batch. As in :mod:`.arena`, the
boxes are mocap bodies: a terrain is applied by writing ``mocap_pos`` / ``mocap_quat`` of one
``MjData`` (or of one row of a ``mujoco.batch.Batch``), so one compiled model serves every
terrain and every row gets its own without a compile. Height fields would not do: their data is
model data, shared by every row of a batch. Each pool body costs about 0.2 us per ``mj_step``
whether placed or parked (kinematics, the broadphase, the IR rays), so the window keeps the
pool at 72 instead of the 180 boxes of a whole 3 m track of blocks.

Every box is ``CELL`` x ``CELL`` (0.1 m) wide and ``2 * HALF_DEPTH`` (0.3 m) tall; a cell's
height is set by how deep its box is sunk (its top at the height, the rest under the floor),
never by its size, so the collision bounds stay those of the compiled model. Mocap bodies are
welded to the world, so MuJoCo never collides them with the floor or with each other: only the
robot touches them. A slope is a column of tilted boxes (``mocap_quat``) whose top faces lie in
one plane. Unused pool bodies are parked far away at ``PARK_Z`` (out of reach of the robot and
its IR rays).

The track (world frame; the robot starts at the origin heading +x): flat floor up to
``START_X`` + a seeded offset in [0, ``CELL``) (the start zone), then ``LENGTH`` = 3 m of
``N_ROWS`` cells across a lane of ``LANE`` = 0.6 m centred on y = 0; the floor again after it.
Kinds (:data:`KINDS`):

- ``blocks``: every cell's height uniform in [0, ``height``];
- ``steps``: 2 or 3 steps up of ``height`` each (treads of 2 to 4 cells), a plateau of 2 to 4
  cells, as many steps down, 2 to 4 flat cells (the floor), repeated along the track;
- ``slope``: 0 to 2 flat cells, a ramp up at ``angle`` degrees (4 to 7 boxes along the slope,
  fewer if its top would pass ``MAX_TOP``), a plateau of 3 to 6 cells, a ramp down, repeated;
- ``obstacle``: one box across the lane, ``OBSTACLE_DEPTH`` (0.2 m) deep and ``height`` high,
  whose front edge is 0.1 to 0.5 m after the start zone;
- ``mixed``: one of the four drawn by the terrain id.

The seeded offset and the drawn heights are continuous, so distinct ids give distinct terrains.
:func:`grid_terrain` places a custom grid of cell heights anywhere (scripted scenes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import mujoco
import numpy as np

#: Side (m) of a cell, the boxes' width and length.
CELL = 0.1
#: Half height (m) of a box: a box is 0.3 m tall, so any top up to ``MAX_TOP`` has its bottom
#: under the floor.
HALF_DEPTH = 0.15
#: Highest top (m) of any box.
MAX_TOP = 0.25
#: Where the track starts (m along +x, before the seeded offset); the robot's front feet stand
#: at x = 0.145 m (WD06) at the start.
START_X = 0.25
#: Cells along the track (+x, blocks) and across the lane (y).
N_COLS, N_ROWS = 30, 6
LENGTH = N_COLS * CELL
LANE = N_ROWS * CELL
#: Boxes in the pool: the terrain in a window that moves with the robot (:meth:`Terrain.window`).
POOL_SIZE = 72
#: The window starts at the first box whose centre is at least this far (m) behind the trunk
#: (WD06's rear feet stand 0.13 m behind it) and holds the next ``POOL_SIZE`` boxes: 12 columns,
#: so it reaches 0.85 m ahead on blocks and steps and 0.69 m on a 30 degree slope, past the
#: front IRs (0.2 m ahead of the trunk, 0.3 m range).
BEHIND = 0.35
#: Depth (m, along +x) of the ``obstacle`` kind's box (two cells).
OBSTACLE_DEPTH = 2 * CELL
KINDS: tuple[str, ...] = ("blocks", "steps", "slope", "obstacle")
PARK_XY = (100.0, -100.0)
PARK_Z = 10.0
_PARK_SPACING = 0.5  # parked boxes lie in a row, this far apart (they never touch)


def body_name(i: int) -> str:
    return f"terrain_{i}"


def park_pos(i: int) -> tuple[float, float, float]:
    """Where pool body ``i`` waits when unused."""
    return (PARK_XY[0] + _PARK_SPACING * i, PARK_XY[1], PARK_Z)


_PARKED = np.array([park_pos(i) for i in range(POOL_SIZE)])
_IDENTITY = np.tile([1.0, 0.0, 0.0, 0.0], (POOL_SIZE, 1))


@dataclass(frozen=True)
class Terrain:
    """Every box of one episode's terrain, in order of x; a pure function of its arguments.

    ``height`` (m): the kind's height (the blocks' bound, each step's rise, the slope's highest
    plateau, the obstacle's height; the highest cell of a custom grid); ``angle`` (deg): the
    slope's (0 for the other kinds); ``terrain_id``: -1 for a custom grid."""

    kind: str
    terrain_id: int
    height: float
    angle: float
    start: float  # m, x where the track (or the obstacle, or the grid) starts
    pos: np.ndarray  # (n, 3) box centres
    quat: np.ndarray  # (n, 4) w x y z
    x: np.ndarray  # (n,) x of each box's top-face centre, non-decreasing
    edges: np.ndarray  # (n,) x + BEHIND: a trunk past edges[k] has box k behind its window

    @property
    def n(self) -> int:
        return len(self.x)

    def _count(self, x: float) -> int:
        """Boxes more than ``BEHIND`` behind a trunk at ``x`` (one comparison, so that
        :meth:`first` and :meth:`bounds` agree exactly)."""
        return int(np.searchsorted(self.edges, x, side="left"))

    def first(self, x: float) -> int:
        """The first box of the window of a trunk at ``x`` (m)."""
        return max(0, min(self._count(x), self.n - POOL_SIZE))

    def bounds(self, x: float) -> tuple[float, float]:
        """(lo, hi): the window of a trunk at ``x`` stays the same while lo < x <= hi."""
        if self.n <= POOL_SIZE:
            return -math.inf, math.inf
        a = self._count(x)
        lo = self.edges[a - 1] if a > 0 else -math.inf
        hi = self.edges[a] if a < self.n else math.inf
        return float(lo), float(hi)

    def window(self, first: int) -> tuple[np.ndarray, np.ndarray]:
        """The pool's (pos, quat) holding boxes ``first .. first + POOL_SIZE - 1`` (the rest of
        the pool parked): a pure function of the terrain and ``first``."""
        k = min(POOL_SIZE, self.n - first)
        pos, quat = _PARKED.copy(), _IDENTITY.copy()
        pos[:k] = self.pos[first : first + k]
        quat[:k] = self.quat[first : first + k]
        return pos, quat

    def top_under(self, half_x: float, half_y: float) -> float:
        """The highest top (m, 0: the floor) of the boxes over the rectangle |x| <= half_x,
        |y| <= half_y around the origin (where the robot starts)."""
        near = (np.abs(self.x) - CELL / 2 < half_x) & (np.abs(self.pos[:, 1]) - CELL / 2 < half_y)
        return float(max(0.0, (self.pos[near, 2] + HALF_DEPTH).max())) if near.any() else 0.0


class _Boxes:
    """The boxes of a terrain while it is being built."""

    def __init__(self) -> None:
        self.pos: list[tuple[float, float, float]] = []
        self.quat: list[tuple[float, float, float, float]] = []
        self.x: list[float] = []

    def box(self, x: float, y: float, top: float, pitch: float = 0.0) -> None:
        """A box whose top face is centred at (x, y, top), tilted by ``pitch`` (rad, + rises
        toward +x)."""
        s, c = math.sin(pitch), math.cos(pitch)
        self.pos.append((x + HALF_DEPTH * s, y, top - HALF_DEPTH * c))
        self.quat.append((math.cos(-pitch / 2), 0.0, math.sin(-pitch / 2), 0.0))
        self.x.append(x)

    def column(self, x: float, top: float, pitch: float = 0.0) -> None:
        """A column of ``N_ROWS`` boxes across the lane, top faces centred at x, ``top``."""
        for j in range(N_ROWS):
            self.box(x, _row_y(j), top, pitch)

    def done(self, kind: str, terrain_id: int, height: float, angle: float, start: float):
        order = np.argsort(np.array(self.x), kind="stable")
        pos = np.array(self.pos, dtype=np.float64).reshape(-1, 3)[order]
        quat = np.array(self.quat, dtype=np.float64).reshape(-1, 4)[order]
        x = np.array(self.x, dtype=np.float64)[order]
        edges = x + BEHIND
        for arr in (pos, quat, x, edges):
            arr.setflags(write=False)
        return Terrain(kind, terrain_id, height, angle, start, pos, quat, x, edges)


def _row_y(j: int) -> float:
    return -LANE / 2 + (j + 0.5) * CELL


def _check(name: str, value: float, low: float, high: float, unit: str) -> float:
    x = float(value)
    if not (math.isfinite(x) and low <= x <= high):
        raise ValueError(f"{name} must be in [{low}, {high}] {unit}, got {value!r}")
    return x


def _column_profile(rng: np.random.Generator, height: float) -> list[float]:
    """The ``steps`` kind's cell height per column."""
    out: list[float] = []
    while len(out) < N_COLS:
        k = int(rng.integers(2, 4))
        for level in (*range(1, k + 1), *range(k - 1, 0, -1)):  # up, then down
            out += [level * height] * int(rng.integers(2, 5))  # a tread (the plateau at k)
        out += [0.0] * int(rng.integers(2, 5))
    return out[:N_COLS]


@lru_cache(maxsize=4096)
def make_terrain(
    kind: str,
    terrain_id: int,
    height: float = 0.02,
    angle: float = 10.0,
) -> Terrain:
    """The terrain of ``kind`` (:data:`KINDS` or ``"mixed"``) and ``terrain_id`` (an int >= 0);
    ``height`` (m) is the blocks' bound, each step's rise or the obstacle's height, ``angle``
    (deg) the slope's. A pure function (cached; the returned arrays are read-only)."""
    if kind not in (*KINDS, "mixed"):
        raise ValueError(f"unknown terrain {kind!r}; valid: {', '.join((*KINDS, 'mixed'))}")
    if int(terrain_id) < 0:
        raise ValueError(f"terrain_id must be >= 0, got {terrain_id}")
    rng = np.random.default_rng(int(terrain_id))
    if kind == "mixed":
        kind = KINDS[int(rng.integers(len(KINDS)))]
    top = MAX_TOP / 3 if kind == "steps" else MAX_TOP
    height = _check("terrain_height", height, 0.0, top, f"m for {kind!r}")
    angle = _check("slope_angle", angle, 0.0, 30.0, "degrees")
    start = START_X + float(rng.uniform(0.0, CELL))
    boxes = _Boxes()
    if kind == "blocks":
        h = rng.uniform(0.0, height, size=(N_COLS, N_ROWS))
        for i in range(N_COLS):
            for j in range(N_ROWS):
                boxes.box(start + (i + 0.5) * CELL, _row_y(j), float(h[i, j]))
        return boxes.done(kind, int(terrain_id), height, 0.0, start)
    if kind == "steps":
        for i, h_i in enumerate(_column_profile(rng, height)):
            if h_i > 0.0:
                boxes.column(start + (i + 0.5) * CELL, h_i)
        return boxes.done(kind, int(terrain_id), height, 0.0, start)
    if kind == "obstacle":
        x0 = start + float(rng.uniform(0.1, 0.5))
        if height > 0.0:
            for k in range(round(OBSTACLE_DEPTH / CELL)):
                boxes.column(x0 + (k + 0.5) * CELL, height)
        return boxes.done(kind, int(terrain_id), height, 0.0, x0)
    # slope: ramps of whole boxes along the slope, so each ramp's top meets the plateau exactly
    phi = math.radians(angle)
    n_max = max(1, math.floor(MAX_TOP / (CELL * math.sin(phi)))) if phi > 0 else 7
    x, highest = start, 0.0
    while x < start + LENGTH:
        x += CELL * int(rng.integers(0, 3))  # flat cells: the floor
        n = min(int(rng.integers(4, 8)), n_max)
        flat = int(rng.integers(3, 7))
        plateau = n * CELL * math.sin(phi)
        highest = max(highest, plateau)
        run = CELL * math.cos(phi)  # horizontal extent of one tilted box
        for k in range(n):  # up
            boxes.column(x + (k + 0.5) * run, (k + 0.5) * CELL * math.sin(phi), phi)
        x += n * run
        for k in range(flat):
            boxes.column(x + (k + 0.5) * CELL, plateau)
        x += flat * CELL
        for k in range(n):  # down
            boxes.column(x + (k + 0.5) * run, plateau - (k + 0.5) * CELL * math.sin(phi), -phi)
        x += n * run
    return boxes.done(kind, int(terrain_id), highest, angle, start)


def grid_terrain(heights: np.ndarray, origin: tuple[float, float] | None = None) -> Terrain:
    """A custom grid of cell heights (m): ``heights[i, j]`` is the cell whose x range is
    ``origin[0] + CELL * [i, i + 1]`` and y range ``origin[1] + CELL * [j, j + 1]`` (default
    origin: the grid centred on the world origin). A cell of height 0 is the floor (no box). At
    most :data:`POOL_SIZE` cells (the whole grid stays in the pool), every height in
    [0, ``MAX_TOP``]."""
    h = np.asarray(heights, dtype=np.float64)
    if h.ndim != 2 or h.size > POOL_SIZE or h.size == 0:
        raise ValueError(
            f"heights must be a 2-d grid of at most {POOL_SIZE} cells, got shape {h.shape}"
        )
    if not (np.isfinite(h).all() and h.min() >= 0.0 and h.max() <= MAX_TOP):
        raise ValueError(f"heights must lie in [0, {MAX_TOP}] m")
    if origin is None:
        origin = (-h.shape[0] * CELL / 2, -h.shape[1] * CELL / 2)
    ox, oy = (float(v) for v in origin)
    boxes = _Boxes()
    for i in range(h.shape[0]):
        for j in range(h.shape[1]):
            if h[i, j] > 0.0:
                boxes.box(ox + (i + 0.5) * CELL, oy + (j + 0.5) * CELL, float(h[i, j]))
    return boxes.done("custom", -1, float(h.max()), 0.0, ox)


def add_terrain_pool(spec: mujoco.MjSpec, rgba: tuple[float, ...] = (0.62, 0.52, 0.38, 1)) -> None:
    """Add the :data:`POOL_SIZE` mocap boxes (parked) to ``spec``: collision geoms of group 0,
    visible in renders and seen by the IR rangefinders."""
    for i in range(POOL_SIZE):
        body = spec.worldbody.add_body(name=body_name(i), mocap=True, pos=list(park_pos(i)))
        body.add_geom(
            name=f"{body_name(i)}_geom",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[CELL / 2, CELL / 2, HALF_DEPTH],
            rgba=list(rgba),
            group=0,
        )


def pool_mocap_ids(model: mujoco.MjModel) -> np.ndarray:
    """Mocap ids of the pool bodies, in pool order."""
    return np.array(
        [model.body_mocapid[model.body(body_name(i)).id] for i in range(POOL_SIZE)],
        dtype=np.intp,
    )
