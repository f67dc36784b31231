"""The protective reflex in the loop (paper Sect. 7.1, Fig. 21, note 7).

:func:`reflex_trial`: turned upside down while walking (``AmosWD0xReflex-v0``), the robot takes
the protective posture (front TC fully forward, the other TC fully backward, every CTr and FTi at
maximum: +-1 in normalised joint units, within :data:`POSTURE_TOL` = 10 % of the range) within
1 s, holds it while upside down and walks on once turned back. The delay chain UD -> NP1 -> I1
-> motor neurons is counted in network steps, and the joints' peak speed during the transition
gives the servo's share. The episode runs through :func:`amos_gym.rollout.run_episode`; the
measurement (:func:`reflex_result`) is a function of its Trace.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.control import SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.experiments.signals import first
from amos_gym.robots import get_robot
from amos_gym.rollout import Trace, run_episode
from amos_gym.rollout import metrics as M

#: Posture tolerance: 10 % of the normalised joint range [-1, 1].
POSTURE_TOL = 0.2
#: Reflex latency limit (s) from the flip to the posture.
REFLEX_LATENCY_LIMIT = 1.0
#: Episode length (s) of a reflex trial (the env's flip and hold times are its defaults).
REFLEX_SECONDS = 20.0
#: Fig. 21's timing: turned over at step 280, back at step 420 (paper), as env kwargs.
FIG21_STEPS = (280, 420)


def fig21_timing(flip_step: int = FIG21_STEPS[0], unflip_step: int = FIG21_STEPS[1]) -> dict:
    """Reflex env kwargs that turn the robot over at control step ``flip_step`` (0-based) and
    back at ``unflip_step``: the env flips at the first step whose start time is >= the flip
    time."""
    if not 0 < flip_step < unflip_step:
        raise ValueError(f"need 0 < flip_step < unflip_step, got {flip_step}, {unflip_step}")
    t1 = (flip_step - 0.5) * CONTROL_DT
    hold = (unflip_step - flip_step) * CONTROL_DT
    return {"flip_time_range": (t1, t1), "hold_time_range": (hold, hold)}


@dataclass
class ReflexResult:
    """One reflex episode (Fig. 21): walk, turned upside down, turned back, walk on."""

    robot: str
    seed: int
    sensor_noise: float
    flip_time: float  # s, the env turns the robot over at the start of this step
    unflip_time: float  # s
    latency: float  # s, flip -> every joint within POSTURE_TOL of the posture
    chain_np1: int  # network steps from the first UD-high observation to NP1 > 0.5
    chain_i1: int  # ... to I1 > 0.5
    chain_motor: int  # ... to every motor output within POSTURE_TOL of the posture
    hold_fraction: float  # of the upside-down steps with the posture held (latency included)
    hold_after_reached: float  # of the upside-down steps after the posture was first reached
    max_error_held: float  # max |q - P| (normalised) while held
    peak_joint_speed: float  # rad/s, fastest joint during the transition (servo speed)
    release_steps: int  # network steps from the first UD-low observation to NP1 < 0.5
    speed_upside: float  # cm/s, mean trunk speed while upside down after the posture is reached
    speed_before: float  # cm/s, mean forward velocity from 1 s to the flip
    speed_after: float  # cm/s, mean forward velocity from 2 s after the return to the end
    displacement_after: float  # m, forward displacement from the return to the end
    trace: Trace | None = field(default=None, repr=False, compare=False)

    def passed(self) -> dict[str, bool]:
        return {
            "posture within 1 s": self.latency <= REFLEX_LATENCY_LIMIT,
            "held while upside down": self.hold_after_reached >= 0.99,
            "stands still while upside down": self.speed_upside < 1.0,
            "walks on after the return": self.speed_after >= 0.5 * self.speed_before > 0.0,
        }


def reflex_run(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = REFLEX_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    **env_kw: Any,
) -> Trace:
    """``AmosWD0xReflex-v0`` with the sensor-driven policy, ``seconds`` long."""
    spec = get_robot(robot)
    env = gym.make(
        f"Amos{spec.name.upper()}Reflex-v0",
        max_episode_steps=round(seconds / CONTROL_DT),
        sensor_noise=sensor_noise,
        **env_kw,
    )
    try:
        return run_episode(env, SensorDrivenPolicy.from_env(env, params=params), seed)
    finally:
        env.close()


def reflex_result(tr: Trace, seed: int = 0, sensor_noise: float = 0.0) -> ReflexResult:
    """Measure the reflex in a trace of :func:`reflex_run`."""
    spec = get_robot(tr.robot)
    dt, n = tr.dt, tr.steps
    posture = spec.reflex_activation
    q = np.asarray(tr.observations["joint_angles"])
    q_err = np.abs(q - posture).max(axis=1)
    act_err = np.abs(np.asarray(tr.actions) - posture).max(axis=1)
    half = 0.5 * (np.asarray(spec.act_high) - np.asarray(spec.act_low))
    qspeed = np.r_[0.0, (np.abs(np.diff(q, axis=0)) * half).max(axis=1) / dt]
    flipped = np.asarray(tr.info["flipped"]) > 0.5
    k_flip = first(flipped)  # the step whose pre-step script turned the robot over
    if k_flip < 0:
        raise RuntimeError("the robot was not turned over in this episode; lengthen it")
    k_back = first(~flipped, k_flip)
    if k_back < 0:
        k_back = n
    k_ud = k_flip + 1  # the observation of step k is taken in at step k + 1
    held = q_err <= POSTURE_TOL
    k_post = first(held[k_flip:k_back])
    k_post = k_post + k_flip if k_post >= 0 else -1
    upside = np.arange(k_flip, k_back)
    after = np.arange(k_post, k_back) if k_post >= 0 else np.arange(0)
    np1, i1 = np.asarray(tr.signals["NP1"]), np.asarray(tr.signals["I1"])
    n1, c1, mo = first(np1 > 0.5, k_ud), first(i1 > 0.5, k_ud), first(act_err <= POSTURE_TOL, k_ud)
    rel = first(np1 < 0.5, k_back + 1) if k_back < n else -1
    fv, lv = np.asarray(tr.info["forward_velocity"]), np.asarray(tr.info["lateral_velocity"])
    speed = np.hypot(fv, lv)  # |trunk displacement| / dt
    disp = 0.0
    if k_back < n:
        dx, dy = tr.xy[-1] - tr.xy[k_back]
        disp = float(math.hypot(dx, dy)) * (1.0 if fv[k_back:].mean() >= 0 else -1.0)
    t_back = k_back * dt
    return ReflexResult(
        robot=tr.robot,
        seed=int(seed),
        sensor_noise=float(sensor_noise),
        flip_time=k_flip * dt,
        unflip_time=t_back,
        latency=(k_post + 1 - k_flip) * dt if k_post >= 0 else math.inf,
        chain_np1=n1 - k_ud + 1 if n1 >= 0 else -1,
        chain_i1=c1 - k_ud + 1 if c1 >= 0 else -1,
        chain_motor=mo - k_ud + 1 if mo >= 0 else -1,
        hold_fraction=float(held[upside].mean()) if upside.size else math.nan,
        hold_after_reached=float(held[after].mean()) if after.size else 0.0,
        max_error_held=float(q_err[after].max()) if after.size else math.nan,
        peak_joint_speed=float(qspeed[k_flip : max(k_post, k_flip) + 1].max()),
        release_steps=rel - k_back if rel >= 0 else -1,
        speed_upside=100.0 * float(speed[after].mean()) if after.size else math.nan,
        speed_before=100.0 * M.mean_velocity(tr, 1.0, k_flip * dt)[0],
        speed_after=100.0 * M.mean_velocity(tr, t_back + 2.0)[0],
        displacement_after=disp,
        trace=tr,
    )


def reflex_trial(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = REFLEX_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    **env_kw: Any,
) -> ReflexResult:
    """:func:`reflex_run` measured by :func:`reflex_result` (the trace is kept in ``.trace``)."""
    tr = reflex_run(robot, seed, seconds, sensor_noise, params, **env_kw)
    return reflex_result(tr, seed, sensor_noise)
