# SB3 PPO hyperparameters for the amos-gym benchmark, in the RL Zoo's format:
#   python -m rl_zoo3.train --algo ppo --env AmosWD06-v0 --gym-packages amos_gym \
#     --conf-file configs/rl/ppo.yml
# `amos bench` reads the same sections and replaces n_timesteps by its profile's budget.
# The settings are the zoo's MuJoCo-style PPO (normalised observations, 2048 steps per update
# over 4 envs, 10 epochs), untuned for these robots.
AmosWD06-v0: &walk
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_envs: 4
  normalize: true
  n_steps: 512
  batch_size: 64
  gamma: 0.99
  gae_lambda: 0.95
  n_epochs: 10
  ent_coef: 0.0
  learning_rate: !!float 3e-4
  clip_range: 0.2
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
AmosWD08-v0: *walk
AmosWD06Obstacles-v0: *walk
