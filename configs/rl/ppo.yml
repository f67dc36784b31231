# SB3 PPO hyperparameters for the amos-gym benchmark, in the RL Zoo's format:
#   python -m rl_zoo3.train --algo ppo --env AmosWD06-v1 --gym-packages amos_gym \
#     --conf-file configs/rl/ppo.yml
# `amos bench` reads the same sections and replaces n_timesteps by the job's budget.
# The settings are the zoo's MuJoCo-style PPO (normalised observations, 2048 steps per update,
# 10 epochs of minibatches of 64), untuned for these robots (no hyperparameter search for any
# contender). The 2048 steps come from 16 rows of the batched env x 128 steps (the rows of one
# process step at once, amos_gym.envs.sb3): 1.65x the env steps/s of 4 x 512 on one core.
AmosWD06-v1: &walk
  n_timesteps: !!float 1e6
  policy: MlpPolicy
  n_envs: 16
  normalize: true
  n_steps: 128
  batch_size: 64
  gamma: 0.99
  gae_lambda: 0.95
  n_epochs: 10
  ent_coef: 0.0
  learning_rate: !!float 3e-4
  clip_range: 0.2
  policy_kwargs: "dict(log_std_init=-1.0, net_arch=dict(pi=[64, 64], vf=[64, 64]))"
AmosWD08-v1: *walk
AmosWD06Obstacles-v0: *walk
AmosWD06Rough-v0: *walk
AmosWD08Rough-v0: *walk
