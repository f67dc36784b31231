"""Scripted obstacle scenes (paper Figs. 23-25) and the gap trap, in the obstacle env.

:class:`PlaceObstacles` empties the arena at reset and puts obstacles down at a chosen step
(``env.unwrapped.place_obstacle`` in the robot's heading frame); the episode runs through
:func:`amos_gym.rollout.run_episode` on it.

- :data:`SCENES` / :func:`scene_trial`: the robot walks forward; an obstacle appears beside the
  left middle leg (Fig. 23), at the front left (Fig. 24) or square ahead (Fig. 25), with the
  paper's timing; :func:`scene_summary` measures the reaction.
- :data:`GAP_LAYOUT` / :func:`gap_trial` (beyond the paper): two boxes ahead with a gap
  narrower than the robot, the ping-pong trap of NP4, and
  :class:`~amos_gym.control.PersistentTurnPolicy`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.control.persistence import PERSIST_DEG
from amos_gym.control.policies import ParamsArg
from amos_gym.experiments.reactive_obstacles import PERSISTENT, env_id, make_policy
from amos_gym.experiments.signals import count_switches, ir
from amos_gym.rollout import Trace, run_episode
from amos_gym.rollout import metrics as M

Obstacle = tuple[str, float, float, float]  # pool kind, x, y (m), yaw (rad), robot frame


class PlaceObstacles(gym.Wrapper):
    """Empties the obstacle env's arena on reset and puts ``obstacles`` down at ``place_step``.

    ``obstacles``: (pool kind, x, y, yaw) in the robot's heading frame at that moment. At
    ``place_step`` 0 they are placed at reset (the first observation sees them); later, before
    the physics of that step (the step's observation sees them).
    """

    def __init__(self, env: gym.Env, place_step: int, obstacles: Sequence[Obstacle]) -> None:
        super().__init__(env)
        self.place_step = int(place_step)
        self.obstacles = [tuple(o) for o in obstacles]
        self._k = 0

    def _place(self) -> np.ndarray:
        obs = None
        for kind, x, y, yaw in self.obstacles:
            obs = self.env.unwrapped.place_obstacle(kind, x, y, yaw, frame="robot")
        return obs

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict]:
        _, info = self.env.reset(**kwargs)
        obs = self.env.unwrapped.clear_obstacles()
        self._k = 0
        if self.place_step == 0 and self.obstacles:
            obs = self._place()
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict]:
        if self._k == self.place_step and self._k > 0:
            self._place()
        self._k += 1
        return self.env.step(action)


def scene_env(
    obstacles: Sequence[Obstacle],
    place_step: int,
    steps: int,
    robot: str = "wd06",
    sensor_noise: float = 0.0,
) -> gym.Env:
    """The obstacle env (arena 0's model), emptied, with ``obstacles`` put down at
    ``place_step``, truncated after ``steps``."""
    base = gym.make(
        env_id(robot), arena_seed=0, sensor_noise=sensor_noise, max_episode_steps=int(steps)
    )
    return PlaceObstacles(base, place_step, obstacles)


# --------------------------------------------------------------------------- Figs. 23-25
#: The Fig. 23-25 scenes: obstacles in the robot frame, put down at ``place_step`` of a run of
#: ``steps`` control steps (the paper's timing).
SCENES: dict[str, dict[str, Any]] = {
    # Fig. 23: a wall along the left side, beside the left middle leg (IR_L2 ~ 1) -> FDiR.
    "side": {
        "figure": "Fig. 23",
        "obstacles": [("WALL", 0.0, 0.16, 0.0)],
        "place_step": 230,
        "steps": 400,
    },
    # Fig. 24: a small box at the front left (IR_L1, IR_FL) -> spot turn to the right.
    "front_left": {
        "figure": "Fig. 24",
        "obstacles": [("BOX_S", 0.27, 0.19, 0.0)],
        "place_step": 220,
        "steps": 400,
    },
    # Fig. 25: a wall put down in front of the robot ("the obstacles were placed in front"),
    # 24 cm ahead of the trunk centre and 5 deg off square: both sides (FL + L1, FR + R1) cross
    # NP4's switch-on level on the same step -> backward walking, then a spot turn.
    "head_on": {
        "figure": "Fig. 25",
        "obstacles": [("WALL", 0.24, 0.0, math.pi / 2 + math.radians(5.0))],
        "place_step": 140,
        "steps": 340,
    },
}
#: Steps by which the motion lags the preprocessing (NP -> I -> VRN/PSN -> motor -> servo).
MOTION_LAG = 3


@dataclass
class SceneResult:
    """One scripted scene: its run and the numbers of :func:`scene_summary`."""

    scene: str
    variant: str
    robot: str
    seed: int
    sensor_noise: float
    place_step: int
    summary: dict[str, float]
    trace: Trace = field(repr=False, compare=False)

    @property
    def window(self) -> tuple[float, float]:
        """(start, end) in s of the reaction analysed (NaN when there was none)."""
        dt = self.trace.dt
        return self.summary["on"] * dt, self.summary["off"] * dt


def scene_trial(
    scene: str,
    robot: str = "wd06",
    seed: int = 0,
    params: ParamsArg = None,
    sensor_noise: float = 0.0,
    variant: str = "paper",
) -> SceneResult:
    """Walk forward in the emptied arena; the obstacles of ``SCENES[scene]`` appear at its
    ``place_step``; the sensor-driven controller (``variant`` of :mod:`.presets`) reacts
    (run_episode, measured by :func:`scene_summary`)."""
    if scene not in SCENES:
        raise ValueError(f"unknown scene {scene!r}; use one of {', '.join(SCENES)}")
    sc = SCENES[scene]
    env = scene_env(sc["obstacles"], sc["place_step"], sc["steps"], robot, sensor_noise)
    try:
        tr = run_episode(env, make_policy(env, variant, params), seed)
    finally:
        env.close()
    return SceneResult(
        scene, variant, tr.robot, int(seed), float(sensor_noise), sc["place_step"],
        scene_summary(tr, scene, sc["place_step"]), tr,
    )  # fmt: skip


def _span(mask: np.ndarray) -> tuple[float, float]:
    idx = np.flatnonzero(mask)
    return (float(idx[0]), float(idx[-1] + 1)) if idx.size else (math.nan, math.nan)


def scene_summary(tr: Trace, scene: str, place_step: int) -> dict[str, float]:
    """The reaction of a scene (velocities in cm/s, yaw rates in deg/s, + = left, taken
    :data:`MOTION_LAG` steps after the signal; ``on``/``off``: first and last + 1 step of the
    reaction window; NaN where there was none).

    - ``side`` (Fig. 23): steps with o_NP3 < 0.5 and NP4 off (FDiR): mean I2, I3, IR_L2 and the
      motion; ``returned_forward``: o_NP3 > 0.5 again at the end; ``vx_after``: mean vx from
      1 s after the window to the end.
    - ``front_left`` (Fig. 24): steps with o1_NP4 > 0 > o2_NP4 (I5 = 1, I4 = -1, turn right): I4,
      I5 and the motion; ``fdir_*``: the o_NP3 < 0.5 window and its vx, vy.
    - ``head_on`` (Fig. 25): steps with both NP4 outputs > 0 (I4 = I5 = 1, backward) and vx over
      them; then the steps with exactly one on (a spot turn), its yaw rate and side.

    ``released`` (all scenes): both NP4 outputs off on the last step (the robot walks on).
    """
    s = {k: np.asarray(v) for k, v in tr.signals.items()}
    n = tr.steps
    after = np.arange(n) >= place_step
    vel = {
        "forward_velocity": 100.0 * np.asarray(tr.info["forward_velocity"]),
        "lateral_velocity": 100.0 * np.asarray(tr.info["lateral_velocity"]),
        "yaw_rate": np.degrees(np.asarray(tr.info["yaw_rate"])),
    }
    o1, o2 = s["NP4.o1"], s["NP4.o2"]

    def lagged(mask: np.ndarray) -> np.ndarray:
        m = np.zeros_like(mask)
        m[MOTION_LAG:] = mask[:-MOTION_LAG]
        return m

    def mean(mask: np.ndarray, x: np.ndarray) -> float:
        return float(x[mask].mean()) if mask.any() else math.nan

    def motion(out: dict[str, float], mask: np.ndarray, prefix: str = "") -> None:
        m = lagged(mask)
        for key, x in vel.items():
            out[prefix + key] = mean(m, x)

    out: dict[str, float] = {"released": float(o1[-1] < 0 and o2[-1] < 0)}
    if scene == "side":
        act = after & (s["NP3"] < 0.5) & (o1 < 0) & (o2 < 0)
        out["steps"] = float(act.sum())
        out["on"], out["off"] = _span(act)
        out["I2"], out["I3"] = mean(act, s["I2"]), mean(act, s["I3"])
        out["IR_L2"] = mean(act, ir(tr, "L2", taken=True))  # the reading taken in
        motion(out, act)
        out["returned_forward"] = float(bool(act.any()) and s["NP3"][-1] > 0.5)
        tail = np.arange(n) >= (out["off"] + round(1.0 / tr.dt) if act.any() else n)
        out["vx_after"] = mean(tail, vel["forward_velocity"])
    elif scene == "front_left":
        act = after & (o1 > 0) & (o2 < 0)
        out["steps"] = float(act.sum())
        out["on"], out["off"] = _span(act)
        out["I4"], out["I5"] = mean(act, s["I4"]), mean(act, s["I5"])
        motion(out, act)
        fdir = after & (s["NP3"] < 0.5)
        out["fdir_on"], out["fdir_off"] = _span(fdir)
        motion(out, fdir, "fdir_")
    elif scene == "head_on":
        both = after & (o1 > 0) & (o2 > 0)
        one = after & ((o1 > 0) != (o2 > 0))
        k = int(np.argmax(both)) if both.any() else -1
        turn = one & (np.arange(n) > k) if k >= 0 else one
        out["backward_steps"], out["turn_steps"] = float(both.sum()), float(turn.sum())
        out["on"], out["off"] = _span(both | turn)
        out["backward_on"], out["backward_off"] = _span(both)
        out["turn_on"], out["turn_off"] = _span(turn)
        out["I4_backward"], out["I5_backward"] = mean(both, s["I4"]), mean(both, s["I5"])
        out["forward_velocity_backward"] = mean(lagged(both), vel["forward_velocity"])
        out["yaw_rate_turn"] = mean(lagged(turn), vel["yaw_rate"])
        out["turn_right"] = float(bool(turn.any()) and (o1[turn] > 0).mean() > 0.5)
    else:
        raise ValueError(f"unknown scene {scene!r}; use one of {', '.join(SCENES)}")
    return out


# --------------------------------------------------------------------------- the gap trap
#: Two large boxes ahead with a 26 cm gap between them (the robot is 30 cm wide): the
#: ping-pong trap. NP4 turns towards one box, then the other, and the robot stays in place.
GAP_LAYOUT: tuple[Obstacle, ...] = (("BOX_L", 0.45, 0.28, 0.0), ("BOX_L", 0.45, -0.28, 0.0))
GAP_SECONDS = 40.0


@dataclass
class GapResult:
    """One run in front of the gap (metrics of :mod:`amos_gym.rollout.metrics`)."""

    controller: str
    sensor_noise: float
    min_turn_deg: float  # persistent only, else NaN
    seconds: float
    stuck_time: float  # s
    path_length: float  # m, trunk sampled once a second
    distance: float  # m, start to end
    collision_events: int
    np4_switches: int
    turn_locks: int

    @property
    def stuck(self) -> bool:
        return self.stuck_time > 0.0


def gap_trial(
    controller: str = "paper",
    seconds: float = GAP_SECONDS,
    min_turn_deg: float = PERSIST_DEG,
    layout: Sequence[Obstacle] = GAP_LAYOUT,
    robot: str = "wd06",
    seed: int = 0,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
) -> GapResult:
    """The robot starts facing the gap of ``layout`` (obstacles in its frame, placed at reset)
    and walks for ``seconds``: the ping-pong trap of the paper's NP4 (``controller`` a variant
    of :mod:`.presets`) or the fix of :class:`PersistentTurnPolicy` (``"persistent"``)."""
    steps = round(seconds / CONTROL_DT)
    env = scene_env(layout, 0, steps, robot, sensor_noise)
    kw = {"min_turn_deg": min_turn_deg} if controller == PERSISTENT else {}
    try:
        pol = make_policy(env, controller, params, **kw)
        tr = run_episode(env, pol, seed)
    finally:
        env.close()
    return GapResult(
        controller=controller,
        sensor_noise=float(sensor_noise),
        min_turn_deg=float(min_turn_deg) if controller == PERSISTENT else math.nan,
        seconds=float(seconds),
        stuck_time=M.stuck_time(tr),
        path_length=M.path_length(tr),
        distance=M.distance(tr),
        collision_events=int(M.collision_events(tr)),
        np4_switches=count_switches(tr.signals)["NP4"],
        turn_locks=int(getattr(pol, "locks", 0)),
    )
