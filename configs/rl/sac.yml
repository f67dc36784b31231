# SB3 SAC hyperparameters for the amos-gym benchmark, in the RL Zoo's format (see ppo.yml).
# One gradient step per 4 env steps (4 envs, train_freq 1, gradient_steps 1): SAC's usual
# one-per-step ran 60 env steps/s on one core here, this runs 230 (the budget is in env steps).
AmosWD06-v0: &walk
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_envs: 4
  learning_starts: 5000
  buffer_size: 300000
  batch_size: 256
  train_freq: 1
  gradient_steps: 1
  learning_rate: !!float 3e-4
  gamma: 0.99
  tau: 0.005
  policy_kwargs: "dict(net_arch=[256, 256])"
AmosWD08-v0: *walk
AmosWD06Obstacles-v0: *walk
