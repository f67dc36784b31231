"""The escape behaviour in the loop (paper Sects. 6.1, 7.2, Fig. 22).

:func:`escape_trial`: a pursuer approaches from behind (``AmosWD0xEscape-v0``); NP2 switches the
CPG to fast walking, and, as a fixed action pattern, the fast walking lasts past the moment the
rear IR reading falls below NP2's switch-on level (~0.49) until it falls below the switch-off
level (~0.07).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.control import SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.experiments import reactive_obstacles as ro
from amos_gym.experiments.reactive_reflex import DT, _first
from amos_gym.robots import get_robot

#: Paper (AMOS-WD06 hardware, Sect. 6.1 / 7.2): normal and escape speed, cm/s.
PAPER_NORMAL_SPEED = 6.5
PAPER_ESCAPE_SPEED = 25.6
#: Escape speed-up the issue asks for (the paper has 25.6 / 6.5 = 3.9).
ESCAPE_RATIO_TARGET = 2.5

#: The pursuer of the escape test (kwargs of ``AmosEscapeEnv``). It appears 8 s into the
#: episode 0.6 m behind the rear IR sensor, approaches at 0.15 m/s (world frame) for 10 s,
#: falls back at 0.08 m/s for 8 s and is then gone (the env's defaults, at a fixed start time).
#: A 6 s approach from 0.6 m (:data:`ESCAPE_ENV_DEFAULTS`) ends before the pursuer is near
#: enough (7.7 cm, IR_RP = 0.49) to switch NP2 on while the robot walks at its normal speed.
ESCAPE_ENV_KW: dict[str, Any] = {
    "start_time_range": (8.0, 8.0),
    "start_gap": 0.6,
    "approach_speed": 0.15,
    "approach_time": 10.0,
    "retreat_speed": 0.08,
    "retreat_time": 8.0,
}
ESCAPE_SECONDS = 30.0
#: The env's first pursuer defaults (a 6 s approach), run once to document why the approach
#: has to last 10 s.
ESCAPE_ENV_DEFAULTS: dict[str, Any] = {
    "start_time_range": (2.0, 6.0),
    "start_gap": 0.6,
    "approach_speed": 0.15,
    "approach_time": 6.0,
    "retreat_speed": 0.08,
    "retreat_time": 6.0,
}
#: Steps skipped after NP2 switches on before the escape speed is averaged (CPG transition).
ESCAPE_SKIP_S = 0.5


@dataclass
class EscapeResult:
    """One escape episode (Fig. 22)."""

    robot: str
    seed: int
    sensor_noise: float
    pursuer: dict[str, Any]
    body_length: float  # m
    normal_speed: float  # cm/s, mean forward velocity before the pursuer appears (NP2 < 0.5)
    escape_speed: float  # cm/s, mean forward velocity while NP2 > 0.5 (after ESCAPE_SKIP_S)
    peak_escape_speed: float  # cm/s, best 1 s window while NP2 > 0.5
    np2_on_level: float  # quasi-static switch-on / switch-off readings of NP2
    np2_off_level: float
    stimulus_time: float  # s, first IR_RP >= the switch-on level
    np2_on_time: float  # s, NP2 > 0.5
    stimulus_drop_time: float  # s, last IR_RP >= the switch-on level while NP2 is on
    np2_off_time: float  # s, NP2 < 0.5 again
    reading_at_off: float  # IR_RP at the NP2 switch-off
    max_reading: float
    trace: dict[str, list[float]] = field(default_factory=dict, repr=False)

    @property
    def ratio(self) -> float:
        return self.escape_speed / self.normal_speed if self.normal_speed > 0 else math.nan

    @property
    def persistence(self) -> float:
        """s of fast walking after the stimulus fell below the switch-on level."""
        return self.np2_off_time - self.stimulus_drop_time

    def passed(self) -> dict[str, bool]:
        return {
            f"escape / normal >= {ESCAPE_RATIO_TARGET}": self.ratio >= ESCAPE_RATIO_TARGET,
            "fast walking outlasts the stimulus": (
                math.isfinite(self.persistence) and self.persistence >= 0.2
            ),
            "NP2 off only below its switch-off level": (
                math.isfinite(self.reading_at_off) and self.reading_at_off <= self.np2_off_level
            ),
        }


def escape_trial(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = ESCAPE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    keep_trace: bool = False,
    **env_kw: Any,
) -> EscapeResult:
    """Run ``AmosWD0xEscape-v0`` (pursuer :data:`ESCAPE_ENV_KW`) and measure the escape."""
    spec = get_robot(robot)
    kw = {**ESCAPE_ENV_KW, **env_kw}
    levels = ro.switch_levels(params)
    env = gym.make(
        f"Amos{spec.name.upper()}Escape-v0",
        max_episode_steps=round(seconds / DT),
        sensor_noise=sensor_noise,
        **kw,
    )
    pol = SensorDrivenPolicy.from_env(env, params=params)
    obs, info = env.reset(seed=seed)
    u = env.unwrapped
    i_rp = u.observation_structure["ir"].start + list(spec.ir_names).index("RP")
    rp, np2, v, t, phase = [], [], [], [], []
    for k in range(round(seconds / DT)):
        a, _ = pol.predict(obs)
        rp.append(float(obs[i_rp]))  # the reading NP2 took in at this step
        np2.append(float(pol.controller.signal("NP2")[0]))
        obs, _, term, trunc, info = env.step(a)
        v.append(100.0 * float(info["forward_velocity"]))
        t.append((k + 1) * DT)
        phase.append(info["pursuer_phase"])
        if term or trunc:
            break
    env.close()
    rp_a, np2_a, v_a, t_a = map(np.asarray, (rp, np2, v, t))
    start = float(info["pursuer_start_time"])
    k_start = round(start / DT)
    k1 = round(1.0 / DT)
    normal = float(v_a[k1:k_start][np2_a[k1:k_start] < 0.5].mean())
    on = np2_a > 0.5
    k_on = _first(on)
    k_stim = _first(rp_a >= levels.np2_on)
    nan = math.nan
    if k_on < 0:
        esc = peak = drop_t = off_t = at_off = nan
        on_t = nan
    else:
        k_off = _first(~on, k_on)
        if k_off < 0:
            k_off = len(on)
        seg = np.arange(k_on + round(ESCAPE_SKIP_S / DT), k_off)
        esc = float(v_a[seg].mean()) if seg.size else nan
        w = round(1.0 / DT)
        vs = v_a[k_on:k_off]
        peak = float(np.convolve(vs, np.ones(w) / w, mode="valid").max()) if vs.size >= w else nan
        above = np.flatnonzero(rp_a[k_on:k_off] >= levels.np2_on)
        drop_t = t_a[k_on + above[-1]] if above.size else nan
        on_t = float(t_a[k_on])
        off_t = float(t_a[k_off]) if k_off < len(on) else nan
        # NP2 at step k_off responded to the reading taken in at that step
        at_off = float(rp_a[k_off]) if k_off < len(on) else nan
    trace = {"t": t, "IR_RP": rp, "NP2": np2, "v": v} if keep_trace else {}
    return EscapeResult(
        robot=spec.name,
        seed=int(seed),
        sensor_noise=float(sensor_noise),
        pursuer={**kw, "start_time": start},
        body_length=float(spec.body_length),
        normal_speed=normal,
        escape_speed=esc,
        peak_escape_speed=peak,
        np2_on_level=levels.np2_on,
        np2_off_level=levels.np2_off,
        stimulus_time=float(t_a[k_stim]) if k_stim >= 0 else nan,
        np2_on_time=on_t,
        stimulus_drop_time=float(drop_t),
        np2_off_time=off_t,
        reading_at_off=at_off,
        max_reading=float(rp_a.max()),
        trace=trace,
    )
