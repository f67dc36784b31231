# Experiment 3 (one parameter set for both robots): CMA-ES on the CPG and the motor layer, with
# fitness the mean forward velocity of AMOS-WD06 and AMOS-WD08 (the paper's claim that one
# structure serves both). Report: python -m evolve.report --out docs/evolution.md.
# amos evolve configs/both_robots.yaml --out docs/evolution/both_robots
name: both_robots
seed: 0
generations: 15
task:
  env_id: [AmosWD06-v1, AmosWD08-v1]
  seconds: 10.0
  controller: forward
  objective: forward_velocity
search:
  params: [cpg, motor]
  start: paper
strategy:
  name: cmaes
  popsize: 12
  sigma0: 0.15
evaluation:
  seeds: [0, 1]
  heldout_seeds: [1000, 1001]
  chunk_size: 6
backend:
  name: process
  workers: 2
