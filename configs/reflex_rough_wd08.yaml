# Reflex weights for rough terrain, AMOS-WD08: CMA-ES over the leg reflexes (group reflex; WD08
# has no backbone joint) of the forward gait with reflexes "legs" (searching and elevation), from
# the hand-set values, on training terrains (terrain_split: train, a mixed track:
# 2 cm blocks or steps, 10 deg slopes, one obstacle of 0.2 leg lengths), sensor noise 0.05.
# Fitness: final trunk x (m) minus 0.5 per fall. Report: the "evolved" rows of docs/terrain.md
# (python -m amos_gym.experiments.terrain --out docs/terrain reads evolve_wd08/best.json).
# amos evolve configs/reflex_rough_wd08.yaml --out docs/terrain/evolve_wd08
# Budget: 80 generations x 12 candidates x 4 seeds x 20 s (1.92M env steps of training episodes, 500 per 20 s episode, plus the held-out checks); measured 6.6-7.6 s
# per generation (process backend, 2 workers, 2 cores, a 2-generation smoke run): about 9-10 min.
name: reflex_rough_wd08
seed: 0
generations: 80
task:
  env_id: AmosWD08Rough-v0
  seconds: 20.0
  controller: forward
  reflexes: legs
  objective: {x_position: 1.0, fell: -0.5}
  env_kwargs:
    terrain: mixed
    terrain_height: 0.02
    slope_angle: 10.0
    obstacle_height: 0.2
    terrain_split: train
    sensor_noise: 0.05
search:
  params: [reflex]
  start: paper
strategy:
  name: cmaes
  popsize: 12
  sigma0: 0.15
evaluation:
  seeds: [0, 1, 2, 3]
  heldout_seeds: [1000, 1001]
  chunk_size: 6
backend:
  name: process
  workers: 2
