name: speed_wd06
seed: 0
generations: 15
task:
  env_id: AmosWD06-v0
  seconds: 10.0
  controller: forward
  objective: forward_velocity
  env_kwargs: {}
search:
  params:
  - cpg
  - motor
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
