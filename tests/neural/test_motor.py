"""The motor layer for 4, 6 and 8 legs (Sects. 3, 3.4; notes 7 and 8)."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.contract import leg_layout
from amos_gym.neural import (
    ACTIONS,
    LocomotionController,
)
from amos_gym.neural.analysis import phase_lead
from tests.neural.helpers import run

# -- Motor layer (Sects. 3, 3.4; notes 7 and 8) -------------------------------------------
MOVING = [a for a in ACTIONS if a != "reflex"]


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_ctr_groups_alternate(legs):
    layout = leg_layout(legs)
    for pattern in MOVING:
        c = LocomotionController(legs, pattern=pattern)
        m, _ = run(c, 200)
        ctr = {leg.name: m[:, 3 * k + 1] for k, leg in enumerate(layout)}
        ref = ctr["R1"]
        assert np.ptp(ref) > 0.5, pattern
        for leg in layout:
            r = np.corrcoef(ref, ctr[leg.name])[0, 1]
            assert r == pytest.approx(leg.group, abs=0.05), (pattern, leg.name)


def test_tripod_and_tetrapod_groups():
    assert {leg.name for leg in leg_layout(6) if leg.group == 1} == {"R1", "L2", "R3"}
    assert {leg.name for leg in leg_layout(8) if leg.group == -1} == {"R4", "R2", "L3", "L1"}
    assert {leg.name for leg in leg_layout(4) if leg.group == 1} == {"R1", "L2"}


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_fti_left_right_inverse_in_lateral_and_diagonal_walking(legs):
    """Note 8: the right FTi phase is inverse to the left in lateral and diagonal walking."""
    layout = leg_layout(legs)
    for pattern in ("fdir", "bdir", "lar", "fdil", "bdil", "lal"):
        m, _ = run(LocomotionController(legs, pattern=pattern), 200)
        fti = {leg.name: m[:, 3 * k + 2] for k, leg in enumerate(layout)}
        ref = fti["L1"]
        assert np.ptp(ref) > 0.5
        for leg in layout:
            sign = leg.group * leg.mirror * -1  # L1 has group -1, mirror +1
            r = np.corrcoef(ref, fti[leg.name])[0, 1]
            assert r == pytest.approx(sign, abs=0.05), (pattern, leg.name)
    # forward walking: the FTi joints are held flexed (I2 = 1)
    m, _ = run(LocomotionController(legs, pattern="forward"), 100)
    assert np.all(m[:, 2::3] < -0.95)


def test_lateral_direction_reverses_with_i3():
    """LaR vs LaL: the FTi-CTr phase relation of a leg reverses (Figs. 12-13)."""
    leads = []
    for pattern in ("lar", "lal"):
        m, _ = run(LocomotionController(6, pattern=pattern), 640)
        leads.append(phase_lead(m[:, 11], m[:, 10]))  # FL1 against CL1
    assert abs(leads[0]) == pytest.approx(np.pi / 2, abs=0.4)
    assert np.sign(leads[0]) == -np.sign(leads[1])


@pytest.mark.parametrize("legs", [4, 6, 8])
def test_reflex_posture_note7(legs):
    c = LocomotionController(legs, pattern="fdil")
    run(c, 100)
    m, _ = run(c, 50, skip=10, pattern="reflex")
    for k, leg in enumerate(leg_layout(legs)):
        tc, ctr, fti = m[:, 3 * k], m[:, 3 * k + 1], m[:, 3 * k + 2]
        assert np.all(tc > 0.99) if leg.front else np.all(tc < -0.99), leg.name
        assert np.all(ctr > 0.99) and np.all(fti > 0.99), leg.name


def test_marching_has_no_tc_or_fti_swing():
    m, _ = run(LocomotionController(6, pattern="marching"), 200)
    assert np.ptp(m[:, 0::3], axis=0).max() < 1e-9
    assert np.ptp(m[:, 2::3], axis=0).max() < 1e-3
    assert np.ptp(m[:, 1::3], axis=0).min() > 0.5


def test_internal_network_is_the_same_for_every_leg_count():
    nets = {n: LocomotionController(n).network for n in (4, 6, 8)}
    core = {
        n: {k: v for k, v in net.synapses.items() if v.module in ("cpg", "psn", "vrn")}
        for n, net in nets.items()
    }
    assert core[4] == core[6] == core[8]
    assert len(LocomotionController(8).motor_names) == 24
    assert LocomotionController(6).motor_names[:4] == ("TR1", "CR1", "FR1", "TR2")
    assert LocomotionController(6).motor_names[9:12] == ("TL1", "CL1", "FL1")
