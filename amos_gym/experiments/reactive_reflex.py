"""The protective reflex in the loop (paper Sect. 7.1, Fig. 21, note 7).

:func:`reflex_trial`: turned upside down while walking (``AmosWD0xReflex-v0``), the robot takes
the protective posture (front TC fully forward, the other TC fully backward, every CTr and FTi at
maximum: +-1 in normalised joint units, within :data:`POSTURE_TOL` = 10 % of the range) within
1 s, holds it while upside down and walks on once turned back. The delay chain UD -> NP1 -> I1
-> motor neurons is counted in network steps, and the joints' peak speed during the transition
gives the servo's share.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.control import SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.robots import get_robot

DT = ro.DT
#: Posture tolerance: 10 % of the normalised joint range [-1, 1].
POSTURE_TOL = 0.2
#: Reflex latency limit (s) from the flip to the posture.
REFLEX_LATENCY_LIMIT = 1.0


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

    def passed(self) -> dict[str, bool]:
        return {
            "posture within 1 s": self.latency <= REFLEX_LATENCY_LIMIT,
            "held while upside down": self.hold_after_reached >= 0.99,
            "stands still while upside down": self.speed_upside < 1.0,
            "walks on after the return": self.speed_after >= 0.5 * self.speed_before > 0.0,
        }


def _first(mask: np.ndarray, start: int = 0) -> int:
    idx = np.flatnonzero(mask[start:])
    return int(idx[0]) + start if idx.size else -1


def reflex_trial(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = 20.0,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    **env_kw: Any,
) -> ReflexResult:
    """Run ``AmosWD0xReflex-v0`` with the sensor-driven policy and measure the reflex."""
    spec = get_robot(robot)
    env = gym.make(
        f"Amos{spec.name.upper()}Reflex-v0",
        max_episode_steps=round(seconds / DT),
        sensor_noise=sensor_noise,
        **env_kw,
    )
    pol = SensorDrivenPolicy.from_env(env, params=params)
    obs, info = env.reset(seed=seed)
    u = env.unwrapped
    sq, sud = u.observation_structure["joint_angles"], u.observation_structure["ud"]
    posture = spec.reflex_activation
    half = 0.5 * (np.asarray(spec.act_high) - np.asarray(spec.act_low))
    rec: dict[str, list[float]] = {
        k: []
        for k in ("ud_obs", "np1", "i1", "act_err", "q_err", "flipped", "v", "speed", "x", "y")
    }
    q_prev = obs[sq].copy()
    qspeed: list[float] = []
    for _ in range(round(seconds / DT)):
        rec["ud_obs"].append(float(obs[sud][0]))
        a, _ = pol.predict(obs)
        pp = pol.controller.preprocessing()
        rec["np1"].append(float(pp["NP1"][0]))
        rec["i1"].append(float(pp["I1"][0]))
        rec["act_err"].append(float(np.max(np.abs(a - posture))))
        obs, _, term, trunc, info = env.step(a)
        q = obs[sq]
        qspeed.append(float(np.max(np.abs(q - q_prev) * half)) / DT)
        q_prev = q.copy()
        rec["q_err"].append(float(np.max(np.abs(q - posture))))
        rec["flipped"].append(float(info["flipped"]))
        rec["v"].append(float(info["forward_velocity"]))
        rec["speed"].append(float(math.hypot(info["x_velocity"], info["y_velocity"])))
        rec["x"].append(float(info["x_position"]))
        rec["y"].append(float(info["y_position"]))
        if term or trunc:
            break
    env.close()
    r = {k: np.asarray(v) for k, v in rec.items()}
    flipped = r["flipped"] > 0.5
    k_flip = _first(flipped)  # the step whose pre-step script turned the robot over
    k_back = _first(~flipped, max(k_flip, 0))
    if k_flip < 0:
        raise RuntimeError("the robot was not turned over in this episode; lengthen it")
    if k_back < 0:
        k_back = len(flipped)
    # the observation of step k is fed to the policy at step k + 1
    k_ud = k_flip + 1
    held = r["q_err"] <= POSTURE_TOL
    k_post = _first(held[k_flip:k_back]) + k_flip if held[k_flip:k_back].any() else -1
    latency = (k_post + 1 - k_flip) * DT if k_post >= 0 else math.inf
    upside = np.arange(k_flip, k_back)
    after = np.arange(k_post, k_back) if k_post >= 0 else np.arange(0)
    n1 = _first(r["np1"] > 0.5, k_ud)
    i1 = _first(r["i1"] > 0.5, k_ud)
    mo = _first(r["act_err"] <= POSTURE_TOL, k_ud)
    rel = _first(r["np1"] < 0.5, k_back + 1) if k_back < len(flipped) else -1
    speeds = np.asarray(qspeed)
    k1 = round(1.0 / DT)
    k2 = min(k_back + round(2.0 / DT), len(flipped))
    disp = 0.0
    if k_back < len(flipped):
        dx = r["x"][-1] - r["x"][k_back - 1]
        dy = r["y"][-1] - r["y"][k_back - 1]
        disp = float(math.hypot(dx, dy)) * (1.0 if r["v"][k_back:].mean() >= 0 else -1.0)
    return ReflexResult(
        robot=spec.name,
        seed=int(seed),
        sensor_noise=float(sensor_noise),
        flip_time=k_flip * DT,
        unflip_time=k_back * DT,
        latency=latency,
        chain_np1=n1 - k_ud + 1 if n1 >= 0 else -1,
        chain_i1=i1 - k_ud + 1 if i1 >= 0 else -1,
        chain_motor=mo - k_ud + 1 if mo >= 0 else -1,
        hold_fraction=float(held[upside].mean()) if upside.size else math.nan,
        hold_after_reached=float(held[after].mean()) if after.size else 0.0,
        max_error_held=float(r["q_err"][after].max()) if after.size else math.nan,
        peak_joint_speed=float(speeds[k_flip : max(k_post, k_flip) + 1].max()),
        release_steps=rel - k_back if rel >= 0 else -1,
        speed_upside=100.0 * float(r["speed"][after].mean()) if after.size else math.nan,
        speed_before=100.0 * float(r["v"][k1:k_flip].mean()),
        speed_after=100.0 * float(r["v"][k2:].mean()) if k2 < len(flipped) else math.nan,
        displacement_after=disp,
    )
