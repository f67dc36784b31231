"""amos-gym: the sensor-driven neural control of AMOS-WD06 and AMOS-WD08 in MuJoCo.

Importing the package registers the Gymnasium environments (see ``amos_gym.envs``). Without
Gymnasium (or MuJoCo) installed that step is skipped, so that the NumPy-only parts
(``amos_gym.contract``, ``amos_gym.neural``, ``amos_gym.robots``) still import.
"""

__version__ = "0.1.0"

try:
    from amos_gym.envs import register_envs
except ModuleNotFoundError as e:  # only a missing simulator stack is tolerated
    if e.name not in ("gymnasium", "mujoco"):
        raise
else:
    register_envs()
