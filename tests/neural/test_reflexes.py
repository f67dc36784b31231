"""The leg reflexes (searching, elevation) at the network level, against the reflex-free net."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.contract import leg_layout
from amos_gym.neural import (
    LocomotionController,
    ParameterSet,
    SensorDrivenController,
    build_network,
)
from amos_gym.neural.motor_stage import REFLEX_REACH
from amos_gym.neural.network import REFLEX_PRESETS

STANCE_LOAD = 1.0 / 6.0  # a stance foot of WD06 carries about 1 / n_legs of the weight
LEGS = [leg.name for leg in leg_layout(6)]


def _col(ctrl, joint: str, leg: str) -> int:
    return ctrl.motor_names.index(f"{joint}{leg}")


def _down(free_out: np.ndarray, ctrl) -> np.ndarray:
    """Foot contacts of a robot whose feet are down while their CTr neurons are (< 0)."""
    cols = [_col(ctrl, "C", leg) for leg in LEGS]
    return np.where(free_out[cols] < 0.0, STANCE_LOAD, 0.0)


def test_presets_add_their_parts_only():
    base, _ = build_network(6)
    for name, parts in REFLEX_PRESETS.items():
        net, motors = build_network(6, reflexes=name)
        added = set(net.neurons) - set(base.neurons)
        assert any(n.startswith("SR.") for n in added) == ("search" in parts), name
        assert any(n.startswith("ER.") for n in added) == ("elevate" in parts), name
        assert (motors[-1] == "BJ") == ("backbone" in parts), name
        # the paper's part is untouched: every old neuron and synapse as it was
        assert all(net.neurons[k] == n for k, n in base.neurons.items()), name
        assert all(net.synapses[k] == s for k, s in base.synapses.items()), name
    with pytest.raises(ValueError, match="reflexes must be"):
        build_network(6, reflexes="sometimes")


def test_searching_reflex_lowers_and_extends_a_leg_without_ground_and_resets_at_swing():
    free = LocomotionController(6, ctr_reach=REFLEX_REACH)  # the same map, no reflexes
    ctrl = LocomotionController(6, reflexes="search")
    c, f = _col(ctrl, "C", "R2"), _col(ctrl, "F", "R2")
    contacts = np.full(6, STANCE_LOAD)
    contacts[LEGS.index("R2")] = 0.0  # R2 finds no ground, in every stance
    lower, extend, in_swing, stance = [], [], [], 1.0
    for t in range(200):
        a, b = free.step()[0], ctrl.step(contacts=contacts)[0]
        acc, swing = ctrl.signal("SR.R2")[0], stance < 1e-3  # A follows ST by one step
        stance = ctrl.signal("ST.R2")[0]
        if t < 40:
            continue
        if stance > 0.999 and acc > 4.0:  # late in a stance without ground
            lower.append(a[c] - b[c])
            extend.append(b[f] - a[f])
        if swing:
            in_swing.append(acc)
    assert len(lower) > 5
    assert min(lower) > 0.0  # CTr lower than without the reflex
    assert max(extend) > 0.1 and min(extend) > 0.0  # FTi extended (search_fti A degrees)
    assert len(in_swing) > 10 and max(in_swing) < 0.01  # A (up to ~8) is reset in every swing


def test_searching_reflex_does_nothing_with_the_foot_on_the_ground():
    free = LocomotionController(6, ctr_reach=REFLEX_REACH)  # the same map, no reflexes
    ctrl = LocomotionController(6, reflexes="search")
    contacts = np.full(6, STANCE_LOAD)
    diff = max(np.abs(free.step() - ctrl.step(contacts=contacts)).max() for _ in range(200))
    assert diff < 1e-4


def _blocked_swing(reflexes: str = "elevate", params=None):
    """R2's swing is blocked for 10 steps (its foot touches); the foot then hangs free for 12
    steps, then touches down with the reflex-free robot's phase again."""
    free = LocomotionController(6, ctr_reach=REFLEX_REACH)  # the same map, no reflexes
    ctrl = LocomotionController(6, reflexes=reflexes, params=params)
    out_free, out, er, blocked = [], [], [], None
    a = free.step()[0]
    for t in range(160):
        contacts = _down(a, ctrl)
        if blocked is None and t > 60 and ctrl.signal("SW.R2")[0] > 0.9:
            blocked = t
        if blocked is not None and blocked <= t < blocked + 10:
            contacts[LEGS.index("R2")] = STANCE_LOAD
        elif blocked is not None and blocked + 10 <= t < blocked + 22:
            contacts[LEGS.index("R2")] = 0.0
        out.append(ctrl.step(contacts=contacts)[0].copy())
        out_free.append(a)
        er.append(ctrl.signal("ER.R2")[0])
        a = free.step()[0]
    return ctrl, np.array(out_free), np.array(out), np.array(er), blocked


def test_elevation_reflex_lifts_and_retracts_a_blocked_leg_while_blocked_then_releases():
    ps = ParameterSet()
    ps["reflex.elev_tc"] = -0.8  # the reference's TC back (the default 0 lifts only)
    ctrl, free, out, er, t0 = _blocked_swing(params=ps)
    c, tc = _col(ctrl, "C", "R2"), _col(ctrl, "T", "R2")
    on = np.flatnonzero(er > 0.5)
    assert len(on) > 0 and on[0] >= t0 + 5  # fires after elev_steps of the block, not before
    assert len(on) <= 10  # while the block lasts (elev_leak 0: no hold), then released
    assert np.all(np.diff(on) == 1)  # one episode of elevation
    held = slice(on[0], on[-1] + 1)  # the motor stage acts in the same step: no delay
    assert np.all(out[held, c] >= free[held, c] - 1e-9)  # CTr up (or already at the top)
    assert out[held, c].min() > 0.9  # near the top of the extended range
    assert (free[held, tc] - out[held, tc]).max() > 0.3  # TC back
    after = slice(on[-1] + 15, None)
    assert er[after].max() < 1e-3
    assert np.abs(out[after] - free[after]).max() < 1e-3  # released


def test_elevation_reflex_stays_off_in_normal_walking():
    free = LocomotionController(6, ctr_reach=REFLEX_REACH)  # the same map, no reflexes
    ctrl = LocomotionController(6, reflexes="elevate")
    a, worst, diff = free.step()[0], 0.0, 0.0
    for _ in range(300):
        b = ctrl.step(contacts=_down(a, ctrl))[0]
        worst = max(worst, max(ctrl.signal(f"ER.{leg}")[0] for leg in LEGS))
        diff = max(diff, np.abs(a - b).max())
        a = free.step()[0]
    assert worst < 0.01
    assert diff < 1e-3


def test_wd08_gets_the_leg_reflexes_per_leg():
    ctrl = LocomotionController(8, reflexes=True)
    assert ctrl.n_motors == 24
    assert {f"SR.{leg.name}" for leg in leg_layout(8)} <= set(ctrl.compiled.names)
    out = ctrl.step(contacts=np.full(8, 0.125))
    assert out.shape == (1, 24) and np.all(np.abs(out) <= 1.0)


@pytest.mark.parametrize("make", [LocomotionController, SensorDrivenController])
def test_contact_inputs_are_checked(make):
    ctrl = make(6, reflexes="legs", batch=2)
    step = (
        (lambda **kw: ctrl.step(**kw))
        if make is LocomotionController
        else (lambda **kw: ctrl.step(np.zeros(8), **kw))
    )
    with pytest.raises(ValueError, match="need the foot contacts"):
        step()
    with pytest.raises(ValueError, match=r"shape \(6,\) or \(2, 6\)"):
        step(contacts=np.zeros((2, 5)))
    bad = np.full((2, 6), 0.1)
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"NaN or inf: \['FC.R3'\]"):
        step(contacts=bad)
    bad[1, 2] = 1.5
    with pytest.raises(ValueError, match=r"in \[0, 1\]: \['FC.R3'\]"):
        step(contacts=bad)
    assert step(contacts=np.full(6, 0.1)).shape == (2, 18)
    assert step().shape == (2, 18)  # held until the next contacts
    plain = make(6)
    with pytest.raises(ValueError, match="needs a network with reflexes"):
        if make is LocomotionController:
            plain.step(contacts=np.zeros(6))
        else:
            plain.step(np.zeros(8), contacts=np.zeros(6))
