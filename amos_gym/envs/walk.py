"""Walking on flat ground: ``AmosWD06-v1`` and ``AmosWD08-v1`` (``-v0``: the old reward)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from amos_gym.envs.base import AmosEnv
from amos_gym.envs.core import Info, Rows, Scenario, TaskState, columns, first_row

#: Nominal forward speed (m/s): the paper's normal walking speed of AMOS-WD06 is 6.5 cm/s.
NOMINAL_SPEED = 0.06
#: Nominal lateral speed (m/s) of LaR / LaL.
LATERAL_SPEED = 0.06
#: Speed along each axis (m/s) of the diagonal patterns FDiR, BDiR, FDiL, BDiL.
DIAGONAL_SPEED = 0.05
#: Nominal spot-turning rate (rad/s): 20 deg/s.
NOMINAL_YAW_RATE = math.radians(20.0)

#: Table 1 walking patterns -> target (vx, vy, yaw_rate) in the trunk's heading frame
#: (x forward, y left, yaw counter-clockwise). ``reflex`` and ``marching`` stand still.
COMMANDS: dict[str, tuple[float, float, float]] = {
    "forward": (NOMINAL_SPEED, 0.0, 0.0),
    "backward": (-NOMINAL_SPEED, 0.0, 0.0),
    "turn_right": (0.0, 0.0, -NOMINAL_YAW_RATE),
    "turn_left": (0.0, 0.0, NOMINAL_YAW_RATE),
    "marching": (0.0, 0.0, 0.0),
    "fdir": (DIAGONAL_SPEED, -DIAGONAL_SPEED, 0.0),
    "bdir": (-DIAGONAL_SPEED, -DIAGONAL_SPEED, 0.0),
    "lar": (0.0, -LATERAL_SPEED, 0.0),
    "fdil": (DIAGONAL_SPEED, DIAGONAL_SPEED, 0.0),
    "bdil": (-DIAGONAL_SPEED, DIAGONAL_SPEED, 0.0),
    "lal": (0.0, LATERAL_SPEED, 0.0),
    "reflex": (0.0, 0.0, 0.0),
}
#: Bound of each command component (m/s, rad/s), also the observation bound.
COMMAND_BOUND = 5.0
#: Patterns drawn by ``command="random"`` (every locomotion pattern; not ``reflex``).
RANDOM_COMMANDS: tuple[str, ...] = tuple(k for k in COMMANDS if k != "reflex")
_NAME_WIDTH = max(len(k) for k in (*COMMANDS, "custom"))
#: Reward versions (``reward_version``): 0 the ``-v0`` ids' reward, 1 the current one.
REWARD_VERSIONS = (0, 1)
#: s: a touchdown counts as a step after at least this long off the ground (v1's stepping
#: measure). The paper's marching gait swings a foot 0.56-0.64 s (14-16 control steps; WD06's
#: middle legs partly 0.24 s); contact chatter lasts 0.04-0.08 s (``docs/changelog.md``).
MIN_SWING = 0.2
#: s: a leg counts as stepping while its last two steps lie within this window. The paper's
#: marching gait steps every 1.28 s (32 control steps, 34 at most): two of its steps fit in 3 s,
#: the zero action's one settling step after reset never gets a second one.
STEPPING_WINDOW = 3.0
#: The reset options of the walking task.
RESET_OPTIONS = ("heading", "position")


def command_target(command: str | tuple[float, float, float]) -> tuple[float, float, float]:
    """Target (vx, vy, yaw_rate) of a Table 1 pattern name or of an explicit triple."""
    if isinstance(command, str):
        key = command.lower()
        if key not in COMMANDS:
            raise ValueError(
                f"unknown command {command!r}; valid: {', '.join(COMMANDS)}, 'random' "
                "or a (vx, vy, yaw_rate) tuple"
            )
        return COMMANDS[key]
    t = tuple(float(v) for v in command)
    if len(t) != 3 or not all(abs(v) <= COMMAND_BOUND for v in t):
        raise ValueError(
            f"command tuple must be 3 numbers (vx, vy, yaw_rate) within +-{COMMAND_BOUND}, "
            f"got {command}"
        )
    return t  # type: ignore[return-value]


@dataclass(eq=False)
class WalkState(TaskState):
    """Per-row state of the walking task."""

    window: int  # control steps averaged for tracking
    velocities: np.ndarray  # (R, window, 3) the last per-step (vx, vy, yaw rate)
    filled: np.ndarray  # (R,) steps since reset (how many of them are filled)
    command: np.ndarray  # (R, 3) the row's target (vx, vy, yaw_rate)
    names: np.ndarray  # (R,) str: the row's pattern name ("custom" for an explicit triple)
    # reward v1's stepping measure (unused by v0)
    swing: int  # control steps off the ground before a touchdown counts as a step
    stepping_window: int  # control steps a step keeps its leg "stepping"
    air: np.ndarray  # (R, legs) int: control steps each foot has been off the ground
    last_step: np.ndarray  # (R, legs) int: the control step (1, 2, ...) of each leg's last step
    prev_step: np.ndarray  # (R, legs) int: and of the step before it
    # reward v1's per-command constants, set with the command (init, reset)
    base: np.ndarray  # (R,) the tracking kernels' product when standing still (B)
    moving: np.ndarray  # (R,) bool: B < 1, the command asks for motion
    denom: np.ndarray  # (R,) 1 - B where moving, else 1


class WalkScenario(Scenario):
    """The walking task of :class:`AmosWalkEnv` (its docstring is the specification)."""

    def __init__(
        self,
        robot: str = "wd06",
        command: str | tuple[float, float, float] = "forward",
        linear_tracking_weight: float = 1.0,
        yaw_tracking_weight: float = 0.5,
        linear_sigma: float = 0.05,
        yaw_sigma: float = 0.35,
        velocity_window: float = 1.0,
        include_command: bool = True,
        reward_version: int = 1,
        min_swing: float = MIN_SWING,
        stepping_window: float = STEPPING_WINDOW,
        **kwargs: Any,
    ) -> None:
        super().__init__(robot=robot, **kwargs)
        if not (math.isfinite(velocity_window) and velocity_window >= 0):
            raise ValueError(f"velocity_window must be >= 0 s, got {velocity_window!r}")
        if isinstance(reward_version, bool) or reward_version not in REWARD_VERSIONS:
            raise ValueError(
                f"reward_version must be one of {REWARD_VERSIONS} (0: the -v0 ids' reward), "
                f"got {reward_version!r}"
            )
        self.reward_version = int(reward_version)
        for name, value in (("min_swing", min_swing), ("stepping_window", stepping_window)):
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ValueError(f"{name} must be a finite number of seconds > 0, got {value!r}")
        self.min_swing = float(min_swing)
        self.stepping_window = float(stepping_window)
        self.velocity_window = float(velocity_window)
        self.random = isinstance(command, str) and command.lower() == "random"
        if self.random:
            self.command, self.command_name = COMMANDS["forward"], "forward"
        else:
            self.command = command_target(command)
            self.command_name = command.lower() if isinstance(command, str) else "custom"
        self.w_lin = float(linear_tracking_weight)
        self.w_yaw = float(yaw_tracking_weight)
        self.inv_sig_lin2 = 1.0 / float(linear_sigma) ** 2
        self.inv_sig_yaw2 = 1.0 / float(yaw_sigma) ** 2
        self.include_command = bool(include_command)
        self._lin = (-self.inv_sig_lin2, self.w_lin)  # the kernels' factors
        self._yaw = (-self.inv_sig_yaw2, self.w_yaw)

    def obs_groups(self) -> dict[str, tuple[int, float, float]]:
        return {"command": (3, -COMMAND_BOUND, COMMAND_BOUND)} if self.include_command else {}

    def _standing(self, command: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(B, B < 1, the gate's denominator) of command rows (n, 3): the kernels' product for
        standing still (v = 0, w = 0)."""
        c = command * command
        base = np.exp((c[:, 0] + c[:, 1]) * self._lin[0]) * np.exp(c[:, 2] * self._yaw[0])
        moving = base < 1.0
        return base, moving, np.where(moving, 1.0 - base, 1.0)

    def init_state(self, rows: Rows) -> WalkState:
        window = max(1, round(self.velocity_window / rows.dt))
        command = np.tile(np.asarray(self.command, dtype=float), (rows.n, 1))
        base, moving, denom = self._standing(command)
        return WalkState(
            window=window,
            velocities=np.zeros((rows.n, window, 3)),
            filled=np.zeros(rows.n, dtype=np.int64),
            command=command,
            names=np.full(rows.n, self.command_name, dtype=f"<U{_NAME_WIDTH}"),
            swing=max(1, round(self.min_swing / rows.dt)),
            stepping_window=max(1, round(self.stepping_window / rows.dt)),
            air=np.zeros((rows.n, self.robot.n_legs), dtype=np.int64),
            last_step=np.full((rows.n, self.robot.n_legs), _NEVER, dtype=np.int64),
            prev_step=np.full((rows.n, self.robot.n_legs), _NEVER, dtype=np.int64),
            base=base,
            moving=moving,
            denom=denom,
        )

    def reset_row(self, state: WalkState, rows: Rows, row: int, qpos, qvel, options) -> None:
        heading, position = _start_pose(options)
        if heading is not None:  # rotate the trunk about world z: q <- q_z(heading) * q
            a = rows.index.qadr + 3
            c, s = math.cos(0.5 * heading), math.sin(0.5 * heading)
            w, x, y, z = qpos[a : a + 4].tolist()
            qpos[a : a + 4] = (c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w)
        if position is not None:
            qpos[rows.index.qadr : rows.index.qadr + 2] = position
        state.velocities[row] = 0.0
        state.filled[row] = 0
        state.air[row] = 0
        state.last_step[row] = _NEVER
        state.prev_step[row] = _NEVER
        if self.random:
            name = RANDOM_COMMANDS[int(rows.rngs[row].integers(len(RANDOM_COMMANDS)))]
            state.names[row] = name
            state.command[row] = COMMANDS[name]
            b, m, d = self._standing(state.command[row : row + 1])
            state.base[row], state.moving[row], state.denom[row] = b[0], m[0], d[0]

    def obs_values(self, state: WalkState, row: int) -> np.ndarray:
        return state.command[row].copy() if self.include_command else np.zeros(0)

    def info(self, state: WalkState, idx: np.ndarray) -> Info:
        return {
            "command": state.command.take(idx, axis=0),
            "command_name": state.names.take(idx),
        }

    def measure(self, state: WalkState, rows: Rows, idx: np.ndarray, info: Info) -> Info:
        filled = state.filled.take(idx)
        state.velocities[idx, filled % state.window] = rows.heading_rates
        state.filled[idx] = filled + 1
        if self.reward_version == 0:
            return {}
        # v1: the tracking kernels of the window's mean velocities, the stepping measure and
        # the motion gate (the AmosWalkEnv docstring)
        sel = slice(None) if len(idx) == rows.n else idx  # every row: views, not copies
        step = filled + 1
        on = info["foot_contacts"] > 0.0
        air = state.air[sel]
        landed = on & (air >= state.swing)
        last = state.last_step[sel]
        prev = np.where(landed, last, state.prev_step[sel])
        state.prev_step[sel] = prev
        state.last_step[sel] = np.where(landed, step[:, None], last)
        state.air[sel] = np.where(on, 0, air + 1)
        # the mean over legs, as ``.mean(axis=1)`` computes it (bit for bit), without its cost
        recent = step[:, None] - prev < state.stepping_window
        stepping = np.add.reduce(recent, axis=1, dtype=np.float64) / recent.shape[1]
        # the kernels and the gate on the rows' columns: floats for one row (core.columns)
        n = np.minimum(step, state.window)
        vx, vy, wz = columns(np.add.reduce(state.velocities[sel], axis=1) / n[:, None])
        cx, cy, cw = columns(state.command[sel])
        ex, ey, ew = vx - cx, vy - cy, wz - cw
        k_lin = np.exp((ex * ex + ey * ey) * self._lin[0])
        k_yaw = np.exp(ew * ew * self._yaw[0])
        gate = (k_lin * k_yaw - first_row(state.base[sel])) / first_row(state.denom[sel])
        clipped = np.minimum(np.maximum(gate, 0.0), 1.0)
        stepping = first_row(stepping)
        gate = np.where(first_row(state.moving[sel]), clipped, stepping)
        out = np.array([k_lin, k_yaw, stepping, gate]).reshape(4, len(idx))
        return dict(zip(_MEASURES, out, strict=True))

    def reward(self, state: WalkState, rows: Rows, idx: np.ndarray, info: Info, action):
        if self.reward_version == 1:
            gate = info["tracking_gate"]
            r_lin = info["tracking_linear"] * gate * self.w_lin
            r_yaw = info["tracking_yaw"] * gate * self.w_yaw
            return r_lin + r_yaw, {"reward_linear": r_lin, "reward_yaw": r_yaw}
        # the mean velocities of the window (unfilled slots hold 0), their squared errors
        sel = slice(None) if len(idx) == rows.n else idx  # every row: views, not copies
        n = np.minimum(state.filled[sel], state.window)
        v = state.velocities[sel].sum(axis=1) / n[:, None]
        e = v - state.command[sel]
        e = e * e  # ex^2, ey^2, ew^2
        r_lin = np.exp((e[:, 0] + e[:, 1]) * self._lin[0]) * self._lin[1]
        r_yaw = np.exp(e[:, 2] * self._yaw[0]) * self._yaw[1]
        return r_lin + r_yaw, {"reward_linear": r_lin, "reward_yaw": r_yaw}


#: The measurements of a step of reward v1 (``WalkScenario.measure``), in their order.
_MEASURES = ("tracking_linear", "tracking_yaw", "stepping", "tracking_gate")

#: ``last_step`` of a leg that has not stepped since reset.
_NEVER = -(2**40)


def _start_pose(options: Any) -> tuple[float | None, np.ndarray | None]:
    """(heading rad, position (x, y)) of the reset options (None: not given); ValueError for
    an unknown key, a heading that is not a finite number or a position that is not 2 finite
    numbers."""
    unknown = [k for k in options if k not in RESET_OPTIONS]
    if unknown:
        raise ValueError(
            f"unknown reset option {unknown[0]!r} of the walking env; valid: "
            f"{', '.join(RESET_OPTIONS)}"
        )
    heading = options.get("heading")
    if heading is not None:
        try:
            heading = float(heading)
        except (TypeError, ValueError):
            heading = math.nan
        if not math.isfinite(heading):
            raise ValueError(
                f"reset option 'heading' must be a finite number (rad), got {options['heading']!r}"
            )
    position = options.get("position")
    if position is not None:
        try:
            position = np.array(position, dtype=float)
        except (TypeError, ValueError):
            position = np.full(1, np.nan)
        if position.shape != (2,) or not np.isfinite(position).all():
            raise ValueError(
                f"reset option 'position' must be 2 finite numbers (x, y) in m, got "
                f"{options['position']!r}"
            )
    return heading, position


class AmosWalkEnv(AmosEnv):
    r"""AMOS-WD06 / AMOS-WD08 walking on flat ground after a commanded velocity.

    ## Description
    The walking machines of Manoonpong et al. (AMOS-WD06: 6 legs, backbone joint BJ, 2-DOF tail;
    AMOS-WD08: 8 legs) walk on a plane. The command is one of the paper's Table 1 walking
    patterns, or any target velocity, and the reward tracks it.

    ## Action Space
    ``Box(-1, 1, (n,), float32)``: one motor-neuron output per leg joint, in the contract's motor
    order ``TR1, CR1, FR1, TR2, CR2, FR2, ..., TL1, CL1, FL1, ...`` (names in
    ``env.unwrapped.action_names``); n = 18 (WD06) or 24 (WD08), plus ``BJ`` with
    ``drive_backbone=True`` and then ``tail_yaw, tail_pitch`` with ``drive_tail=True`` (WD06;
    each mapped onto its control range, 0 -> its middle, +1 bends the front segment up). Each
    leg output is mapped by the robot's ``activation_to_target`` onto a joint target (rad) of a
    position servo; +1 is forward (TC), elevation (CTr) and extension (FTi). Outputs are clipped
    to [-1, 1]. The backbone BJ is held rigid at its start angle unless driven, the tail too. An
    action of the wrong shape or with a NaN / inf raises ``ValueError`` saying which.

    ## Observation Space
    A flat ``Box`` (float64) of the groups below, each optional through its flag;
    ``env.unwrapped.observation_structure`` maps group name -> slice.

    | group           | size      | content                                                       |
    |-----------------|-----------|---------------------------------------------------------------|
    | `joint_angles`  | 18 / 24   | angles normalised by the action mapping to [-1, 1], clipped   |
    | `foot_contacts` | 6 / 8     | foot touch force / robot weight (its share), in [0, 1]        |
    | `ir`            | 7         | IR FR, FL, R1, L1, R2, L2, RP in [0, 1] (0: nothing in range) |
    | `ud`            | 1         | upside-down signal UD in [0, 1] (0 upright, 1 upside down)    |
    | `orientation`   | 3         | gravity direction in the trunk frame (unit vector)            |
    | `velocities`    | 6         | trunk linear (m/s, +-2) and angular (rad/s, +-10) velocity    |
    | `command`       | 3         | target (vx, vy, yaw_rate), m/s and rad/s                      |

    All groups come from MuJoCo sensors read in one gather (``q_*``, ``contact_*``, ``IR_*``,
    ``trunk_zaxis`` of the robot model, and ``env_*`` axis, velocimeter and gyro sensors that the
    env adds at the trunk frame). IR distances become readings through the robot's
    ``ir_reading``. ``sensor_noise`` adds zero-mean Gaussian noise of that std to every IR
    reading and to UD after the reading model, then clips into [0, 1] (``envs.sensing``), so a
    ray that sees nothing reads ``max(N(0, sigma^2), 0)``.

    ## Rewards
    ``reward = reward_linear + reward_yaw + reward_ctrl + reward_contact`` (this order) with
    v = (vx, vy) and w the means over the last ``velocity_window`` seconds (25 control steps by
    default; fewer at the start of an episode) of the trunk's per-step displacement / dt in its
    heading frame and of its per-step yaw change / dt, and the tracking kernels

    - ``k_lin = exp(-|v - v_cmd|^2 / linear_sigma^2)``, ``k_yaw = exp(-(w - w_cmd)^2 /
      yaw_sigma^2)``.

    Reward v1 (``reward_version=1``, the ``-v1`` ids) gates both kernels by the motion that
    standing still cannot show:

    - ``B = exp(-|v_cmd|^2 / linear_sigma^2) * exp(-w_cmd^2 / yaw_sigma^2)``, the product of the
      kernels when standing still (v = 0, w = 0);
    - ``P = clip((k_lin * k_yaw - B) / (1 - B), 0, 1)`` where ``B < 1`` (the command asks for
      motion): 0 standing still (or anything tracking no better), 1 tracking exactly;
    - ``P = S``, the stepping measure, where ``B == 1`` (a zero command: ``marching``,
      ``reflex``): the fraction of legs whose last two steps both lie within the last
      ``stepping_window`` seconds (3 s), a step being a touchdown (the noise-free foot
      contact of ``info["foot_contacts"]`` going from 0 to > 0) after at least ``min_swing``
      seconds (0.2 s) off the ground. Standing, holding legs up, a one-off posture change and
      contact chatter earn 0;
    - ``reward_linear = linear_tracking_weight * k_lin * P``
    - ``reward_yaw = yaw_tracking_weight * k_yaw * P``
    - ``reward_ctrl = -ctrl_cost_weight * |action|^2``
    - ``reward_contact = -contact_cost_weight * F_trunk / (m g)``: F_trunk is the normal contact
      force on the trunk parts (``env_touch_*`` touch sensors that the env adds on box sites
      around the trunk's collision boxes), so a dragging belly costs and the feet do not

    ``info`` adds ``tracking_linear`` (k_lin), ``tracking_yaw`` (k_yaw), ``stepping`` (S) and
    ``tracking_gate`` (P). Over 10 s (WD06, seeds 0..2) the start posture held earns -15 (the
    control cost only) under every command, the paper's gait of the command 175 to 275
    (``forward`` 198, ``marching`` 275); WD08 likewise (``docs/reward_v1.md``).

    Reward v0 (``reward_version=0``, the ``-v0`` ids, kept bit for bit for old records):
    ``reward_linear = linear_tracking_weight * k_lin``, ``reward_yaw = yaw_tracking_weight *
    k_yaw``, the same costs, no gate and none of v1's info. Standing still earned 58 % of the
    paper's forward gait's return under ``forward`` (168 against 291 over 10 s; the zero action
    183, 63 %), 90 % under the turns and 101 % under ``marching``, because the yaw term paid in
    full for not turning and the linear kernel 24 % at zero speed; SAC learned to stand.

    Why a window: within a control step a walking trunk lurches (the paper's forward gait:
    per-step forward velocity 7.1 +- 13.8 cm/s), so a kernel on per-step velocities scored
    standing still above walking at the command (v0: 183 against 110 over 10 s). Over 1 s the
    gait's oscillation averages out (``amos_gym.experiments.reward_window``).

    Table 1 patterns map to (vx, vy, yaw_rate) by ``COMMANDS``: forward / backward
    +-``NOMINAL_SPEED`` = 0.06 m/s; turn_left / turn_right +-20 deg/s; marching and reflex stand
    still; LaR / LaL -+0.06 m/s sideways (y is left); the diagonals FDiR, BDiR, FDiL, BDiL
    0.05 m/s along both axes. ``info`` holds each term (``reward_linear``, ``reward_yaw``,
    ``reward_ctrl``, ``reward_contact``; the reward is their sum in this order), the velocities,
    ``power`` (sum |actuator force * velocity|, W), ``positive_power`` (sum max(force *
    velocity, 0), W), the true ``ud`` and ``foot_contacts`` (the noise-free group, also when the
    observation leaves it out); the reset info adds the episode's constants (``robot``, ``dt``,
    ``mass``, ``gravity``, ``action_names``, ``leg_names``). The cost of transport is an episode
    figure: ``amos_gym.rollout.metrics.cost_of_transport``.

    ## Starting State
    The model's ``home`` keyframe (else ``qpos0``): trunk at the origin facing +x, servos holding
    the keyframe angles. Hinge angles get U(-s, s) noise and hinge velocities N(0, s^2), with
    s = ``reset_noise_scale``. ``command="random"`` draws a pattern from the reset RNG.
    Reset options: ``env.reset(options={"heading": h, "position": (x, y)})`` rotates the trunk's
    free joint about world z by ``h`` rad and moves it to (x, y) (z unchanged), each optional;
    a heading that is not a finite number, a position that is not 2 finite numbers or an unknown
    key raises ``ValueError`` (naming the key and the valid ones). No options: the default start.

    ## Episode End
    - Termination: the trunk is upside down (UD > 0.75), if ``terminate_when_upside_down``.
    - Truncation: 1000 steps (40 s) through the registered ``TimeLimit``; a diverged simulation
      (MuJoCo's NaN / inf / huge-state warning and auto-reset, or a qvel norm above
      ``max_qvel``) truncates at once with ``info["diverged"] = True``, reward 0 and the last
      finite observation; ``step`` never raises for it.

    ## Arguments
    | argument                     | default     | meaning                                        |
    |------------------------------|-------------|------------------------------------------------|
    | `robot`                      | `"wd06"`    | `"wd06"` or `"wd08"` (set by the id)           |
    | `command`                    | `"forward"` | Table 1 name, `"random"` or (vx, vy, yaw_rate) |
    | `linear_tracking_weight`     | 1.0         | weight of `reward_linear`                      |
    | `yaw_tracking_weight`        | 0.5         | weight of `reward_yaw`                         |
    | `linear_sigma`               | 0.05        | m/s, width of the linear tracking kernel       |
    | `yaw_sigma`                  | 0.35        | rad/s, width of the yaw tracking kernel        |
    | `velocity_window`            | 1.0         | s, velocities averaged for tracking (0: 1 step)|
    | `include_command`            | True        | add the `command` observation group            |
    | `reward_version`             | 1           | 1 (the -v1 ids) or 0 (the -v0 ids' reward)     |
    | `min_swing`                  | 0.2         | s off the ground before a touchdown is a step  |
    | `stepping_window`            | 3.0         | s within which a leg's last two steps count    |
    | `xml_file`                   | robot scene | MJCF scene (path, or a file name in assets/)   |
    | `frame_skip`                 | 8           | physics steps per control step (dt = 0.04 s)   |
    | `ctrl_cost_weight`           | 0.005       | weight of the control cost (`reward_ctrl`)     |
    | `contact_cost_weight`        | 0.05        | weight of the trunk contact (`reward_contact`) |
    | `reset_noise_scale`          | 0.01        | start-state noise s                            |
    | `sensor_noise`               | 0.0         | std of Gaussian noise on IR and UD             |
    | `servo_latency`              | 0           | control steps between an action and its effect |
    | `drive_tail`                 | False       | add `tail_yaw, tail_pitch` actions (WD06)      |
    | `drive_backbone`             | False       | add the backbone `BJ` action (WD06)            |
    | `ctr_reach`                  | (0, 0)      | deg the CTr map reaches below / above its range|
    | `include_<group>`            | True        | each observation group (joint_angles, ...)     |
    | `terminate_when_upside_down` | True        | terminate when UD > 0.75                       |
    | `max_qvel`                   | 1000        | qvel norm above this counts as divergence      |
    | `floor_friction`             | None        | sliding friction of foot-floor contacts (> 0)  |
    | `trunk_mass_scale`           | 1.0         | factor on trunk segment mass, inertia (> 0)    |
    | `randomize`                  | None        | per-episode ranges, or `"default"` (see below) |
    | `render_mode`                | None        | see Rendering                                  |
    | `width`, `height`            | 640, 480    | frame size                                     |
    | `camera`                     | `"track"`   | camera name or id; `track` follows the trunk   |

    ``floor_friction`` sets the first (sliding) friction component of every foot geom and of
    the floor (the feet have ``priority="1"`` and decide their contacts, so both get it): a
    foot-floor contact then has exactly that coefficient (None: the model's, 1.0).
    ``trunk_mass_scale`` multiplies the mass and inertia of the trunk segments (WD06: ``trunk``
    and ``front``; WD08: ``trunk``), so ``env.unwrapped.mass`` (cost of transport, the
    ``foot_contacts`` normalisation) follows. The defaults keep the model bit for bit; a value
    that is not finite and > 0 raises ``ValueError`` naming the argument.

    ``randomize`` (domain randomization, ``docs/randomization.md``): a mapping from a quantity
    (``friction``, ``trunk_mass``, ``leg_mass``, ``servo_gain``, ``servo_force``, ``latency``,
    ``sensor_noise``) to a range ``(low, high)``, or a preset name (``"default"``). Each reset
    draws the episode's values from the env's ``np_random`` and writes them into
    ``env.unwrapped.model`` (never a recompile); the reset info reports them as
    ``dr_<quantity>``. None (and ``{}``) keep the model bit for bit.

    An unknown argument raises ``UnknownArgumentError`` (a ``ValueError`` and a ``TypeError``)
    naming it and listing the valid ones (``amos_gym.envs.arguments``).

    ## Rendering
    ``rgb_array``, ``depth_array`` and ``rgbd_tuple`` render offscreen through MuJoCo's renderer,
    headless with ``MUJOCO_GL=egl`` (``osmesa`` as the fallback); ``human`` opens a window and
    needs a display. The default camera ``track`` follows the trunk (added when the model has no
    camera of that name).

    ## Version History
    * v1: reward v1, the tracking terms gated by the motion standing cannot show (the command's
      motion, or stepping under a zero command): standing still earns nothing but its costs;
      ``tracking_*`` and ``stepping`` in ``info``; reset options ``heading``, ``position``.
    * v0: initial version (``reward_version=0``). Since 2026-12-16 the tracking terms use the
      velocities averaged over ``velocity_window`` (1 s); before, the per-step ones
      (``velocity_window=0`` restores it).
    """

    scenario_class = WalkScenario

    @property
    def command(self) -> tuple[float, float, float]:
        """The current target (vx, vy, yaw_rate)."""
        return tuple(self.rows.state.command[0].tolist())  # type: ignore[return-value]

    @property
    def command_name(self) -> str:
        """The current pattern name (``"custom"`` for an explicit triple)."""
        return str(self.rows.state.names[0])
