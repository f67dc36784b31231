name: wd06_obstacles_cmaes_seed4
seed: 4
generations: null
budget: 1000000
snapshots:
- 100000
- 300000
task:
  env_id: AmosWD06Obstacles-v0
  seconds: 60.0
  controller: sensor
  objective: episode_return
  env_kwargs:
    sensor_noise: 0.05
  reflexes: false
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
  empty_outputs: zero
strategy:
  name: cmaes
  popsize: 8
  sigma0: 0.15
  restarts: null
  max_restarts: 4
evaluation:
  seeds:
  - 5000000
  - 5000001
  heldout_seeds:
  - 5000002
  threads: 1
  chunk_size: 8
backend:
  name: serial
  workers: 1
  address: null
  retries: 2
