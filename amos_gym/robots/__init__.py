"""Robot descriptions of AMOS-WD06 and AMOS-WD08: legs, joints, motors, sensors, mappings.

Pure Python and NumPy; the leg layout and the IR names are in :mod:`amos_gym.contract`, the
MuJoCo models are ``assets/amos_wd06.xml`` and ``assets/amos_wd08.xml`` (see
``assets/README.md``).
"""

from amos_gym.robots.spec import (
    JOINT_KINDS,
    ROBOTS,
    WD06,
    WD08,
    LegSpec,
    RobotSpec,
    asset_path,
    get_robot,
    make_leg,
    reflex_posture,
    ud_signal,
)

__all__ = [
    "JOINT_KINDS",
    "ROBOTS",
    "WD06",
    "WD08",
    "LegSpec",
    "RobotSpec",
    "asset_path",
    "get_robot",
    "make_leg",
    "reflex_posture",
    "ud_signal",
]
