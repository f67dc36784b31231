# Experiment 1 (speed): evolve the CPG and the motor layer of AMOS-WD08 for forward walking with
# CMA-ES, from the paper's values. Report: python -m evolve.report --out docs/evolution.md.
# amos evolve configs/speed_wd08.yaml --out docs/evolution/speed_wd08
name: speed_wd08
seed: 0
generations: 15
task:
  env_id: AmosWD08-v1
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
