"""Roll a policy out in an env and record what the paper's figures show.

A :class:`Trace` holds, per control step, the joint angles (normalised), the foot contacts,
the IR and UD readings, the motor-neuron outputs (the actions), the trunk pose and, for the
sensor-driven policy, the preprocessing signals (NP1..NP4, I1..I5). Frames go straight to a
video file when one is asked for, so long runs do not fill memory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass
class Trace:
    motor_names: tuple[str, ...]
    leg_names: tuple[str, ...]
    ir_names: tuple[str, ...]
    dt: float
    joint_angles: list = field(default_factory=list)
    contacts: list = field(default_factory=list)
    ir: list = field(default_factory=list)
    ud: list = field(default_factory=list)
    actions: list = field(default_factory=list)
    xy_yaw: list = field(default_factory=list)
    signals: dict = field(default_factory=dict)
    labels: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        out = {
            k: np.asarray(getattr(self, k))
            for k in ("joint_angles", "contacts", "ir", "ud", "actions", "xy_yaw")
        }
        out["t"] = np.arange(len(self.actions)) * self.dt
        out.update({k: np.asarray(v) for k, v in self.signals.items()})
        return out


def rollout(
    env,
    policy,
    steps: int,
    seed: int = 0,
    video: str | Path | None = None,
    progress: bool = False,
    schedule: list[tuple[int, str]] | None = None,
    reset_options: dict | None = None,
) -> Trace:
    """Run ``policy`` for ``steps`` control steps; ``schedule`` switches patterns
    (``[(step, pattern), ...]``, for a LocomotionPolicy) as in Figs. 12-16."""
    u = env.unwrapped
    st = u.observation_structure
    tr = Trace(tuple(u.action_names), tuple(u.leg_names), tuple(u.robot.ir_names), u.dt)
    writer = None
    if video is not None:
        import imageio.v2 as imageio

        Path(video).parent.mkdir(parents=True, exist_ok=True)
        writer = imageio.get_writer(str(video), fps=round(1.0 / u.dt), macro_block_size=8)
    obs, info = env.reset(seed=seed, options=reset_options)
    policy.reset()
    todo = dict(schedule or [])
    label = ""
    it = range(steps)
    if progress:
        from tqdm import tqdm

        it = tqdm(it, desc="simulating", unit="step")
    try:
        for k in it:
            if k in todo:
                policy.set_pattern(todo[k])
                label = todo[k]
            a, _ = policy.predict(obs)
            obs, _, term, trunc, info = env.step(a)
            tr.actions.append(np.asarray(a, dtype=float))
            tr.joint_angles.append(obs[st["joint_angles"]].copy())
            tr.contacts.append(obs[st["foot_contacts"]].copy())
            tr.ir.append(obs[st["ir"]].copy())
            tr.ud.append(float(obs[st["ud"]][0]))
            tr.xy_yaw.append((info["x_position"], info["y_position"], info["yaw"]))
            tr.labels.append(label)
            pre = getattr(policy.controller, "preprocessing", None)
            if pre is not None:
                for name, v in pre().items():
                    tr.signals.setdefault(name, []).append(float(v[0]))
            if writer is not None:
                writer.append_data(env.render())
            if term or trunc:
                break
    finally:
        if writer is not None:
            writer.close()
    return tr
