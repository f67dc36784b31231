"""The benchmark suite: the paper's hand-set controller against evolved controllers and
reinforcement learning, on the same tasks, held-out seeds and evaluation code.

- :mod:`.config`: benchmark configs (``configs/bench.yaml``) and their profiles (pydantic models
  on :mod:`amos_gym.config`);
- :mod:`.zoo`: SB3 hyperparameters in the RL Zoo's YAML format (``configs/rl/``);
- :mod:`.residual`: a learned, bounded correction on top of the neural controller;
- :mod:`.agents`: resumable SB3 training and trained agents as batched policies;
- :mod:`.conditions`: the robustness grid (noise, latency, friction, trunk mass);
- :mod:`.suite`: the jobs (train, then evaluate through :mod:`amos_gym.rollout`);
- :mod:`.stats`: normalised scores, IQM with bootstrap CIs, profiles and the probability of
  improvement (``rliable``);
- :mod:`.report`: the results folder (tables, findings, figures, JSON);
- :mod:`.doc`: ``docs/benchmark.md`` from a results folder.

Layers: the benchmark sits above evolution. :mod:`.suite` trains the evolution contenders
through :func:`evolve.api.evolve` (a validated :mod:`evolve.config` object in, an
``EvolveResult`` out), so imports flow one way, ``amos_gym.bench`` -> ``evolve`` -> the core
(``amos_gym.neural``, ``robots``, ``envs``, ``control``, ``rollout``), which never imports
``evolve`` or ``amos_gym.bench`` (``tests/test_layers.py``).

Run it with ``amos bench configs/bench_quick.yaml`` (``amos_gym.commands.bench``); Ctrl-C stops
it with the command that resumes it (``amos bench --resume DIR``).
"""
