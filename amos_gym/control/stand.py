"""A policy that holds the start posture: every row's action maps onto the ``home`` keyframe.

The envs map an action row onto servo targets (:mod:`amos_gym.envs.actuation`: the legs through
``RobotSpec.activation_to_target``, CTr widened by ``ctr_reach``; BJ and the tail through their
control ranges). :class:`StandPolicy` inverts that map at the servo targets of the model's
``home`` keyframe (the targets the servos hold at reset), so stepping it keeps the robot in its
start posture: the reference "standing still" behaviour of the walking reward's tests
(``tests/envs/test_walk_reward_v1.py``). Activations are clipped to [-1, 1], as the env clips
them; a home target on the edge of the walking range (the CTr and FTi of AMOS-WD06/WD08 sit at
-1) is reached exactly.

It implements Stable-Baselines3's ``predict(obs, state=None, episode_start=None,
deterministic=True) -> (actions, None)`` (obs (obs_dim,) -> action (n,), obs (N, obs_dim) ->
(N, n)) and ``reset()``, so it runs in a plain Gymnasium loop, with vector envs and with
``amos_gym.rollout.evaluate_policy(task, StandPolicy.for_rows, seeds)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from amos_gym.envs.actuation import Actuation
from amos_gym.envs.core import Rows


def home_action(actuation: Actuation, home_targets: np.ndarray) -> np.ndarray:
    """The action row (n,) that ``actuation`` maps onto ``home_targets`` (n,) rad (its driven
    actuators' home ctrl, in action order), clipped to [-1, 1]."""
    t = np.asarray(home_targets, dtype=float)
    robot = actuation.robot
    nj = robot.n_joints
    if actuation.leg_map is None:
        legs = robot.target_to_activation(t[:nj])
    else:
        mid, half = actuation.leg_map
        legs = (t[:nj] - mid) / half
    a = legs
    if actuation.extra:
        a = np.concatenate([legs, (t[nj:] - actuation.extra_mid) / actuation.extra_half])
    return np.clip(a, -1.0, 1.0)


class StandPolicy:
    """Holds the start posture (see the module docstring).

    ``StandPolicy(env)`` takes a Gymnasium env (wrapped or not; its ``unwrapped.rows``), a vector
    env of amos-gym (its ``unwrapped.rows``) or a :class:`~amos_gym.envs.core.Rows`;
    ``StandPolicy(robot="wd06", n_actions=18)`` builds it from the robot's default map (legs
    only or with the extra actuators held at the middle of their range: use an env for those).
    """

    def __init__(
        self, env: Any = None, *, robot: str | None = None, n_actions: int | None = None
    ) -> None:
        if env is not None:
            rows = _rows_of(env)
            index = rows.index
            self.action = home_action(rows.actuation, index.home_ctrl[index.act_ids])
        elif robot is not None:
            from amos_gym.robots import get_robot

            spec = get_robot(robot)
            self.action = _default_home(spec, n_actions)
        else:
            raise ValueError("StandPolicy needs an env (or Rows), or robot= (and n_actions=)")
        self.action.setflags(write=False)

    @classmethod
    def for_rows(cls, rows: Rows) -> StandPolicy:
        """The policy of ``rows`` (the ``make`` of ``rollout.evaluate_policy``)."""
        return cls(rows)

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, None]:
        obs = np.asarray(observation)
        if obs.ndim == 1:
            return self.action.astype(np.float32), None
        return np.tile(self.action.astype(np.float32), (obs.shape[0], 1)), None

    def reset(self) -> None:
        """Nothing to reset: the action is constant."""


def _rows_of(env: Any) -> Rows:
    if isinstance(env, Rows):
        return env
    inner = getattr(env, "unwrapped", env)
    rows = getattr(inner, "rows", None)
    if not isinstance(rows, Rows):
        raise TypeError(f"StandPolicy: {type(env).__name__} is not an amos-gym env nor a Rows")
    return rows


def _default_home(spec: Any, n_actions: int | None) -> np.ndarray:
    """The leg home action of a robot from its compiled scene (extra actuators: 0, the middle
    of their range)."""
    from amos_gym.envs.core import Scenario, shared_model
    from amos_gym.envs.scene import SceneIndex

    scenario = Scenario(robot=spec.name)
    model = shared_model(scenario)
    index = SceneIndex.build(model, spec)
    nj = spec.n_joints
    legs = np.clip(spec.target_to_activation(index.home_ctrl[index.act_ids][:nj]), -1.0, 1.0)
    n = nj if n_actions is None else int(n_actions)
    if n < nj:
        raise ValueError(f"n_actions={n} is fewer than the robot's {nj} leg motors")
    return np.concatenate([legs, np.zeros(n - nj)])
