"""The Gymnasium face of one row: :class:`AmosEnv`, a ``MujocoEnv`` over :class:`~.core.Rows`.

The env is composed of the scene (:mod:`.scene`), sensing (:mod:`.sensing`), actuation
(:mod:`.actuation`), physics (:mod:`.physics`) and its task's :class:`~.core.Scenario`, stepped
by :class:`~.core.Rows` with one row. The vector env (:mod:`.vector`) and the batched evaluator
(:func:`amos_gym.rollout.evaluate`) step the same ``Rows`` with many rows.

Conventions (``docs/contract.md``): actions in the motor order ``TR1, CR1, FR1, TR2, ...`` with the
paper's signs (TC + forward, CTr + elevation, FTi + extension); IR readings and UD in [0, 1].
"""

from __future__ import annotations

import os
from typing import Any

import mujoco
import numpy as np
from gymnasium import error, utils
from gymnasium.envs.mujoco import MujocoEnv
from gymnasium.spaces import Box

from amos_gym.envs.arguments import check_task_kwargs
from amos_gym.envs.core import Info, Rows, Scenario
from amos_gym.envs.scene import TRACK_CAMERA, build_model, quat_yaw

_ROW = np.zeros(1, dtype=np.intp)


def scalar_info(info: Info, i: int = 0) -> dict[str, Any]:
    """Row ``i`` of a batched info dict as plain Python values (a vector as a tuple)."""
    return {key: v.item(i) if v.ndim == 1 else tuple(v[i].tolist()) for key, v in info.items()}


class AmosEnv(MujocoEnv, utils.EzPickle):
    """Base class; the task classes (``AmosWalkEnv`` first) hold the full specification.

    ``scenario_class`` is the task's :class:`~.core.Scenario`; every keyword argument except the
    rendering ones (``render_mode``, ``width``, ``height``, ``camera``) goes to it, and an
    unknown one raises :class:`~.arguments.UnknownArgumentError` (a ``TypeError`` and a
    ``ValueError``) naming it and listing the valid ones. The episode's per-row state is
    ``self.rows.state``.
    """

    scenario_class: type[Scenario] = Scenario
    metadata = {  # noqa: RUF012 (Gymnasium's convention); render_fps is set per instance
        "render_modes": ["human", "rgb_array", "depth_array", "rgbd_tuple"],
    }

    def __init__(
        self,
        robot: str = "wd06",
        render_mode: str | None = None,
        width: int = 640,
        height: int = 480,
        camera: str | int | None = None,
        **kwargs: Any,
    ) -> None:
        check_task_kwargs(self.scenario_class, kwargs, type(self).__name__)
        utils.EzPickle.__init__(
            self,
            robot=robot,
            render_mode=render_mode,
            width=width,
            height=height,
            camera=camera,
            **kwargs,
        )
        if render_mode == "human" and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        ):
            raise RuntimeError(
                "render_mode='human' needs a display (DISPLAY is not set); on a headless "
                "machine use render_mode='rgb_array' (rendered through EGL)"
            )
        self.scenario = self.scenario_class(robot=robot, **kwargs)
        self.robot = self.scenario.robot
        self._started = False
        self._options: dict[str, Any] | None = None
        MujocoEnv.__init__(
            self,
            str(self.scenario.xml_path),
            self.scenario.frame_skip,
            observation_space=None,
            render_mode=render_mode,
            width=width,
            height=height,
            camera_id=camera if isinstance(camera, int) else None,
            camera_name=TRACK_CAMERA
            if camera is None
            else (camera if isinstance(camera, str) else None),
            visual_options={int(mujoco.mjtVisFlag.mjVIS_RANGEFINDER): False},
        )
        self.metadata = {**AmosEnv.metadata, "render_fps": round(1.0 / self.dt)}
        s = self.rows.sensing
        self.observation_space = Box(low=s.obs_low, high=s.obs_high, dtype=np.float64)
        self.init_qpos = self.rows.index.home_qpos.copy()

    def _initialize_simulation(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        model = build_model(
            self.scenario.xml_path, self.scenario.scene_edit, self.width, self.height
        )
        data = mujoco.MjData(model)
        self.rows = Rows(self.scenario, 1, model=model, datas=[data], own_model=True)
        return model, data

    def _set_action_space(self) -> Box:
        n = self.rows.actuation.n
        self.action_space = Box(low=-1.0, high=1.0, shape=(n,), dtype=np.float32)
        return self.action_space

    # ------------------------------------------------------------------------ names
    @property
    def action_names(self) -> tuple[str, ...]:
        return self.rows.actuation.names

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(self.robot.joint_names)

    @property
    def leg_names(self) -> tuple[str, ...]:
        return tuple(leg.name for leg in self.robot.legs)

    @property
    def observation_structure(self) -> dict[str, slice]:
        """Observation group name -> slice of the observation vector."""
        return self.rows.observation_structure

    @property
    def mass(self) -> float:
        """The robot's mass (kg) in this episode (randomized with ``randomize``)."""
        return float(self.rows.mass[0])

    # ------------------------------------------------------------------------ episode
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        self._options = options
        return super().reset(seed=seed, options=options)

    def reset_model(self) -> np.ndarray:
        obs, info = self.rows.reset(_ROW, [self.np_random], [self._options])
        self._reset_info = scalar_info(info)
        self._started = True
        return obs[0]

    def _get_reset_info(self) -> dict[str, Any]:
        return self._reset_info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._started:
            raise error.ResetNeeded("call env.reset() before env.step()")
        a = np.asarray(action, dtype=np.float64)
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"action has shape {a.shape}, expected {self.action_space.shape} "
                f"(one motor output per joint: {', '.join(self.action_names)})"
            )
        obs, reward, terminated, truncated, info = self.rows.step(_ROW, a[None])
        if self.render_mode == "human":
            self.render()
        return obs[0], float(reward[0]), bool(terminated[0]), bool(truncated[0]), scalar_info(info)

    # ------------------------------------------------------------------------ state
    def observe(self) -> np.ndarray:
        """The observation of the current state, e.g. after moving mocap bodies and mj_forward.

        With ``sensor_noise`` each call draws new noise from the env's RNG.
        """
        rows = self.rows
        rows.physics.capture(_ROW)
        rows.readings[_ROW] = rows.sensing.read(
            rows.physics.sensordata[_ROW],
            [self.np_random],
            rows.task_values[_ROW],
            **rows.sensing_rows(_ROW),
        )
        rows.obs[_ROW] = rows.sensing.observation(rows.readings[_ROW])
        return rows.obs[0].copy()

    def robot_pose(self) -> tuple[float, float, float]:
        """(x, y, yaw) of the trunk (m, m, rad) from the free joint."""
        a = self.rows.index.qadr
        q = self.data.qpos[a : a + 7]
        return float(q[0]), float(q[1]), float(quat_yaw(q[3:7]))

    def reading(self, group: str) -> np.ndarray:
        """The last reading of any observation group (``sensing.BASE_GROUPS`` or a task group),
        whether or not the observation includes it."""
        sl = self.rows.sensing.slices.get(group)
        if sl is None:
            raise KeyError(
                f"no observation group {group!r}; groups: {tuple(self.rows.sensing.slices)}"
            )
        return self.rows.readings[0, sl].copy()

    @property
    def ir(self) -> np.ndarray:
        """The 7 IR readings in [0, 1] of the last step (FR, FL, R1, L1, R2, L2, RP)."""
        return self.rows.sensing.ir(self.rows.readings)[0].copy()

    @property
    def ud(self) -> float:
        """UD of the last step as observed (with sensor noise)."""
        return float(self.rows.readings[0, self.rows.sensing.slices["ud"].start])

    @property
    def ud_true(self) -> float:
        """UD of the last step without noise."""
        return float(self.rows.ud_true[0])

    @property
    def joint_norm(self) -> np.ndarray:
        """Joint angles normalised by the action mapping, clipped to [-1, 1]."""
        return self.rows.sensing.joint_norm(self.rows.readings)[0].copy()

    def activation_to_target(self, action: np.ndarray) -> np.ndarray:
        """Servo targets (rad) of motor outputs (clipped to [-1, 1])."""
        return self.rows.actuation.targets(np.asarray(action, dtype=np.float64)[None])[0]

    def close(self) -> None:
        self.rows.close()
        super().close()
