"""The evaluation floor: one episode loop, metrics of its traces, and the batched evaluator.

- :func:`run_episode` runs a policy in one env and returns a :class:`Trace`, recorded by the one
  :class:`Recorder` (of 1 or R rows, from what reset and step return);
- :mod:`amos_gym.rollout.metrics` holds the metrics, pure functions of a Trace;
- :func:`evaluate` steps a whole population over several seeds at once (:class:`Task`,
  :class:`Evaluation`), with the same numbers as :func:`run_episode`; :func:`evaluate_policy`
  does the same for one policy of any kind (SB3 models, residual policies).
"""

from amos_gym.rollout.episode import run_episode
from amos_gym.rollout.evaluate import Evaluation, Task, evaluate, evaluate_policy
from amos_gym.rollout.recorder import Recorder
from amos_gym.rollout.trace import Trace

__all__ = [
    "Evaluation",
    "Recorder",
    "Task",
    "Trace",
    "evaluate",
    "evaluate_policy",
    "run_episode",
]
