"""Domain randomization per row: the spec (``randomize=``), the draw, and applying a draw to a row.

Every env takes ``randomize=``: a mapping from a quantity to a range ``(low, high)``, or the name
of a preset (:data:`PRESETS`; ``"default"``). At every reset, each row draws one value per
quantity, uniformly in its range, from the row's own generator (``rows.rngs[row]``, the env's
``np_random``) in the order of :data:`QUANTITIES`, before the start-state noise; so a row's draw
depends on its seed only, never on its batch neighbours or the thread count. A degenerate range
(``low == high``) draws nothing: its value is ``low`` and the generator is left as it is.

================  ========  ==============================================================
quantity          range     what the value sets (in the row's model, from nominal values)
================  ========  ==============================================================
``friction``      absolute  sliding friction (``geom_friction[:, 0]``) of feet and floor
``trunk_mass``    scale     ``body_mass`` and ``body_inertia`` of the trunk segments
``leg_mass``      scale     ``body_mass`` and ``body_inertia`` of every leg segment
``servo_gain``    scale     the driven servos' kp: ``actuator_gainprm[:, 0]`` and
                            ``actuator_biasprm[:, 1]`` (= -kp) together
``servo_force``   scale     the driven servos' force limit ``actuator_forcerange``
``latency``       absolute  servo latency in control steps (integers ``low`` .. ``high``)
``sensor_noise``  absolute  std of the Gaussian noise on IR and UD (:mod:`.sensing`)
================  ========  ==============================================================

A scale multiplies the nominal value (the compiled model's); an absolute value replaces it. The
values drawn are in the reset info as ``dr_<quantity>`` (``info["dr_friction"]``, ...: a
number in the single env, one per row in ``Rows`` and the vector env). After a mass change
the model's constants follow (``mj_setConst``; ``Batch.set_const`` on the batch backend), and
so does the robot's weight per row (the ``foot_contacts`` normalisation, the contact cost, the
reset info's ``mass``).

Where the values go: on the batch backend into the per-simulation model fields of
``mujoco.batch.Batch.expand`` (no recompile); on the live-data backend into the row's own
``MjModel``: the single env's (``env.unwrapped.model``; a quantity not randomized is never
written), else a copy per row of the shared model. An env without ``randomize`` (or with
``randomize={}``) never writes to its model.
"""

from __future__ import annotations

import copy
import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from amos_gym.envs.physics import Physics
from amos_gym.envs.scene import SceneIndex
from amos_gym.robots import RobotSpec

#: The quantities, in the order of the draw.
QUANTITIES = (
    "friction",
    "trunk_mass",
    "leg_mass",
    "servo_gain",
    "servo_force",
    "latency",
    "sensor_noise",
)
#: Quantities whose range is a factor on the nominal value.
SCALES = frozenset({"trunk_mass", "leg_mass", "servo_gain", "servo_force"})
_MASSES = ("trunk_mass", "leg_mass")

#: Named specs: ``"default"`` is the documented default (``docs/randomization.md``).
PRESETS: dict[str, dict[str, tuple[float, float]]] = {
    "default": {
        "friction": (0.5, 1.25),
        "trunk_mass": (0.8, 1.2),
        "leg_mass": (0.8, 1.2),
        "servo_gain": (0.8, 1.2),
        "servo_force": (0.8, 1.2),
        "latency": (0, 1),
        "sensor_noise": (0.0, 0.05),
    },
}

Draw = dict[str, float]


def _unknown(key: str) -> ValueError:
    close = difflib.get_close_matches(key, QUANTITIES, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    return ValueError(f"randomize has no quantity {key!r}{hint}; valid: {', '.join(QUANTITIES)}")


def _range(key: str, value: Any) -> tuple[float, float]:
    try:
        low, high = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(
            f"randomize[{key!r}] must be a range (low, high) of two numbers, got {value!r}"
        ) from None
    if not (math.isfinite(low) and math.isfinite(high)):
        raise ValueError(f"randomize[{key!r}]: the range must be finite, got {value!r}")
    if low < 0:
        raise ValueError(f"randomize[{key!r}]: the range must be >= 0, got {value!r}")
    if low > high:
        raise ValueError(f"randomize[{key!r}]: low > high in {value!r}")
    if key in SCALES and low == 0:
        raise ValueError(f"randomize[{key!r}]: a scale must be > 0, got {value!r}")
    if key == "friction" and low == 0:
        raise ValueError(f"randomize['friction']: the coefficient must be > 0, got {value!r}")
    if key == "latency" and (low != int(low) or high != int(high)):
        raise ValueError(f"randomize['latency']: whole control steps, got {value!r}")
    return low, high


@dataclass(frozen=True)
class Randomization:
    """A checked ``randomize=`` spec: ``ranges`` holds ``(quantity, low, high)`` in the order of
    :data:`QUANTITIES`."""

    ranges: tuple[tuple[str, float, float], ...] = ()

    @classmethod
    def parse(cls, value: Randomization | str | Mapping[str, Any] | None) -> Randomization:
        """The spec of a ``randomize=`` value: None, a mapping quantity -> (low, high), a preset
        name, or a spec; ``ValueError`` naming an unknown quantity or preset, or a bad range."""
        if value is None:
            return cls()
        if isinstance(value, Randomization):
            return value
        if isinstance(value, str):
            if value not in PRESETS:
                raise ValueError(
                    f"randomize: unknown preset {value!r}; presets: {', '.join(PRESETS)}"
                )
            value = PRESETS[value]
        if not isinstance(value, Mapping):
            raise ValueError(
                "randomize must be None, a preset name or a mapping quantity -> (low, high), "
                f"got {value!r}"
            )
        for key in value:
            if key not in QUANTITIES:
                raise _unknown(str(key))
        return cls(tuple((k, *_range(k, value[k])) for k in QUANTITIES if k in value))

    def __bool__(self) -> bool:
        return bool(self.ranges)

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(k for k, _, _ in self.ranges)

    def get(self, key: str) -> tuple[float, float] | None:
        for k, low, high in self.ranges:
            if k == key:
                return low, high
        return None

    def as_dict(self) -> dict[str, tuple[float, float]]:
        """The spec as a ``randomize=`` mapping."""
        return {k: (low, high) for k, low, high in self.ranges}

    def max_latency(self) -> int:
        r = self.get("latency")
        return 0 if r is None else int(r[1])

    def draw(self, rng: np.random.Generator) -> Draw:
        """One episode's values, drawn from ``rng`` in the order of the spec (a degenerate range
        draws nothing)."""
        out: Draw = {}
        for key, low, high in self.ranges:
            if low == high:
                out[key] = int(low) if key == "latency" else low
            elif key == "latency":
                out[key] = int(rng.integers(int(low), int(high) + 1))
            else:
                out[key] = float(rng.uniform(low, high))
        return out


def model_bodies(model: mujoco.MjModel, robot: RobotSpec, root: int) -> tuple[list, list]:
    """(trunk segment body ids, leg segment body ids) of a compiled robot: the trunk segments as
    :func:`~amos_gym.envs.scene.trunk_segments` finds them in a spec (the root and the bodies
    jointed to it other than by a leg or tail joint), the leg segments every body at or below a
    leg joint."""
    legs = set(robot.joint_names)

    def names(b: int) -> list[str]:
        adr, num = int(model.body_jntadr[b]), int(model.body_jntnum[b])
        return [model.joint(j).name for j in range(adr, adr + num)]

    trunk, leg = [], []
    for b in range(model.nbody):
        if int(model.body_rootid[b]) != root:
            continue
        chain, up = [], b
        while up != root:
            chain.append(up)
            up = int(model.body_parentid[up])
        joints = [n for c in chain for n in names(c)]
        if any(n in legs for n in joints):
            leg.append(b)
        elif all(names(c) for c in chain) and not any(n.startswith("tail") for n in joints):
            trunk.append(b)
    return sorted(trunk), sorted(leg)


class RowRandomizer:
    """Applies draws to the rows of one :class:`~amos_gym.envs.core.Rows` (its ``physics``,
    ``delay``, per-row weight and noise)."""

    def __init__(self, spec: Randomization, rows: Any, own_model: bool) -> None:
        self.spec = spec
        self.rows = rows
        m, index = rows.model, rows.index
        self.index: SceneIndex = index
        physics: Physics = rows.physics
        self.physics = physics
        robot = index.robot
        self.feet = np.array([m.geom(f"{leg.name}_foot").id for leg in robot.legs], dtype=np.intp)
        kinds = (int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtGeom.mjGEOM_HFIELD))
        floor = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_type[g] in kinds]
        self.friction_geoms = np.r_[self.feet, floor].astype(np.intp)
        trunk, leg = model_bodies(m, robot, index.root_body)
        self.bodies = {"trunk_mass": np.array(trunk, np.intp), "leg_mass": np.array(leg, np.intp)}
        self.servos = np.asarray(index.act_ids, dtype=np.intp)
        keys = set(spec.keys)
        # the fields written, and their nominal values
        fields: list[str] = []
        if "friction" in keys:
            fields.append("geom_friction")
        if keys & set(_MASSES):
            fields += ["body_mass", "body_inertia"]
        if "servo_gain" in keys:
            fields += ["actuator_gainprm", "actuator_biasprm"]
        if "servo_force" in keys:
            fields.append("actuator_forcerange")
        self.nominal = {name: getattr(m, name).copy() for name in fields}
        self.masses = bool(keys & set(_MASSES))
        if physics.batch is not None:
            self._field = {name: physics.batch.expand(name) for name in fields}
            self.models = None
        else:
            if not own_model and fields:  # a copy of the shared model per row
                physics.models = [copy.copy(m) for _ in range(physics.n)]
            self._field = None
            self.models = physics.models

    def _values(self, row: int, name: str) -> np.ndarray:
        if self._field is not None:
            return self._field[name][row]
        return getattr(self.models[row], name)

    def reset(self, idx: np.ndarray, rngs: list[np.random.Generator]) -> dict[str, np.ndarray]:
        """Draw and apply the values of rows ``idx`` (before their ``mj_resetData``); the reset
        info's ``randomization`` entry, one value per row."""
        draws = [self.spec.draw(rng) for rng in rngs]
        for row, draw in zip(idx.tolist(), draws, strict=True):
            self._apply(row, draw)
        if self.masses:
            self._set_const(idx)
        return {key: np.array([d[key] for d in draws]) for key in self.spec.keys}

    def _apply(self, row: int, draw: Draw) -> None:
        rows, nominal = self.rows, self.nominal
        if "friction" in draw:
            f = self._values(row, "geom_friction")
            f[self.friction_geoms, 0] = draw["friction"]
        if self.masses:
            mass, inertia = self._values(row, "body_mass"), self._values(row, "body_inertia")
            for key in _MASSES:
                if key in draw:
                    ids, k = self.bodies[key], draw[key]
                    mass[ids] = nominal["body_mass"][ids] * k
                    inertia[ids] = nominal["body_inertia"][ids] * k
        if "servo_gain" in draw:
            s, k = self.servos, draw["servo_gain"]
            self._values(row, "actuator_gainprm")[s, 0] = nominal["actuator_gainprm"][s, 0] * k
            self._values(row, "actuator_biasprm")[s, 1] = nominal["actuator_biasprm"][s, 1] * k
        if "servo_force" in draw:
            s, k = self.servos, draw["servo_force"]
            self._values(row, "actuator_forcerange")[s] = nominal["actuator_forcerange"][s] * k
        if "latency" in draw:
            rows.delay.set_latency(row, int(draw["latency"]))
        if "sensor_noise" in draw:
            rows.sigma[row] = draw["sensor_noise"]

    def _set_const(self, idx: np.ndarray) -> None:
        """``mj_setConst`` on the rows, then their mass and weight."""
        rows, root = self.rows, self.index.root_body
        if self._field is not None:
            self.physics.batch.set_const(np.sort(idx))
            # a derived field stays shared (None here) while every row's value is the model's
            subtree = self.physics.batch.expanded("body_subtreemass")
            nominal = float(self.rows.model.body_subtreemass[root])
            masses = [nominal if subtree is None else float(subtree[row, root]) for row in idx]
        else:
            masses = []
            for row in idx.tolist():
                m = self.models[row]
                mujoco.mj_setConst(m, self.physics.datas[row])
                masses.append(float(m.body_subtreemass[root]))
        for row, mass in zip(idx.tolist(), masses, strict=True):
            rows.set_mass(row, mass)


#: What each quantity sets, for the table of ``docs/randomization.md`` (:func:`table`).
MEANING = {
    "friction": "sliding friction (`geom_friction[:, 0]`) of every foot geom and of the floor",
    "trunk_mass": "`body_mass` and `body_inertia` of the trunk segments",
    "leg_mass": "`body_mass` and `body_inertia` of every leg segment (coxa, femur, tibia, foot)",
    "servo_gain": "position gain kp of the driven servos: `actuator_gainprm[:, 0]` and "
    "`actuator_biasprm[:, 1]` (= -kp) together",
    "servo_force": "force limit of the driven servos, `actuator_forcerange`",
    "latency": "servo latency in control steps",
    "sensor_noise": "std of the Gaussian noise on the IR readings and UD",
}


def _nominal(robot: str) -> dict[str, str]:
    """Each quantity's nominal value, read from the robot's compiled walking env."""
    import gymnasium as gym

    import amos_gym  # noqa: F401  (registers the ids)

    env = gym.make("AmosWD06-v1" if robot == "wd06" else "AmosWD08-v1")
    u = env.unwrapped
    m, ix = u.model, u.rows.index
    trunk, leg = model_bodies(m, ix.robot, ix.root_body)
    servo = int(ix.act_ids[0])
    foot = m.geom(f"{ix.robot.legs[0].name}_foot").id
    out = {
        "friction": f"{m.geom_friction[foot, 0]:g}",
        "trunk_mass": f"{m.body_mass[trunk].sum():.2f} kg",
        "leg_mass": f"{m.body_mass[leg].sum():.2f} kg",
        "servo_gain": f"{m.actuator_gainprm[servo, 0]:g} N m/rad",
        "servo_force": f"+-{m.actuator_forcerange[servo, 1]:g} N m",
        "latency": f"{u.scenario.servo_latency} ({u.dt:g} s a step)",
        "sensor_noise": f"{u.scenario.sensor_noise:g}",
    }
    env.close()
    return out


def table() -> str:
    """The quantity table of ``docs/randomization.md``: kind, meaning, nominal values of both
    robots (from their models) and the ``"default"`` preset's range."""
    wd06, wd08 = _nominal("wd06"), _nominal("wd08")
    lines = [
        "| quantity | range | what it sets | nominal (WD06 / WD08) | default range |",
        "|---|---|---|---|---|",
    ]
    for key in QUANTITIES:
        low, high = PRESETS["default"][key]
        kind = "scale" if key in SCALES else "absolute"
        nominal = wd06[key] if wd06[key] == wd08[key] else f"{wd06[key]} / {wd08[key]}"
        lines.append(f"| `{key}` | {kind} | {MEANING[key]} | {nominal} | {low:g} .. {high:g} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
