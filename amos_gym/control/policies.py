"""The paper's controllers as policies for the amos-gym environments.

Both policies wrap a network-level controller of :mod:`amos_gym.neural` and implement
Stable-Baselines3's ``predict(obs, state=None, episode_start=None, deterministic=True)``, so
they run in a plain Gymnasium loop (obs of shape (obs_dim,)), with vectorised envs (obs of
shape (n_envs, obs_dim): one network row per env, rows reset where ``episode_start`` is set)
and with ``stable_baselines3.common.evaluation.evaluate_policy``.

The action is the motor-neuron output vector itself (the envs map it onto joint targets).

``reflexes=`` (False by default; True or a preset of
:data:`amos_gym.neural.network.REFLEX_PRESETS`) turns on the leg reflexes and/or the backbone
control: the policy then reads the ``foot_contacts`` group (and, with the backbone, the front
IR of the ``ir`` group) of the observation, located by ``observation_structure``. With the
backbone (``"backbone"``, ``"all"``; AMOS-WD06 only) the action has one more entry, ``BJ``,
after the leg motors: make the env with ``drive_backbone=True``.

``ctr_reach=`` (below, above) degrees is the env's CTr reach (its option ``ctr_reach``): the
controller's motor stage maps the paper gait onto it unchanged and adds the leg reflexes' range
shifts (:mod:`amos_gym.neural.motor_stage`). None (default): the leg reflexes'
``REFLEX_REACH`` (35, 10) with them, else (0, 0). It must be the env's: make the env with
``ctr_reach=REFLEX_REACH`` for a policy with leg reflexes (``rollout.Task`` and
``SensorDrivenPolicy.from_env`` do; a policy cannot see the env's map, and
``rollout.run_episode`` raises for a mismatch).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from amos_gym.contract import SENSOR_NAMES
from amos_gym.neural import LocomotionController, Network, ParameterSet, SensorDrivenController
from amos_gym.neural.best import best_params, is_best_file, load_best
from amos_gym.neural.network import ReflexesArg, reflex_parts
from amos_gym.robots import RobotSpec, get_robot

ParamsArg = ParameterSet | str | Path | Mapping[str, float] | None
#: What a policy runs: one network for every row, or one per row (a population).
NetworkArg = Network | Sequence[Network] | None


def load_params(params: ParamsArg) -> ParameterSet:
    """A ParameterSet from None (the defaults), a ParameterSet, a dict, or a JSON path: a
    params-v1 file or an evolution run's ``best.json`` (its values; a ``best.json`` with an
    evolved network is refused: its values alone would run the paper's network, see
    ``from_best``)."""
    if params is None:
        return ParameterSet()
    if isinstance(params, ParameterSet):
        return params
    if isinstance(params, Mapping):
        return ParameterSet(params)
    if is_best_file(params):
        return best_params(params)
    return ParameterSet.from_json(Path(params))


def default_observation_structure(robot: RobotSpec) -> dict[str, slice]:
    """The leading observation groups of every amos-gym env with default flags."""
    sizes = {
        "joint_angles": robot.n_joints,
        "foot_contacts": robot.n_legs,
        "ir": len(robot.ir_names),
        "ud": 1,
    }
    out, start = {}, 0
    for k, n in sizes.items():
        out[k] = slice(start, start + n)
        start += n
    return out


class _Policy:
    """Common part of the policies.

    ``params``: one parameter set for every env (None: the paper's, a ParameterSet, a JSON
    path or a dict), or an array (n_envs, P) of full parameter rows, one per env (a population;
    the policy then serves exactly n_envs envs). ``network``: an edited network (structure
    evolution) for every env, or one per env of one topology. A ``best.json`` given as
    ``params`` is the whole evolved controller: its values and, when the structure evolved, its
    network (as :meth:`from_best`).
    """

    controller: LocomotionController | SensorDrivenController

    def __init__(
        self,
        robot: str,
        params: ParamsArg | np.ndarray,
        network: NetworkArg,
        reflexes: ReflexesArg = False,
        structure: Mapping[str, slice] | None = None,
        ctr_reach: tuple[float, float] | None = None,
    ) -> None:
        self.robot = get_robot(robot)
        self.reflexes = reflexes
        self.ctr_reach = ctr_reach
        self._reflex_obs(reflex_parts(reflexes), structure)
        source = None  # the best.json whose network this policy runs
        if isinstance(params, np.ndarray):
            if params.ndim != 2:
                raise ValueError(f"parameter rows must have shape (n_envs, P), got {params.shape}")
            self.params, self._rows = ParameterSet(), np.asarray(params, dtype=float)
        elif isinstance(params, str | Path) and is_best_file(params):
            best = load_best(params)
            if best.network is not None:
                if network is not None:
                    raise ValueError(f"{params} holds a network; give it or network=, not both")
                if best.robot != self.robot.name:
                    raise ValueError(f"{params} holds a network of {best.robot}, not {robot}")
                network, source = best.network, params
            self.params, self._rows = best.params, None
        else:
            self.params, self._rows = load_params(params), None
        nets = None if network is None or isinstance(network, Network) else list(network)
        self._fixed = self._rows.shape[0] if self._rows is not None else None
        if nets is not None:
            if self._fixed is not None and len(nets) != self._fixed:
                raise ValueError(f"got {len(nets)} networks for {self._fixed} parameter rows")
            self._fixed = len(nets)
        self.network = nets if nets is not None else network
        try:
            self.controller = self._make(self._fixed or 1)
        except ValueError as e:
            if source is None:
                raise
            raise ValueError(
                f"{source}: its evolved network does not fit {type(self).__name__} ({e}); "
                "load it with the policy of its controller (meta.task.controller), e.g. "
                "SensorDrivenPolicy.from_best(path)"
            ) from None

    def _reflex_obs(self, parts: tuple[str, ...], structure: Mapping[str, slice] | None) -> None:
        """The observation columns of the foot contacts and the front IR the reflexes read."""
        self._contacts = self._front_ir = None
        if not parts:
            return
        spec = self.robot
        structure = dict(structure or default_observation_structure(spec))
        need = ("foot_contacts", "ir") if "backbone" in parts else ("foot_contacts",)
        for k in need:
            if k not in structure:
                raise ValueError(
                    f"reflexes={self.reflexes!r} read the observation group {k!r}, which this "
                    f"observation lacks (groups: {sorted(structure)})"
                )
        fc = structure["foot_contacts"]
        if fc.stop - fc.start != spec.n_legs:
            raise ValueError(f"the 'foot_contacts' group must have {spec.n_legs} entries")
        self._contacts = np.arange(fc.start, fc.stop)
        if "backbone" in parts:
            ir = structure["ir"]
            self._front_ir = np.array([ir.start + spec.ir_names.index(n) for n in ("FR", "FL")])

    def reflex_inputs(self, obs2: np.ndarray) -> dict[str, np.ndarray]:
        """The controller's reflex inputs from observation rows (empty with reflexes off)."""
        out = {}
        if self._contacts is not None:
            out["contacts"] = np.clip(obs2[:, self._contacts], 0.0, 1.0)
        if self._front_ir is not None:
            out["front_ir"] = np.clip(obs2[:, self._front_ir], 0.0, 1.0)
        return out

    @classmethod
    def from_best(cls, path: str | Path, **kwargs):
        """The policy of an evolution run's ``best.json``: its parameters and, when the
        structure evolved, its network (other arguments as for the constructor)."""
        best = load_best(path)
        return cls(best.robot, params=best.params, network=best.network, **kwargs)

    def _controller_args(self, batch: int) -> dict:
        """Keyword arguments of the controller for ``batch`` rows."""
        if self._fixed is not None and batch != self._fixed:
            raise ValueError(
                f"this policy holds one controller per env for {self._fixed} envs; got {batch}"
            )
        params = self._rows if self._rows is not None else self.params
        args = {"params": params, "batch": batch, "network": self.network}
        if self.reflexes:
            args["reflexes"] = self.reflexes
        if self.ctr_reach is not None:
            args["ctr_reach"] = self.ctr_reach
        return args

    def _make(self, batch: int) -> LocomotionController | SensorDrivenController:
        raise NotImplementedError

    @property
    def motor_names(self) -> tuple[str, ...]:
        return self.controller.motor_names

    def reset(self, seed: int | None = None) -> None:
        """Back to the controller's rest state; with a seed, the CPG starts at a seeded random
        point (see ``LocomotionController.reset``)."""
        self.controller.reset(seed)

    def reset_phases(self, seeds: Sequence[int | None]) -> None:
        """One row per seed, each back to rest with its CPG at the seeded point of
        ``reset(seed)`` (None: the rest state), as a batch-1 policy reset with that seed."""
        seeds = list(seeds)
        if self.controller.batch != len(seeds):
            self.controller = self._make(len(seeds))
        self.controller.reset_rows(np.arange(len(seeds)), seeds)

    def _batch(self, obs: np.ndarray, episode_start: np.ndarray | None) -> tuple[np.ndarray, bool]:
        obs = np.asarray(obs, dtype=float)
        single = obs.ndim == 1
        obs2 = obs[None] if single else obs
        if obs2.ndim != 2:
            raise ValueError(
                f"observation must have shape (obs_dim,) or (n_envs, obs_dim), got {obs.shape}"
            )
        n = obs2.shape[0]
        if n != self.controller.batch:
            self.controller = self._make(n)
        elif episode_start is not None:
            rows = np.asarray(episode_start, dtype=bool).reshape(-1)
            if rows.any():
                self.controller.reset_rows(rows)
        return obs2, single

    def _act(self, obs2: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def predict(
        self,
        observation: np.ndarray,
        state: object = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, None]:
        """SB3's policy interface: (actions, None). The controllers are deterministic."""
        obs2, single = self._batch(observation, episode_start)
        act = np.asarray(self._act(obs2), dtype=np.float64)
        return (act[0].copy() if single else act.copy()), None


class LocomotionPolicy(_Policy):
    """Fixed inputs I1..I5 or a Table 1 pattern, at a fixed CPG modulation (o_NP2).

    With ``reflexes`` it reads the foot contacts (and the front IR) from the observation, at
    ``observation_structure`` (default: the leading groups of an env with default flags)."""

    def __init__(
        self,
        robot: str = "wd06",
        pattern: str | None = "forward",
        inputs: Sequence[float] | np.ndarray | None = None,
        params: ParamsArg | np.ndarray = None,
        modulation: float = 0.0,
        network: NetworkArg = None,
        reflexes: ReflexesArg = False,
        observation_structure: Mapping[str, slice] | None = None,
        ctr_reach: tuple[float, float] | None = None,
    ) -> None:
        if (pattern is None) == (inputs is None):
            raise ValueError("give exactly one of pattern= or inputs=")
        self.pattern = pattern
        self.inputs = None if inputs is None else np.asarray(inputs, dtype=float)
        self.modulation = float(modulation)
        super().__init__(robot, params, network, reflexes, observation_structure, ctr_reach)

    def _make(self, batch: int) -> LocomotionController:
        c = LocomotionController(self.robot.n_legs, pattern=None, **self._controller_args(batch))
        if self.pattern is not None:
            c.set_pattern(self.pattern)
        else:
            c.set_inputs(self.inputs)
        c.set_modulation(self.modulation)
        return c

    def set_pattern(self, pattern: str) -> None:
        self.pattern, self.inputs = pattern, None
        self.controller.set_pattern(pattern)

    def set_inputs(self, inputs: Sequence[float] | np.ndarray) -> None:
        self.pattern, self.inputs = None, np.asarray(inputs, dtype=float)
        self.controller.set_inputs(self.inputs)

    def _act(self, obs2: np.ndarray) -> np.ndarray:
        if self.reflexes:
            return self.controller.step(**self.reflex_inputs(obs2))
        return self.controller.step()


class SensorDrivenPolicy(_Policy):
    """NP1..NP4 read the env's IR and UD observations and drive the locomotion network
    (Fig. 28). ``observation_structure`` locates the ``ir`` and ``ud`` groups (and, with
    ``reflexes``, ``foot_contacts``); by default the leading groups of an env built with default
    flags (see :meth:`from_env`)."""

    def __init__(
        self,
        robot: str = "wd06",
        params: ParamsArg | np.ndarray = None,
        observation_structure: Mapping[str, slice] | None = None,
        network: NetworkArg = None,
        reflexes: ReflexesArg = False,
        ctr_reach: tuple[float, float] | None = None,
    ) -> None:
        spec = get_robot(robot)
        structure = dict(observation_structure or default_observation_structure(spec))
        for k in ("ir", "ud"):
            if k not in structure:
                raise ValueError(f"the observation has no {k!r} group; the policy needs it")
        ir = structure["ir"]
        idx = {f"IR_{n}": ir.start + i for i, n in enumerate(spec.ir_names)}
        idx["UD"] = structure["ud"].start
        self._sensor_idx = np.array([idx[n] for n in SENSOR_NAMES])
        self.observation_structure = structure
        super().__init__(robot, params, network, reflexes, structure, ctr_reach)

    @classmethod
    def from_env(
        cls,
        env,
        params: ParamsArg | np.ndarray = None,
        network: NetworkArg = None,
        reflexes: ReflexesArg = False,
    ) -> SensorDrivenPolicy:
        """The policy for ``env`` (a single env or a vector env): its robot, observation
        layout and CTr reach."""
        u = env.unwrapped
        robot = u.robot.name if hasattr(u, "robot") else u.rows.robot.name
        return cls(
            robot,
            params=params,
            observation_structure=u.observation_structure,
            network=network,
            reflexes=reflexes,
            ctr_reach=u.rows.scenario.ctr_reach,
        )

    def _make(self, batch: int) -> SensorDrivenController:
        return SensorDrivenController(self.robot.n_legs, **self._controller_args(batch))

    def sensors(self, obs2: np.ndarray) -> np.ndarray:
        """The sensor vector (batch, 8) in the order of ``SENSOR_NAMES``."""
        return np.clip(obs2[:, self._sensor_idx], 0.0, 1.0)

    def _act(self, obs2: np.ndarray) -> np.ndarray:
        if self.reflexes:
            return self.controller.step(self.sensors(obs2), **self.reflex_inputs(obs2))
        return self.controller.step(self.sensors(obs2))
