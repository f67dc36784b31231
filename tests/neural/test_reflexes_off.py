"""Reflexes off: the paper's controller as before; the new parameter groups change nothing else."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.control.policies import default_observation_structure
from amos_gym.neural import (
    LocomotionController,
    NetworkRunner,
    ParameterSet,
    SensorDrivenController,
    build_network,
    default_parameters,
)
from amos_gym.neural.patterns import PATTERNS, pattern_inputs
from amos_gym.robots import get_robot
from evolve.space import SearchSpace

NEW_GROUPS = ("reflex", "bjc")
PAPER = ParameterSet(specs=[p for p in default_parameters() if p.group not in NEW_GROUPS])


def _rows(rng: np.random.Generator, batch: int) -> np.ndarray:
    """Random paper parameter rows inside the bounds (the paper's table only)."""
    lo, hi = PAPER.bounds()
    return lo + (hi - lo) * rng.uniform(0.3, 0.7, (batch, len(PAPER)))


def _full(paper_rows: np.ndarray) -> np.ndarray:
    """The same rows over today's ParameterSet (the new groups at their defaults)."""
    ps = ParameterSet()
    out = np.repeat(ps.values[None], len(paper_rows), axis=0)
    out[:, [ps.names.index(n) for n in PAPER.names]] = paper_rows
    return out


@pytest.mark.parametrize("legs", [6, 8])
@pytest.mark.parametrize("sensor_driven", [False, True])
def test_reflexes_off_builds_the_paper_network(legs, sensor_driven):
    plain, motors = build_network(legs, sensor_driven)
    for off in (False, "off"):
        net, m = build_network(legs, sensor_driven, reflexes=off)
        assert net.to_dict() == plain.to_dict() and m == motors
    assert not {p.split(".")[0] for p in plain.params_used()} & set(NEW_GROUPS)


@pytest.mark.parametrize("legs", [6, 8])
@pytest.mark.parametrize("shared", [True, False])
def test_reflexes_off_controllers_are_bit_identical_to_the_paper_network(legs, shared):
    """Long random runs of both controllers (reflexes=False, today's ParameterSet) equal the
    paper's network compiled against the paper's table alone, bit for bit."""
    rng = np.random.default_rng(legs + 10 * shared)
    batch, steps = 4, 400
    paper = _rows(rng, batch)
    paper = paper[:1] if shared else paper
    params = ParameterSet().from_vector(_full(paper)[0]) if shared else _full(paper)
    pats = list(PATTERNS)
    loc = LocomotionController(legs, params=params, batch=batch, pattern=None, reflexes=False)
    sd = SensorDrivenController(legs, params=params, batch=batch, reflexes=False)
    refs = []
    for sensor_driven in (False, True):
        net, motors = build_network(legs, sensor_driven)
        compiled = net.compile(PAPER.names, motors)
        refs.append((NetworkRunner(compiled, paper[0] if shared else paper, batch), compiled))
    for t in range(steps):
        if t % 40 == 0:
            names = [pats[(t // 40 + i) % len(pats)] for i in range(batch)]
            mod = rng.uniform(0.0, 1.0, batch)
            loc.set_pattern(names)
            loc.set_modulation(mod)
            u = np.zeros((batch, refs[0][1].n_inputs))
            ix = refs[0][1].index
            u[:, [ix[f"I{k}"] for k in range(1, 6)]] = [pattern_inputs(n) for n in names]
            u[:, ix["NP2"]] = mod
        sensors = rng.uniform(0.0, 1.0, (batch, 8)) ** 3
        got = (loc.step(), sd.step(sensors))
        want = (
            refs[0][0].step(u)[:, refs[0][1].output_index],
            refs[1][0].step(sensors)[:, refs[1][1].output_index],
        )
        for g, w in zip(got, want, strict=True):
            assert g.tobytes() == np.ascontiguousarray(w).tobytes()


def test_policies_default_behaviour_is_unchanged():
    robot = get_robot("wd06")
    obs = np.random.default_rng(0).uniform(0, 1, (3, 40))
    for policy, ctrl, step in (
        (LocomotionPolicy("wd06"), LocomotionController(6, batch=3), lambda c, o: c.step()),
        (
            SensorDrivenPolicy("wd06"),
            SensorDrivenController(6, batch=3),
            lambda c, o: c.step(np.clip(o[:, SensorDrivenPolicy("wd06")._sensor_idx], 0, 1)),
        ),
    ):
        for _ in range(50):
            a, _ = policy.predict(obs)
            assert a.tobytes() == step(ctrl, obs).tobytes()
    assert len(default_observation_structure(robot)) == 4


def test_policies_with_reflexes_read_the_contacts_and_front_ir_from_the_observation():
    robot = get_robot("wd06")
    st = default_observation_structure(robot)
    rng = np.random.default_rng(1)
    obs = rng.uniform(0, 0.3, (2, st["ud"].stop + 5))
    policy = LocomotionPolicy("wd06", reflexes="all")
    ctrl = LocomotionController(6, batch=2, reflexes="all")
    fc, ir = st["foot_contacts"], st["ir"]
    front = [ir.start + robot.ir_names.index(n) for n in ("FR", "FL")]
    for _ in range(20):
        a, _ = policy.predict(obs)
        b = ctrl.step(contacts=obs[:, fc], front_ir=obs[:, front])
        assert a.shape == (2, 19) and a.tobytes() == b.tobytes()  # the action ends with BJ
    sd = SensorDrivenPolicy("wd06", reflexes="legs")
    assert sd.predict(obs[0])[0].shape == (18,)
    with pytest.raises(ValueError, match="'foot_contacts'"):
        LocomotionPolicy("wd06", reflexes=True, observation_structure={"ir": ir, "ud": st["ud"]})
    with pytest.raises(ValueError, match="'ir'"):
        LocomotionPolicy("wd06", reflexes="backbone", observation_structure={"foot_contacts": fc})
    with pytest.raises(ValueError, match="AMOS-WD08"):
        LocomotionPolicy("wd08", reflexes="all")


def test_the_reflex_and_bjc_groups_are_searchable_and_only_on_request():
    ps = ParameterSet()
    assert ps.groups[-2:] == NEW_GROUPS
    for group in NEW_GROUPS:
        x = ps.to_vector([group])
        lo, hi = ps.bounds([group])
        assert len(x) > 0 and np.all((lo <= x) & (x <= hi))
        y = lo + 0.25 * (hi - lo)
        other = ps.from_vector(y, [group])
        np.testing.assert_array_equal(other.to_vector([group]), y)
        np.testing.assert_array_equal(
            other.to_vector(["cpg", "motor"]), ps.to_vector(["cpg", "motor"])
        )
    space = SearchSpace(["reflex", "bjc"])
    assert space.dim == len(ps.names_of(NEW_GROUPS))
    assert all(n.split(".")[0] in NEW_GROUPS for n in space.names)
    # the default search (cpg) and the configs' groups never reach them
    assert not any(n.split(".")[0] in NEW_GROUPS for n in SearchSpace(["cpg", "motor"]).names)
    # a params-v1 file from before the new groups loads, the new ones at their defaults
    old = {n: v for n, v in ps.to_dict().items() if n.split(".")[0] not in NEW_GROUPS}
    np.testing.assert_array_equal(ParameterSet.from_named(old, "old file").values, ps.values)
