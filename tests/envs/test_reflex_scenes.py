"""The reflexes in scripted rough-task scenes, each against the reflex-free controller in the
same scene (same env, same CTr reach, same seed): a foot over a hole (searching), a leg
against a step (elevation), WD06's backbone at a tall box and with its front feet hanging."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

import amos_gym  # noqa: F401
from amos_gym.control import LocomotionPolicy
from amos_gym.neural.motor_stage import REFLEX_REACH, WALKING_RANGES


def _run(reflexes, steps: int, heights=None, origin=None, place=None, **env_kw):
    """Run the forward gait in a scene; per step: the foot z (m), foot contacts, CTr servo
    targets (deg), BJ angle (deg) and the controller's signals ``ER.*``."""
    backbone = reflexes in ("backbone", "all")
    env = gym.make(
        "AmosWD06Rough-v0", ctr_reach=REFLEX_REACH, reset_noise_scale=0.0,
        drive_backbone=backbone, **env_kw,
    )  # fmt: skip
    u = env.unwrapped
    options = None if heights is None else {"heights": heights, "heights_origin": origin}
    obs, _ = env.reset(seed=0, options=options)
    if place is not None:
        obs = u.place_terrain(*place)
    pol = LocomotionPolicy(
        "wd06", reflexes=reflexes, ctr_reach=REFLEX_REACH,
        observation_structure=u.observation_structure,
    )  # fmt: skip
    pol.reset(0)
    feet = [u.model.geom(f"{leg}_foot").id for leg in u.leg_names]
    ctr = [u.model.actuator(f"{leg}_CTr").id for leg in u.leg_names]
    bj = u.model.joint("BJ").qposadr[0]
    out = {"z": [], "fc": [], "ctr": [], "bj": [], "er": []}
    for _ in range(steps):
        action, _ = pol.predict(obs)
        obs, _, _, _, info = env.step(action)
        out["z"].append(u.data.geom_xpos[feet, 2].copy())
        out["fc"].append(np.array(info["foot_contacts"]))
        out["ctr"].append(np.degrees(u.data.ctrl[ctr]))
        out["bj"].append(math.degrees(u.data.qpos[bj]))
    env.close()
    return {k: np.array(v) for k, v in out.items()}, u.leg_names


def test_searching_reflex_reaches_down_into_a_hole():
    """A 4 cm platform with a hole (0.1 x 0.2 m) under R2's first stance: with the searching
    reflex R2's foot goes lower and touches the floor within that stance; without it, it hangs."""
    h = np.full((8, 6), 0.04)
    h[4, 1:3] = 0.0  # x -0.005..0.095, y -0.17..0.03: R2's foot
    stance = slice(15, 30)  # R2's first stance (steps), over the hole
    runs = {r: _run(r, 30, h, (-0.405, -0.27))[0] for r in (False, "search")}
    k = 1  # R2
    z = {r: runs[r]["z"][stance, k].min() for r in runs}
    fc = {r: runs[r]["fc"][stance, k].max() for r in runs}
    print("hole: min foot z (cm)", {r: round(100 * v, 2) for r, v in z.items()},
          "max contact", {r: round(v, 3) for r, v in fc.items()})  # fmt: skip
    assert z["search"] < z[False] - 0.005  # at least 5 mm lower
    assert fc[False] < 0.02 < fc["search"]  # the reflex's foot finds the floor


def test_elevation_reflex_lifts_a_leg_over_a_step():
    """A 4.5 cm wall across the lane in front of the front legs (250 steps, 10 s): with the
    elevation reflex the front legs' CTr targets rise above the walking range's top and the
    front feet get onto the wall; without it they never do."""
    wall = 0.045
    place = (np.full((2, 6), wall), (0.23, -0.3))
    runs = {r: _run(r, 250, place=place)[0] for r in (False, "elevate")}
    top = WALKING_RANGES["C"][1]
    front = [0, 3]  # R1, L1
    ctr = {r: runs[r]["ctr"][:, front].max() for r in runs}
    on = {r: (runs[r]["z"][:, front] > wall + 0.005).mean() for r in runs}
    print("step: max front CTr target (deg)", {r: round(v, 1) for r, v in ctr.items()},
          "front feet above the wall (fraction of steps)",
          {r: round(v, 3) for r, v in on.items()})  # fmt: skip
    assert ctr[False] <= top + 1e-6 < ctr["elevate"]
    assert on[False] == 0.0 and on["elevate"] > 0.2


def test_backbone_bends_up_at_a_tall_box_and_down_with_the_front_feet_hanging():
    """A 15 cm box 0.15 m ahead of the front IRs: BJ bends up (> 0). A 5 cm platform under the
    middle and hind legs with the front feet over the floor: BJ bends down (< 0; weakly: in
    the tripod gait R1 and L1 are in opposite groups, so both front feet are off the ground,
    the circuit's N1, only while the stance foot hangs). The reflex-free controller holds BJ
    at its start angle (0; it wobbles by < 1 degree) in both."""
    box = (np.full((1, 6), 0.15), (0.35, -0.3))
    up = {r: _run(r, 40, place=box)[0]["bj"] for r in (False, "backbone")}
    h = np.full((4, 6), 0.05)  # x -0.3..0.1: under the middle and hind legs, not the front
    down = {r: _run(r, 120, h, (-0.3, -0.3))[0]["bj"] for r in (False, "backbone")}
    print("backbone: BJ max at the box (deg)", {r: round(v.max(), 1) for r, v in up.items()},
          "BJ min, feet hanging", {r: round(v.min(), 1) for r, v in down.items()})  # fmt: skip
    assert abs(up[False]).max() < 1.0 and up["backbone"].max() > 5.0
    assert abs(down[False]).max() < 1.0
    assert down["backbone"].min() < min(-2.5, down[False].min() - 1.5)
