# Experiment 2 (obstacle avoidance under noise), weights: CMA-ES on the NP3 and NP4 weights of
# AMOS-WD06 in the obstacle arenas, IR noise sigma 0.05 on every reading. Report:
# python -m evolve.report --out docs/evolution.md.
# amos evolve configs/obstacles_cmaes.yaml --out docs/evolution/obstacles_cmaes
name: obstacles_cmaes
seed: 0
generations: 30
task:
  env_id: AmosWD06Obstacles-v0
  seconds: 30.0
  controller: sensor
  objective: {ground_covered: 1.0, stuck_time: -0.01, collision_events: -0.02}
  env_kwargs: {sensor_noise: 0.05}
search:
  params: [np3, np4]
  start: paper
strategy:
  name: cmaes
  popsize: 8
  sigma0: 0.2
evaluation:
  seeds: [0, 1, 2, 3]
  heldout_seeds: [500, 501]
  chunk_size: 4
backend:
  name: process
  workers: 2
