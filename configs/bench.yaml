# The benchmark suite: the paper's hand-set controller against controllers evolved with CMA-ES
# and ENS3 and against SB3 PPO, SAC and residual PPO, on the same tasks, held-out seeds and
# arenas, with equal env-step budgets, plus the robustness grid.
#   amos bench configs/bench.yaml --out runs/bench_full          (profile full: hours)
#   amos bench configs/bench_quick.yaml --out runs/bench_quick   (profile quick: minutes)
#   amos bench --resume runs/bench_full                          (continue a stopped run)
name: bench
profile: full
workers: 2
budget: 100000          # env steps per training run (every evolution and RL run)
checkpoint_every: 20000
train_seeds: [0, 1, 2]
evaluation: {episodes: 10, seed: 10000, arena_seed: 20000}
conditions:
  sensor_noise: [0.0, 0.05, 0.1]
  servo_latency: [0, 1, 2]
  floor_friction: [0.6, 1.4]
  trunk_mass_scale: [0.85, 1.15]
tasks:
  wd06_walk:
    env_id: AmosWD06-v0
    seconds: 10.0
    controller: forward
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
    paper: {speed: 0.065}   # normal walking speed of AMOS-WD06 (6.5 cm/s)
  wd08_walk:
    env_id: AmosWD08-v0
    seconds: 10.0
    controller: forward
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
  wd06_obstacles:
    env_id: AmosWD06Obstacles-v0
    seconds: 30.0
    controller: sensor
    env_kwargs: {sensor_noise: 0.05}
    evolve:
      params: [np3, np4]
      empty: [np3, np4]
      frozen: [inputs, sensors, cpg, psn, vrn, motor, np1, np2]
      seeds: 2
contenders:
  paper: {kind: paper}
  paper_np4_bias: {kind: paper, preset: np4_bias, tasks: [wd06_obstacles]}
  cmaes: {kind: cmaes, popsize: 8, sigma0: 0.15}
  ens3: {kind: ens3, popsize: 8}
  ppo: {kind: ppo, hyperparams: rl/ppo.yml}
  sac: {kind: sac, hyperparams: rl/sac.yml}
  residual_ppo: {kind: residual, hyperparams: rl/residual_ppo.yml}
profiles:
  quick:
    budget: 4096
    checkpoint_every: 2048
    evaluation: {episodes: 10}
    conditions: {sensor_noise: [0.1], servo_latency: [2]}
    tasks:
      wd06_obstacles: {seconds: 10.0}
    contenders:
      sac: {override: {learning_starts: 1024}}
