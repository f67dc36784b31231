"""The behaviour table: every Table 1 action on a robot, measured in simulation (Sect. 4).

Each action runs for ``settle + seconds`` of simulated time from the ``home`` keyframe in the
flat-ground walking env, driven by :class:`~amos_gym.control.LocomotionPolicy`. After the
settling time we record the mean heading-frame velocity (vx forward, vy left), the mean yaw
rate, the fraction of time with at least n/2 feet on the ground, the alternation of the two
leg groups (from the foot contacts) and, for the reflex, the time to reach the posture.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import gymnasium as gym
import numpy as np

from amos_gym.control import LocomotionPolicy, load_params
from amos_gym.control.policies import ParamsArg
from amos_gym.neural.patterns import ACTIONS, CURVES
from amos_gym.robots import get_robot

CONTACT_ON = 0.05  # foot-contact observation above which a foot counts as down
REFLEX_POSTURE_TOL = 0.2  # 10 % of the normalised joint range [-1, 1]


@dataclass
class BehaviourRow:
    robot: str
    action: str
    vx: float  # cm/s, heading frame
    vy: float  # cm/s
    yaw_rate: float  # deg/s
    support: float  # fraction of time with >= n_legs/2 feet down
    alternation: float  # -corr(feet down in group +1, in group -1); 1 = perfect alternation
    reflex_time: float = float("nan")  # s to reach the note-7 posture (reflex only)
    extra: dict = field(default_factory=dict)

    @property
    def speed(self) -> float:
        return float(np.hypot(self.vx, self.vy))


def measure(
    robot: str,
    action: str | None = None,
    inputs: np.ndarray | None = None,
    params: ParamsArg = None,
    seconds: float = 20.0,
    settle: float = 2.0,
    seed: int = 0,
    **env_kwargs,
) -> BehaviourRow:
    spec = get_robot(robot)
    ps = load_params(params)
    command = action if action in ACTIONS else "marching"
    env = gym.make(
        f"Amos{spec.name.upper()}-v0",
        command=command,
        terminate_when_upside_down=False,
        max_episode_steps=int((settle + seconds) * 25) + 10,
        **env_kwargs,
    )
    pattern = None if inputs is not None else action
    pol = LocomotionPolicy(spec.name, pattern=pattern, inputs=inputs, params=ps)
    obs, info = env.reset(seed=seed)
    u = env.unwrapped
    sl_c, sl_q = u.observation_structure["foot_contacts"], u.observation_structure["joint_angles"]
    n_settle, n = int(settle * 25), int(seconds * 25)
    vx, vy, wz, down = [], [], [], []
    reflex_t = float("nan")
    target = spec.reflex_activation
    for k in range(n_settle + n):
        a, _ = pol.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        if term or trunc:
            break
        if action == "reflex" and np.isnan(reflex_t):
            if np.all(np.abs(obs[sl_q] - target) <= REFLEX_POSTURE_TOL):
                reflex_t = (k + 1) / 25.0
        if k >= n_settle:
            vx.append(info["forward_velocity"])
            vy.append(info["lateral_velocity"])
            wz.append(info["yaw_rate"])
            down.append(obs[sl_c] > CONTACT_ON)
    env.close()
    down_a = np.array(down, dtype=float)
    groups = spec.groups
    ga, gb = down_a[:, groups > 0].sum(1), down_a[:, groups < 0].sum(1)
    alt = -float(np.corrcoef(ga, gb)[0, 1]) if ga.std() > 0 and gb.std() > 0 else 0.0
    return BehaviourRow(
        robot=spec.name,
        action=action or "inputs",
        vx=100.0 * float(np.mean(vx)),
        vy=100.0 * float(np.mean(vy)),
        yaw_rate=float(np.degrees(np.mean(wz))),
        support=float(np.mean(down_a.sum(1) >= spec.n_legs // 2)),
        alternation=alt,
        reflex_time=reflex_t,
        extra={"steps": len(vx)},
    )


def check(row: BehaviourRow, forward_speed: float) -> list[str]:
    """The issue's direction criteria for one row; returns the failures (empty: pass)."""
    a, vx, vy, w = row.action, row.vx, row.vy, row.yaw_rate
    fails = []

    def need(cond: bool, what: str) -> None:
        if not cond:
            fails.append(f"{a}: {what}")

    half = 3 if get_robot(row.robot).n_legs == 6 else 4
    if a in ("forward", "backward"):
        sign = 1 if a == "forward" else -1
        need(sign * vx >= 3.0, f"vx {vx:.2f} cm/s, need {'+' if sign > 0 else '-'}>= 3")
        need(abs(vy) <= abs(vx) / 2, f"|vy| {abs(vy):.2f} > |vx|/2")
        need(abs(w) <= 3.0, f"|yaw rate| {abs(w):.2f} > 3 deg/s")
    elif a in ("turn_left", "turn_right"):
        sign = 1 if a == "turn_left" else -1
        need(sign * w >= 5.0, f"yaw rate {w:.2f} deg/s, need {'+' if sign > 0 else '-'}>= 5")
        need(row.speed < forward_speed / 3, f"speed {row.speed:.2f} >= forward/3")
    elif a in ("lar", "lal"):
        sign = 1 if a == "lal" else -1
        need(sign * vy >= 1.5, f"vy {vy:.2f} cm/s, need {'+' if sign > 0 else '-'}>= 1.5")
        need(abs(vx) <= abs(vy), f"|vx| {abs(vx):.2f} > |vy|")
        need(abs(w) <= 3.0, f"|yaw rate| {abs(w):.2f} > 3 deg/s")
    elif a in ("fdir", "bdir", "fdil", "bdil"):
        sx = 1 if a[0] == "f" else -1
        sy = 1 if a[-1] == "l" else -1
        need(sx * vx >= 1.0, f"vx {vx:.2f} cm/s with the wrong sign or < 1")
        need(sy * vy >= 1.0, f"vy {vy:.2f} cm/s with the wrong sign or < 1")
        need(abs(w) <= 5.0, f"|yaw rate| {abs(w):.2f} > 5 deg/s")
    elif a == "marching":
        need(row.speed < 1.0, f"speed {row.speed:.2f} >= 1 cm/s")
        need(row.alternation > 0.5, f"feet do not alternate ({row.alternation:.2f})")
    elif a == "reflex":
        need(row.reflex_time <= 1.0, f"posture reached after {row.reflex_time} s (> 1 s)")
        need(row.speed < 1.0, f"speed {row.speed:.2f} >= 1 cm/s while in reflex")
    if a in ("forward", "backward", "turn_left", "turn_right", "marching"):
        need(row.support >= 0.8, f">= {half} feet down only {row.support:.0%} of the time")
    if a != "reflex":
        need(row.alternation > 0.5, f"leg groups do not alternate ({row.alternation:.2f})")
    return fails


def behaviour_table(
    robot: str, params: ParamsArg = None, actions: tuple[str, ...] = ACTIONS, **kw
) -> list[BehaviourRow]:
    return [measure(robot, a, params=params, **kw) for a in actions]


def curve_rows(robot: str, params: ParamsArg = None, **kw) -> list[BehaviourRow]:
    """Fig. 15's curve-walking settings."""
    return [measure(robot, c, inputs=np.array(v), params=params, **kw) for c, v in CURVES.items()]


def to_markdown(rows: list[BehaviourRow]) -> str:
    fwd = next((r.vx for r in rows if r.action == "forward"), float("nan"))
    head = (
        "| action | vx (cm/s) | vy (cm/s) | yaw rate (deg/s) | >= n/2 feet down | "
        "group alternation | reflex (s) | criteria |\n|---|---:|---:|---:|---:|---:|---:|---|"
    )
    lines = [head]
    for r in rows:
        fails = check(r, fwd) if r.action in ACTIONS else []
        verdict = "pass" if not fails else "FAIL: " + "; ".join(f.split(": ", 1)[1] for f in fails)
        if r.action not in ACTIONS:
            verdict = "(Fig. 15)"
        rt = "" if np.isnan(r.reflex_time) else f"{r.reflex_time:.2f}"
        lines.append(
            f"| {r.action} | {r.vx:+.2f} | {r.vy:+.2f} | {r.yaw_rate:+.2f} | {r.support:.0%} | "
            f"{r.alternation:.2f} | {rt} | {verdict} |"
        )
    return "\n".join(lines) + "\n"


def as_dicts(rows: list[BehaviourRow]) -> list[dict]:
    return [asdict(r) for r in rows]


def input_plane(
    robot: str, n: int = 9, params: ParamsArg = None, seconds: float = 8.0, settle: float = 2.0
) -> dict[str, np.ndarray]:
    """Fig. 11: the (I4, I5) plane on an n x n grid (I1 = 0, I2 = 1, I3 = 1).

    Returns the grid values and, per cell, vx, vy (cm/s) and the yaw rate (deg/s).
    """
    vals = np.linspace(-1.0, 1.0, n)
    out = {k: np.zeros((n, n)) for k in ("vx", "vy", "yaw_rate")}
    for i, i4 in enumerate(vals):
        for j, i5 in enumerate(vals):
            r = measure(
                robot,
                inputs=np.array([0, 1, 1, i4, i5]),
                params=params,
                seconds=seconds,
                settle=settle,
            )
            out["vx"][i, j], out["vy"][i, j], out["yaw_rate"][i, j] = r.vx, r.vy, r.yaw_rate
    out["I4"] = vals
    out["I5"] = vals
    return out


def plot_input_plane(plane: dict[str, np.ndarray], path, title: str = ""):
    """Fig. 11 analogue: forward speed and yaw rate over the (I4, I5) plane."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    ext = (plane["I5"][0], plane["I5"][-1], plane["I4"][0], plane["I4"][-1])
    for ax, key, label, cmap in (
        (axes[0], "vx", "forward speed vx (cm/s)", "RdBu_r"),
        (axes[1], "yaw_rate", "yaw rate (deg/s, + = left)", "PuOr_r"),
    ):
        z = plane[key]
        lim = float(np.abs(z).max()) or 1.0
        im = ax.imshow(z, origin="lower", extent=ext, cmap=cmap, vmin=-lim, vmax=lim)
        ax.plot([-1, 1], [-1, 1], "k--", lw=0.8)
        ax.set_xlabel("I5 (right VRN)")
        ax.set_ylabel("I4 (left VRN)")
        ax.set_title(label)
        fig.colorbar(im, ax=ax, shrink=0.85)
    fig.suptitle(title or "Fig. 11: the (I4, I5) input plane (I1 = 0, I2 = 1, I3 = 1)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
