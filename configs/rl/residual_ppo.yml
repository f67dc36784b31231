# Residual PPO: SB3 PPO on top of the paper's neural controller, in the RL Zoo's format (see
# ppo.yml). The action is the controller's motor output plus a learned correction bounded by
# `scale` (amos_gym.bench.residual); the policy observes the env's observation and the
# controller's output. Same PPO settings as ppo.yml.
AmosWD06-v1: &walk
  n_timesteps: !!float 3e5
  policy: MlpPolicy
  n_envs: 16
  normalize: true
  env_wrapper:
    - amos_gym.bench.residual.ResidualWrapper: {controller: forward, scale: 0.3}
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
AmosWD06Rough-v0: *walk
AmosWD08Rough-v0: *walk
AmosWD06Obstacles-v0:
  <<: *walk
  env_wrapper:
    - amos_gym.bench.residual.ResidualWrapper: {controller: sensor, scale: 0.3}
