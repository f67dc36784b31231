"""Obstacle avoidance with the paper's preprocessing in the loop (Sects. 6.2 and 7.3, Figs. 19-20,
23-25).

What is measured here:

- :func:`arena_run` / :func:`obstacle_table`: the sensor-driven controller (Fig. 28) in the seeded
  arenas of ``AmosWD06Obstacles-v0`` (``arena_seed`` 0..9, 120 s each). Per arena: the path
  length, the collision events, and the time stuck, where *stuck* means that the trunk stayed
  inside a disc of :data:`STUCK_RADIUS` (10 cm) for :data:`STUCK_TIME` (20 s) or longer; the env
  counts the time from the 20th second on (``info["stuck_time"]``). A spot turn of ~10 s is thus
  not stuck.
- :func:`threshold_ablation`: NP3 and NP4 replaced by memoryless thresholds at the same switch-on
  levels (no hysteresis, no mutual inhibition), the ablation of the paper's claim that the
  recurrent preprocessing prevents deadlocks (Sect. 6.2: "prevent it from getting stuck in a
  corner or a deadlock situation").
- :func:`switch_levels`: the quasi-static switch-on / switch-off levels of NP2, the NP3 input
  units and NP4 (Figs. 18f, 20c), for the ablation and the escape test.
- :class:`PersistentTurnPolicy`: a fix beyond the paper for the ping-pong trap in gaps: once NP4
  starts a spot turn, its direction is held until the heading (integrated from the trunk's yaw
  rate in the ``velocities`` observation) has changed by ``min_turn_deg``. Off by default
  (``enabled=False`` behaves exactly as :class:`SensorDrivenPolicy`).
- Noise: the same runs with ``sensor_noise`` (zero-mean Gaussian on IR and UD, clipped to [0, 1]
  by the env), and the number of switches of the hysteresis units against the memoryless
  thresholds on the same noisy sensor stream (a shadow controller).
- :func:`scene_trial`: the three scripted situations of Figs. 23-25 (an obstacle beside the left
  middle leg, one at the front left, a wall met head-on).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.control import SensorDrivenPolicy, load_params
from amos_gym.control.persistence import PERSIST_DEG, PersistentTurnPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.neural import ParameterSet, SensorDrivenController
from amos_gym.neural.ablation import threshold_ablation
from amos_gym.neural.preprocessing import SENSOR_NAMES

#: Control period (s) of the paper's controllers, 25 Hz.
DT = 0.04
#: Stuck criterion of this experiment: inside a 10 cm disc for 20 s.
STUCK_RADIUS = 0.10
STUCK_TIME = 20.0
#: Episode length (s) and arenas of the full comparison.
EPISODE_SECONDS = 120.0
ARENA_SEEDS: tuple[int, ...] = tuple(range(10))
#: Documented noise level for the noise runs: std of the zero-mean Gaussian on IR and UD.
NOISE_LEVEL = 0.05
#: Cell size (m) of the coverage measure (ground covered = visited cells x cell area).
COVER_CELL = 0.10
CONTROLLERS = ("paper", "ablation", "persistent")


# --------------------------------------------------------------------------- parameters
@dataclass
class SwitchLevels:
    """Quasi-static switching points (readings in [0, 1]) of the preprocessing units.

    ``*_on``: lowest constant reading that switches the unit on from rest; ``*_off``: highest
    reading that switches it off from the on state. NP4 is driven by one side's two sensors
    (FL = L1 = V) with the other side clear; NP3 by IR_L2 with IR_R2 clear.
    """

    np2_on: float
    np2_off: float
    np3_on: float
    np3_off: float
    np4_on: float
    np4_off: float


def _levels(params: ParameterSet, sensor: Sequence[str], out: str, thr: float, n: int = 2001):
    v = np.linspace(0.0, 1.0, n)
    cols = [SENSOR_NAMES.index(s) for s in sensor]
    c = SensorDrivenController(6, params=params, batch=n)
    x = np.zeros((n, len(SENSOR_NAMES)))
    for _ in range(150):  # from rest at each constant reading
        x[:, cols] = v[:, None]
        c.step(x)
    on_mask = c.signal(out) > thr
    on = float(v[np.argmax(on_mask)]) if on_mask.any() else math.nan
    c.reset()
    x[:, cols] = 1.0
    for _ in range(50):  # drive on first
        c.step(x)
    x[:, cols] = v[:, None]
    for _ in range(300):
        c.step(x)
    off_mask = c.signal(out) < thr
    off = float(v[np.flatnonzero(off_mask)[-1]]) if off_mask.any() else math.nan
    return on, off


def switch_levels(params: ParamsArg = None) -> SwitchLevels:
    """Sweep NP2, the NP3 input unit (L2) and NP4 (left side) with constant readings."""
    ps = load_params(params)
    np2 = _levels(ps, ("IR_RP",), "NP2", 0.5)
    np3 = _levels(ps, ("IR_L2",), "NP3.L2", 0.5)
    np4 = _levels(ps, ("IR_FL", "IR_L1"), "NP4.o1", 0.0)
    return SwitchLevels(*np2, *np3, *np4)


# --------------------------------------------------------------------------- switches
SWITCH_SIGNALS = ("NP4.o1", "NP4.o2", "NP3", "NP3.L2", "NP3.R2")


def count_switches(trace: Mapping[str, np.ndarray]) -> dict[str, int]:
    """Switches of the preprocessing outputs in a trace (arrays over time).

    NP4 outputs (tanh): sign changes; NP3 and its input units (sigmoid): crossings of 0.5.
    ``"NP4"`` and ``"NP3"`` are the totals of the NP4 outputs and of the NP3 output.
    """
    out: dict[str, int] = {}
    for k in SWITCH_SIGNALS:
        x = np.asarray(trace[k], dtype=float)
        thr = 0.0 if k.startswith("NP4") else 0.5
        s = x > thr
        out[k] = int(np.count_nonzero(s[1:] != s[:-1]))
    out["NP4"] = out["NP4.o1"] + out["NP4.o2"]
    out["NP3_total"] = out["NP3"] + out["NP3.L2"] + out["NP3.R2"]
    return out


# --------------------------------------------------------------------------- arena runs
@dataclass
class ArenaRun:
    """One 120 s episode in one arena."""

    arena_seed: int
    controller: str
    robot: str
    seconds: float
    sensor_noise: float
    path_length: float  # m
    collision_events: int
    collision_steps: int
    stuck_time: float  # s, counted by the env from the 20th second inside the 10 cm disc
    net_displacement: float  # m, start to end
    coverage: float  # m^2, area of the distinct COVER_CELL x COVER_CELL cells the trunk visited
    distance_1s: float  # m, path of the trunk sampled once a second (no gait sway, no spinning)
    switches: dict[str, int] = field(default_factory=dict)  # the driving preprocessing
    shadow_switches: dict[str, int] = field(default_factory=dict)  # the other, same sensors
    turn_locks: int = 0  # persistent turns (PersistentTurnPolicy)

    @property
    def stuck(self) -> bool:
        return self.stuck_time > 0.0


def make_obstacle_env(
    robot: str = "wd06", seconds: float = EPISODE_SECONDS, sensor_noise: float = 0.0, **kw: Any
) -> gym.Env:
    """The obstacle env with this experiment's stuck criterion (10 cm, 20 s)."""
    kw.setdefault("stuck_radius", STUCK_RADIUS)
    kw.setdefault("stuck_time", STUCK_TIME)
    return gym.make(
        f"Amos{robot.upper()}Obstacles-v0",
        max_episode_steps=round(seconds / DT),
        sensor_noise=sensor_noise,
        **kw,
    )


def make_policy(
    env: gym.Env, controller: str, params: ParamsArg = None, **kw: Any
) -> SensorDrivenPolicy:
    """``"paper"``: Fig. 28 as published; ``"ablation"``: :func:`threshold_ablation`;
    ``"persistent"``: :class:`PersistentTurnPolicy` on the paper's parameters."""
    if controller == "paper":
        return SensorDrivenPolicy.from_env(env, params=params)
    if controller == "ablation":
        return SensorDrivenPolicy.from_env(env, params=threshold_ablation(load_params(params)))
    if controller == "persistent":
        return PersistentTurnPolicy.from_env(env, params=params, **kw)
    raise ValueError(f"unknown controller {controller!r}; use one of {CONTROLLERS}")


def arena_run(
    arena_seed: int,
    controller: str = "paper",
    robot: str = "wd06",
    seconds: float = EPISODE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    shadow: bool = True,
    **policy_kw: Any,
) -> ArenaRun:
    """One episode in arena ``arena_seed`` (reset seed = arena seed).

    With ``shadow`` a second :class:`SensorDrivenController` (the ablation for the paper's
    runs, the paper's for the ablation's) is stepped on the same sensor readings, and the
    switches of both are counted.
    """
    env = make_obstacle_env(robot, seconds, sensor_noise, arena_seed=int(arena_seed))
    pol = make_policy(env, controller, params, **policy_kw)
    obs, info = env.reset(seed=int(arena_seed))
    u = env.unwrapped
    x0 = np.array([info["x_position"], info["y_position"]])
    ps = load_params(params)
    other = ps if controller == "ablation" else threshold_ablation(ps)
    sh = SensorDrivenController(u.robot.n_legs, params=other) if shadow else None
    tr = {k: [] for k in SWITCH_SIGNALS}
    ts = {k: [] for k in SWITCH_SIGNALS}
    n = round(seconds / DT)
    cells: set[tuple[int, int]] = set()
    xy = [tuple(x0)]
    for _ in range(n):
        cells.add(
            (
                math.floor(info["x_position"] / COVER_CELL),
                math.floor(info["y_position"] / COVER_CELL),
            )
        )
        if sh is not None:
            sh.step(pol.sensors(obs[None]))
            for k in SWITCH_SIGNALS:
                ts[k].append(float(sh.signal(k)[0]))
        a, _ = pol.predict(obs)
        for k in SWITCH_SIGNALS:
            tr[k].append(float(pol.controller.signal(k)[0]))
        obs, _, term, trunc, info = env.step(a)
        xy.append((info["x_position"], info["y_position"]))
        if term or trunc:
            break
    env.close()
    x1 = np.array([info["x_position"], info["y_position"]])
    xs = np.asarray(xy)[:: round(1.0 / DT)]
    dist_1s = float(np.hypot(*np.diff(xs, axis=0).T).sum()) if len(xs) > 1 else 0.0
    return ArenaRun(
        arena_seed=int(arena_seed),
        controller=controller,
        robot=u.robot.name,
        seconds=float(seconds),
        sensor_noise=float(sensor_noise),
        path_length=float(info["path_length"]),
        collision_events=int(info["collision_events"]),
        collision_steps=int(info["collisions"]),
        stuck_time=float(info["stuck_time"]),
        net_displacement=float(np.hypot(*(x1 - x0))),
        coverage=len(cells) * COVER_CELL**2,
        distance_1s=dist_1s,
        switches=count_switches(tr),
        shadow_switches=count_switches(ts) if sh is not None else {},
        turn_locks=int(getattr(pol, "locks", 0)),
    )


def obstacle_table(
    controllers: Iterable[str] = ("paper", "ablation"),
    seeds: Iterable[int] = ARENA_SEEDS,
    **kw: Any,
) -> list[ArenaRun]:
    """:func:`arena_run` for every controller and arena."""
    seeds = tuple(seeds)
    return [arena_run(s, c, **kw) for c in controllers for s in seeds]


@dataclass
class ObstacleSummary:
    controller: str
    robot: str
    sensor_noise: float
    arenas: int
    stuck_arenas: int
    stuck_time: float  # s, summed
    path_length: float  # m, summed
    coverage: float  # m^2, summed
    distance_1s: float  # m, summed
    collision_events: int  # summed
    np4_switches: int  # summed, driving preprocessing
    np3_switches: int
    shadow_np4_switches: int
    shadow_np3_switches: int


def summarise(runs: Sequence[ArenaRun]) -> list[ObstacleSummary]:
    """Totals over the arenas, one row per (robot, controller, noise)."""
    keys: list[tuple[str, str, float]] = []
    for r in runs:
        if (r.robot, r.controller, r.sensor_noise) not in keys:
            keys.append((r.robot, r.controller, r.sensor_noise))
    out = []
    for rb, c, nz in keys:
        rs = [r for r in runs if (r.robot, r.controller, r.sensor_noise) == (rb, c, nz)]
        out.append(
            ObstacleSummary(
                controller=c,
                robot=rb,
                sensor_noise=nz,
                arenas=len(rs),
                stuck_arenas=sum(r.stuck for r in rs),
                stuck_time=sum(r.stuck_time for r in rs),
                path_length=sum(r.path_length for r in rs),
                coverage=sum(r.coverage for r in rs),
                distance_1s=sum(r.distance_1s for r in rs),
                collision_events=sum(r.collision_events for r in rs),
                np4_switches=sum(r.switches.get("NP4", 0) for r in rs),
                np3_switches=sum(r.switches.get("NP3", 0) for r in rs),
                shadow_np4_switches=sum(r.shadow_switches.get("NP4", 0) for r in rs),
                shadow_np3_switches=sum(r.shadow_switches.get("NP3", 0) for r in rs),
            )
        )
    return out


# --------------------------------------------------------------------------- scenes
class Scene:
    """A scripted scene: an empty arena in which obstacles are placed relative to the robot
    (the obstacle env's ``clear_obstacles`` / ``place_obstacle``, robot heading frame:
    x forward, y left, yaw relative to the heading)."""

    def __init__(self, env: gym.Env) -> None:
        self.u = env.unwrapped

    def clear(self) -> np.ndarray:
        return self.u.clear_obstacles()

    def robot_pose(self) -> tuple[float, float, float]:
        return self.u.robot_pose()

    def place(self, kind: str, x: float, y: float, yaw: float = 0.0) -> np.ndarray:
        """Put one pool body of ``kind`` at (x, y, yaw) in the robot's heading frame."""
        return self.u.place_obstacle(kind, x, y, yaw, frame="robot")


#: The Fig. 23-25 scenes: obstacles (kind, x, y, yaw) in the robot frame, placed at ``t_place``.
SCENES: dict[str, dict[str, Any]] = {
    # Fig. 23: a wall along the left side, beside the left middle leg (IR_L2 ~ 1) -> FDiR.
    "side": {"obstacles": [("WALL", 0.0, 0.16, 0.0)], "figure": "Fig. 23"},
    # Fig. 24: a small box at the front left (IR_L1, IR_FL) -> spot turn to the right.
    "front_left": {"obstacles": [("BOX_S", 0.27, 0.19, 0.0)], "figure": "Fig. 24"},
    # Fig. 25: a wall put in front of the robot ("the obstacles were placed in front", photo 2),
    # 24 cm ahead of the trunk centre and 5 deg off square: both sides (FL + L1, FR + R1) cross
    # NP4's switch-on level on the same step -> backward walking, then a spot turn.
    "head_on": {
        "obstacles": [("WALL", 0.24, 0.0, math.pi / 2 + math.radians(5.0))],
        "figure": "Fig. 25",
    },
}


@dataclass
class SceneResult:
    scene: str
    robot: str
    t_place: float
    window: tuple[float, float]  # s, the reaction window analysed
    signals: dict[str, list[float]]  # per step: preprocessing, I1..I5, motions
    summary: dict[str, float]


def scene_trial(
    scene: str,
    robot: str = "wd06",
    t_place: float = 2.0,
    seconds: float = 10.0,
    seed: int = 0,
    params: ParamsArg = None,
    sensor_noise: float = 0.0,
) -> SceneResult:
    """Walk forward in an empty scene, place the obstacles of ``SCENES[scene]`` at ``t_place``,
    and record the preprocessing (NP3, NP4, I1..I5) and the motion (heading-frame velocities,
    yaw rate).

    Summary entries (means over the steps where the reaction is active):

    - ``side``: steps with o_NP3 < 0.5; mean I2, I3, forward and lateral velocity (cm/s; lateral
      + = left) and yaw rate (deg/s) over them.
    - ``front_left``: steps with o1_NP4 > 0 > o2_NP4 (I5 = 1, I4 = -1); mean yaw rate over them.
    - ``head_on``: steps with both NP4 outputs > 0 (I4 = I5 = 1, backward) and the mean forward
      velocity over them; then the steps with exactly one positive and the yaw rate.
    """
    if scene not in SCENES:
        raise ValueError(f"unknown scene {scene!r}; use one of {tuple(SCENES)}")
    env = make_obstacle_env(robot, seconds + 1.0, sensor_noise, arena_seed=0)
    pol = SensorDrivenPolicy.from_env(env, params=params)
    obs, info = env.reset(seed=seed)
    sc = Scene(env)
    obs = sc.clear()
    keys = ("NP3", "NP3.L2", "NP3.R2", "NP4.I1", "NP4.I2", "NP4.o1", "NP4.o2")
    ins = ("I1", "I2", "I3", "I4", "I5")
    sig: dict[str, list[float]] = {k: [] for k in (*keys, *ins)}
    for k in ("IR_L2", "IR_R2", "IR_FL", "IR_L1", "IR_FR", "IR_R1"):
        sig[k] = []
    for k in ("forward_velocity", "lateral_velocity", "yaw_rate", "t"):
        sig[k] = []
    n, k_place = round(seconds / DT), round(t_place / DT)
    s_idx = [SENSOR_NAMES.index(k) for k in ("IR_L2", "IR_R2", "IR_FL", "IR_L1", "IR_FR", "IR_R1")]
    for k in range(n):
        if k == k_place:
            for kind, x, y, yaw in SCENES[scene]["obstacles"]:
                obs = sc.place(kind, x, y, yaw)
        a, _ = pol.predict(obs)
        pp = pol.controller.preprocessing()
        sens = pol.sensors(obs[None])[0]
        for key in (*keys, *ins):
            sig[key].append(float(pp[key][0]))
        for key, j in zip(
            ("IR_L2", "IR_R2", "IR_FL", "IR_L1", "IR_FR", "IR_R1"), s_idx, strict=True
        ):
            sig[key].append(float(sens[j]))
        obs, _, term, trunc, info = env.step(a)
        sig["forward_velocity"].append(100.0 * info["forward_velocity"])
        sig["lateral_velocity"].append(100.0 * info["lateral_velocity"])
        sig["yaw_rate"].append(math.degrees(info["yaw_rate"]))
        sig["t"].append((k + 1) * DT)
        if term or trunc:
            break
    env.close()
    arr = {k: np.asarray(v) for k, v in sig.items()}
    after = np.arange(len(arr["t"])) >= k_place
    summ: dict[str, float] = {}

    def mean_over(mask: np.ndarray, key: str) -> float:
        return float(arr[key][mask].mean()) if mask.any() else math.nan

    # the motion lags the preprocessing by a few network steps; shift the masks by 3 steps
    lag = 3

    def lagged(mask: np.ndarray) -> np.ndarray:
        m = np.zeros_like(mask)
        m[lag:] = mask[:-lag]
        return m

    o1, o2 = arr["NP4.o1"], arr["NP4.o2"]
    if scene == "side":
        act = after & (arr["NP3"] < 0.5) & (o1 < 0) & (o2 < 0)
        summ["steps"] = float(act.sum())
        summ["I2"] = mean_over(act, "I2")
        summ["I3"] = mean_over(act, "I3")
        summ["IR_L2"] = mean_over(act, "IR_L2")
        m = lagged(act)
        for key in ("forward_velocity", "lateral_velocity", "yaw_rate"):
            summ[key] = mean_over(m, key)
        summ["returned_forward"] = float(bool(act.any()) and arr["NP3"][-1] > 0.5)
        w = (float(arr["t"][act][0]), float(arr["t"][act][-1])) if act.any() else (t_place, t_place)
    elif scene == "front_left":
        act = after & (o1 > 0) & (o2 < 0)
        summ["steps"] = float(act.sum())
        summ["I4"] = mean_over(act, "I4")
        summ["I5"] = mean_over(act, "I5")
        m = lagged(act)
        for key in ("forward_velocity", "lateral_velocity", "yaw_rate"):
            summ[key] = mean_over(m, key)
        w = (float(arr["t"][act][0]), float(arr["t"][act][-1])) if act.any() else (t_place, t_place)
    else:
        both = after & (o1 > 0) & (o2 > 0)
        one = after & ((o1 > 0) != (o2 > 0))
        first_both = int(np.argmax(both)) if both.any() else -1
        turn = one & (np.arange(len(one)) > first_both) if first_both >= 0 else one
        summ["backward_steps"] = float(both.sum())
        summ["turn_steps"] = float(turn.sum())
        summ["I4_backward"] = mean_over(both, "I4")
        summ["I5_backward"] = mean_over(both, "I5")
        summ["forward_velocity_backward"] = mean_over(lagged(both), "forward_velocity")
        summ["yaw_rate_turn"] = mean_over(lagged(turn), "yaw_rate")
        summ["turn_right"] = float(bool(turn.any()) and (o1[turn] > 0).mean() > 0.5)
        act = both | turn
        w = (float(arr["t"][act][0]), float(arr["t"][act][-1])) if act.any() else (t_place, t_place)
    return SceneResult(
        scene=scene,
        robot=robot,
        t_place=t_place,
        window=w,
        signals={k: [float(x) for x in v] for k, v in sig.items()},
        summary=summ,
    )


def as_dicts(rows: Sequence[Any]) -> list[dict]:
    return [asdict(r) for r in rows]


# --------------------------------------------------------------------------- the gap trap
#: Two large boxes ahead with a 26 cm gap between them (the robot is 30 cm wide): the
#: ping-pong trap. NP4 turns towards one box, then the other, and the robot stays in place.
GAP_LAYOUT: tuple[tuple[str, float, float, float], ...] = (
    ("BOX_L", 0.45, 0.28, 0.0),
    ("BOX_L", 0.45, -0.28, 0.0),
)


@dataclass
class GapResult:
    controller: str
    min_turn_deg: float
    seconds: float
    path_length: float  # m
    longest_still: float  # s, longest stay inside a STUCK_RADIUS disc
    net_displacement: float  # m
    collision_events: int
    np4_switches: int
    turn_locks: int


def longest_still(xy: np.ndarray, radius: float = STUCK_RADIUS, dt: float = DT) -> float:
    """Longest time (s) the trunk stays within ``radius`` of an anchor point, with the env's
    anchor rule (the anchor moves to the trunk whenever it leaves the disc)."""
    best = cur = 0
    anchor = xy[0]
    for p in xy:
        if math.hypot(p[0] - anchor[0], p[1] - anchor[1]) > radius:
            anchor, cur = p, 0
        else:
            cur += 1
            best = max(best, cur)
    return best * dt


def gap_trial(
    controller: str = "paper",
    seconds: float = 40.0,
    min_turn_deg: float = PERSIST_DEG,
    layout: Sequence[tuple[str, float, float, float]] = GAP_LAYOUT,
    robot: str = "wd06",
    seed: int = 0,
    sensor_noise: float = 0.0,
) -> GapResult:
    """The robot starts facing the gap of ``layout`` (obstacles in its frame) and walks for
    ``seconds``; the ping-pong trap of the paper's NP4 and the fix of
    :class:`PersistentTurnPolicy`."""
    env = make_obstacle_env(robot, seconds + 1.0, sensor_noise, arena_seed=0)
    kw = {"min_turn_deg": min_turn_deg} if controller == "persistent" else {}
    pol = make_policy(env, controller, **kw)
    obs, info = env.reset(seed=seed)
    sc = Scene(env)
    obs = sc.clear()
    for ob in layout:
        obs = sc.place(*ob)
    xy, o1, o2 = [], [], []
    for _ in range(round(seconds / DT)):
        a, _ = pol.predict(obs)
        o1.append(float(pol.controller.signal("NP4.o1")[0]))
        o2.append(float(pol.controller.signal("NP4.o2")[0]))
        obs, _, term, trunc, info = env.step(a)
        xy.append((info["x_position"], info["y_position"]))
        if term or trunc:
            break
    env.close()
    xy_a = np.asarray(xy)
    sw = count_switches(
        {"NP4.o1": o1, "NP4.o2": o2, "NP3": [1.0], "NP3.L2": [0.0], "NP3.R2": [0.0]}
    )
    return GapResult(
        controller=controller,
        min_turn_deg=float(min_turn_deg) if controller == "persistent" else math.nan,
        seconds=float(seconds),
        path_length=float(info["path_length"]),
        longest_still=longest_still(xy_a),
        net_displacement=float(np.hypot(*(xy_a[-1] - xy_a[0]))),
        collision_events=int(info["collision_events"]),
        np4_switches=sw["NP4"],
        turn_locks=int(getattr(pol, "locks", 0)),
    )
