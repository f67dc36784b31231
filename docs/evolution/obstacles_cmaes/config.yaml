name: obstacles_cmaes
seed: 0
generations: 30
task:
  env_id: AmosWD06Obstacles-v0
  seconds: 30.0
  controller: sensor
  objective:
    ground_covered: 1.0
    stuck_time: -0.01
    collision_events: -0.02
  env_kwargs:
    sensor_noise: 0.05
search:
  params:
  - np3
  - np4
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
  popsize: 8
  sigma0: 0.2
  restarts: null
  max_restarts: 4
evaluation:
  seeds:
  - 0
  - 1
  - 2
  - 3
  heldout_seeds:
  - 500
  - 501
  threads: 1
  chunk_size: 4
backend:
  name: process
  workers: 2
  address: null
  retries: 2
