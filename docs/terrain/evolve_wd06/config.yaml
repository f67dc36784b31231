name: reflex_rough_wd06
seed: 0
generations: 80
task:
  env_id: AmosWD06Rough-v0
  seconds: 20.0
  controller: forward
  objective:
    x_position: 1.0
    fell: -0.5
  env_kwargs:
    drive_backbone: true
    terrain: mixed
    terrain_height: 0.02
    slope_angle: 10.0
    obstacle_height: 0.2
    terrain_split: train
    sensor_noise: 0.05
  reflexes: all
search:
  params:
  - reflex
  - bjc
  start: paper
  frozen:
  - inputs
  - sensors
  - cpg
  - psn
  - vrn
  - motor
  - np1
  - np2
  empty: []
strategy:
  name: cmaes
  popsize: 12
  sigma0: 0.15
  restarts: null
  max_restarts: 4
evaluation:
  seeds:
  - 0
  - 1
  - 2
  - 3
  heldout_seeds:
  - 1000
  - 1001
  threads: 1
  chunk_size: 6
backend:
  name: process
  workers: 2
  address: null
  retries: 2
