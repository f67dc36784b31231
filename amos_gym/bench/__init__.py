"""The benchmark suite: the paper's hand-set controller against evolved controllers and
reinforcement learning, on the same tasks, held-out seeds and evaluation code.

- :mod:`.config`: benchmark configs (``configs/bench.yaml``) and their profiles;
- :mod:`.zoo`: SB3 hyperparameters in the RL Zoo's YAML format (``configs/rl/``);
- :mod:`.residual`: a learned, bounded correction on top of the neural controller;
- :mod:`.agents`: resumable SB3 training and trained agents as batched policies;
- :mod:`.conditions`: the robustness grid (noise, latency, friction, trunk mass);
- :mod:`.suite`: the jobs (train, then evaluate through :mod:`amos_gym.rollout`);
- :mod:`.report`: the results folder (table, plots, JSON).

Run it with ``amos bench configs/bench_quick.yaml`` (``amos_gym.commands.bench``).
"""
