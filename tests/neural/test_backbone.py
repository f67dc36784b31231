"""The reactive backbone-joint control (BJC) at the network level."""

from __future__ import annotations

import numpy as np
import pytest

from amos_gym.neural import LocomotionController, SensorDrivenController, build_network
from amos_gym.neural.backbone import add_backbone_control

GROUND = np.full(6, 1.0 / 6.0)
FRONT_OFF = GROUND.copy()
FRONT_OFF[[0, 3]] = 0.0  # R1 and L1 hang free (legs in the order R1, R2, R3, L1, L2, L3)


def _bj(ctrl: LocomotionController, steps: int, contacts: np.ndarray, ir: float) -> np.ndarray:
    return np.array(
        [ctrl.step(contacts=contacts, front_ir=np.full(2, ir))[0, -1] for _ in range(steps)]
    )


def test_an_obstacle_bends_the_front_up_and_free_front_feet_after_it_bend_it_down():
    ctrl = LocomotionController(6, reflexes="backbone")
    assert ctrl.motor_names[-1] == "BJ" and ctrl.n_motors == 19
    quiet = _bj(ctrl, 40, GROUND, 0.0)
    assert np.abs(quiet).max() < 0.01  # nothing ahead, feet down: straight
    up = _bj(ctrl, 50, GROUND, 0.95)
    assert up[-1] > 0.5 and np.all(np.diff(up[5:]) >= 0)  # bends up while the IR sees it
    down = _bj(ctrl, 400, FRONT_OFF, 0.0)  # front legs on top: their feet lose contact
    assert down[0] > 0.5
    assert down[-1] < -0.3  # bent down
    assert np.argmax(down < 0) > 0  # first back through neutral, then down


def test_feet_down_after_the_obstacle_bring_the_backbone_back_to_straight():
    ctrl = LocomotionController(6, reflexes="backbone")
    _bj(ctrl, 50, GROUND, 0.95)
    after = _bj(ctrl, 400, GROUND, 0.0)
    assert after.max() > 0.5 and abs(after[-1]) < 0.05 and after.min() > -0.05


def test_the_sensor_driven_network_reads_the_front_ir_from_its_sensors():
    ctrl = SensorDrivenController(6, reflexes="all")
    assert "IR_FR" in ctrl.compiled.input_names and ctrl.motor_names[-1] == "BJ"
    sensors = np.zeros(8)
    sensors[[4, 5]] = 0.95  # IR_FR, IR_FL
    out = [ctrl.step(sensors, contacts=GROUND)[0, -1] for _ in range(30)]
    assert out[-1] > 0.5


def test_the_locomotion_backbone_needs_the_front_ir():
    ctrl = LocomotionController(6, reflexes="all", batch=3)
    with pytest.raises(ValueError, match="front IR"):
        ctrl.step(contacts=GROUND)
    with pytest.raises(ValueError, match=r"shape \(2,\) or \(3, 2\)"):
        ctrl.step(contacts=GROUND, front_ir=np.zeros(3))
    assert ctrl.step(contacts=GROUND, front_ir=np.zeros((3, 2))).shape == (3, 19)
    with pytest.raises(ValueError, match="backbone"):
        LocomotionController(6, reflexes="legs").step(contacts=GROUND, front_ir=np.zeros(2))


@pytest.mark.parametrize("reflexes", ["backbone", "all"])
def test_wd08_has_no_backbone_joint(reflexes):
    with pytest.raises(ValueError, match="AMOS-WD08"):
        build_network(8, reflexes=reflexes)
    with pytest.raises(ValueError, match="AMOS-WD08"):
        LocomotionController(8, reflexes=reflexes)
    with pytest.raises(ValueError, match="AMOS-WD08"):
        add_backbone_control(build_network(8)[0], 8)
