"""amos-gym: the sensor-driven neural control of AMOS-WD06 and AMOS-WD08 in MuJoCo.

Importing the package selects headless EGL rendering when there is no display and
``MUJOCO_GL`` is unset, and registers the Gymnasium environments (see ``amos_gym.envs``).
Without Gymnasium (or MuJoCo) installed the registration is skipped, so that the NumPy-only
parts (``amos_gym.contract``, ``amos_gym.neural``, ``amos_gym.robots``) still import.
"""

import os as _os

__version__ = "0.1.0"


def _headless_default() -> None:
    """Without a display and with ``MUJOCO_GL`` unset, render headless through EGL."""
    if (
        "MUJOCO_GL" in _os.environ
        or _os.environ.get("DISPLAY")
        or _os.environ.get("WAYLAND_DISPLAY")
    ):
        return
    _os.environ["MUJOCO_GL"] = "egl"
    _os.environ.setdefault("PYOPENGL_PLATFORM", "egl")


_headless_default()

try:
    from amos_gym.envs import register_envs
except ModuleNotFoundError as e:  # only a missing simulator stack is tolerated
    if e.name not in ("gymnasium", "mujoco"):
        raise
else:
    register_envs()
