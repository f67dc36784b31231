"""The escape behaviour in the loop (paper Sects. 6.1, 7.2, Fig. 22).

:func:`escape_trial`: a pursuer approaches from behind (``AmosWD0xEscape-v0``); NP2 switches the
CPG to fast walking, and, as a fixed action pattern, the fast walking lasts past the moment the
rear IR reading falls below NP2's switch-on level (~0.49) until it falls below the switch-off
level (~0.07). The episode runs through :func:`amos_gym.rollout.run_episode`;
:func:`escape_result` measures its Trace.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from amos_gym.contract import CONTROL_DT
from amos_gym.control import SensorDrivenPolicy
from amos_gym.control.policies import ParamsArg
from amos_gym.envs.escape import EscapeScenario
from amos_gym.experiments.reactive_obstacles import SwitchLevels, switch_levels
from amos_gym.experiments.signals import first, ir
from amos_gym.neural.analysis import frequency_hz
from amos_gym.robots import get_robot
from amos_gym.rollout import Trace, run_episode
from amos_gym.rollout import metrics as M

#: Paper (AMOS-WD06 hardware, Sect. 6.1 / 7.2): normal and escape speed, cm/s.
PAPER_NORMAL_SPEED = 6.5
PAPER_ESCAPE_SPEED = 25.6
#: Escape speed-up the issue asks for (the paper has 25.6 / 6.5 = 3.9).
ESCAPE_RATIO_TARGET = 2.5
#: Pursuer keywords of the escape env that the experiment sets; the rest are the env's
#: defaults (:func:`pursuer`). A fixed start at 8 s leaves 7 s of normal walking to measure.
ESCAPE_ENV_KW: dict[str, Any] = {"start_time_range": (8.0, 8.0)}
ESCAPE_SECONDS = 30.0
#: A shorter approach (s) run once for comparison: it ends before the pursuer is near enough to
#: switch NP2 on while the robot walks at its normal speed.
SHORT_APPROACH_TIME = 6.0
#: Time (s) skipped after NP2 switches on before the escape speed is averaged (CPG transition).
ESCAPE_SKIP_S = 0.5
_PURSUER = (
    "start_time_range",
    "start_gap",
    "approach_speed",
    "approach_time",
    "retreat_speed",
    "retreat_time",
)


def pursuer(**kw: Any) -> dict[str, Any]:
    """The pursuer of the escape env: its defaults (``EscapeScenario``), updated by ``kw``."""
    sig = inspect.signature(EscapeScenario.__init__).parameters
    return {**{k: sig[k].default for k in _PURSUER}, **kw}


@dataclass
class EscapeResult:
    """One escape episode (Fig. 22)."""

    robot: str
    seed: int
    sensor_noise: float
    pursuer: dict[str, Any]
    body_length: float  # m
    normal_speed: float  # cm/s, mean forward velocity from 1 s until the pursuer appears
    escape_speed: float  # cm/s, mean forward velocity while NP2 > 0.5 (after ESCAPE_SKIP_S)
    peak_escape_speed: float  # cm/s, best 1 s window while NP2 > 0.5
    normal_frequency: float  # Hz, of the TL1 motor output before the pursuer appears
    escape_frequency: float  # Hz, while NP2 > 0.5
    np2_on_level: float  # quasi-static switch-on / switch-off readings of NP2
    np2_off_level: float
    stimulus_time: float  # s, first IR_RP taken in >= the switch-on level
    np2_on_time: float  # s, NP2 > 0.5
    stimulus_drop_time: float  # s, last IR_RP >= the switch-on level while NP2 is on
    np2_off_time: float  # s, NP2 < 0.5 again
    reading_at_off: float  # IR_RP taken in at the NP2 switch-off
    max_reading: float
    trace: Trace | None = field(default=None, repr=False, compare=False)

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


def escape_run(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = ESCAPE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    **env_kw: Any,
) -> tuple[Trace, dict[str, Any]]:
    """``AmosWD0xEscape-v0`` (pursuer :data:`ESCAPE_ENV_KW`, updated by ``env_kw``) with the
    sensor-driven policy; returns the trace and the pursuer (its start time included)."""
    spec = get_robot(robot)
    kw = {**ESCAPE_ENV_KW, **env_kw}
    env = gym.make(
        f"Amos{spec.name.upper()}Escape-v0",
        max_episode_steps=round(seconds / CONTROL_DT),
        sensor_noise=sensor_noise,
        **kw,
    )
    try:
        tr = run_episode(env, SensorDrivenPolicy.from_env(env, params=params), seed)
        start = env.unwrapped.pursuer_start_time  # drawn at reset from start_time_range
    finally:
        env.close()
    return tr, {**pursuer(**kw), "start_time": start}


def escape_result(
    tr: Trace,
    chase: dict[str, Any],
    seed: int = 0,
    sensor_noise: float = 0.0,
    levels: SwitchLevels | None = None,
) -> EscapeResult:
    """Measure the escape in a trace of :func:`escape_run` (``chase``: its pursuer)."""
    levels = levels or switch_levels()
    dt, t = tr.dt, tr.t
    rp = np.nan_to_num(ir(tr, "RP", taken=True))  # the reading NP2 took in at each step
    np2 = np.asarray(tr.signals["NP2"])
    v = 100.0 * np.asarray(tr.info["forward_velocity"])
    tl1 = np.asarray(tr.actions)[:, tr.action_names.index("TL1")]
    start = float(chase["start_time"])
    k1, k_start = round(1.0 / dt), round(start / dt)
    normal = 100.0 * M.mean_velocity(tr, 1.0, start)[0]
    on = np2 > 0.5
    k_on, k_stim = first(on), first(rp >= levels.np2_on)
    nan = math.nan
    esc = peak = drop_t = on_t = off_t = at_off = f_esc = nan
    if k_on >= 0:
        k_off = first(~on, k_on)
        k_off = len(on) if k_off < 0 else k_off
        on_t = float(t[k_on])
        esc = 100.0 * M.mean_velocity(tr, on_t + ESCAPE_SKIP_S - dt, k_off * dt)[0]
        w = round(1.0 / dt)
        vs = v[k_on:k_off]
        peak = float(np.convolve(vs, np.ones(w) / w, mode="valid").max()) if vs.size >= w else nan
        above = np.flatnonzero(rp[k_on:k_off] >= levels.np2_on)
        drop_t = float(t[k_on + above[-1]]) if above.size else nan
        off_t = float(t[k_off]) if k_off < len(on) else nan
        at_off = float(rp[k_off]) if k_off < len(on) else nan
        f_esc = frequency_hz(tl1[k_on:k_off], 1.0 / dt)
    return EscapeResult(
        robot=tr.robot,
        seed=int(seed),
        sensor_noise=float(sensor_noise),
        pursuer=dict(chase),
        body_length=float(get_robot(tr.robot).body_length),
        normal_speed=normal,
        escape_speed=esc,
        peak_escape_speed=peak,
        normal_frequency=frequency_hz(tl1[k1:k_start], 1.0 / dt),
        escape_frequency=f_esc,
        np2_on_level=levels.np2_on,
        np2_off_level=levels.np2_off,
        stimulus_time=float(t[k_stim]) if k_stim >= 0 else nan,
        np2_on_time=on_t,
        stimulus_drop_time=drop_t,
        np2_off_time=off_t,
        reading_at_off=at_off,
        max_reading=float(rp.max()),
        trace=tr,
    )


def escape_trial(
    robot: str = "wd06",
    seed: int = 0,
    seconds: float = ESCAPE_SECONDS,
    sensor_noise: float = 0.0,
    params: ParamsArg = None,
    levels: SwitchLevels | None = None,
    **env_kw: Any,
) -> EscapeResult:
    """:func:`escape_run` measured by :func:`escape_result` (the trace is kept in ``.trace``)."""
    tr, chase = escape_run(robot, seed, seconds, sensor_noise, params, **env_kw)
    return escape_result(tr, chase, seed, sensor_noise, levels or switch_levels(params))
