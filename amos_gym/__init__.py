"""amos-gym: the sensor-driven neural control of AMOS-WD06 and AMOS-WD08 in MuJoCo.

Importing the package registers the Gymnasium environments (see ``amos_gym.envs``).
"""

from amos_gym.envs import register_envs

__version__ = "0.1.0"

register_envs()
