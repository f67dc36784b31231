# SB3 SAC hyperparameters for the amos-gym benchmark, in the RL Zoo's format (see ppo.yml).
# One gradient step per env step, as in the SAC paper: 4 rows of the batched env, train_freq 1
# (one step of the 4 rows) and gradient_steps 4. About 60 env steps/s on one core here, so the
# benchmark gives SAC 100k steps on WD06 walking only (its budget and ratio are in the tables).
AmosWD06-v1: &walk
  n_timesteps: !!float 1e5
  policy: MlpPolicy
  n_envs: 4
  learning_starts: 5000
  buffer_size: 100000     # every transition of a 100k run
  batch_size: 256
  train_freq: 1
  gradient_steps: 4
  learning_rate: !!float 3e-4
  gamma: 0.99
  tau: 0.005
  policy_kwargs: "dict(net_arch=[256, 256])"
AmosWD08-v1: *walk
AmosWD06Obstacles-v0: *walk
AmosWD06Rough-v0: *walk
AmosWD08Rough-v0: *walk
