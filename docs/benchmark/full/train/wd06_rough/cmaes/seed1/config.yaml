name: wd06_rough_cmaes_seed1
seed: 1
generations: null
budget: 1000000
snapshots:
- 100000
- 300000
task:
  env_id: AmosWD06Rough-v0
  seconds: 40.0
  controller: forward
  objective: episode_return
  env_kwargs:
    terrain: blocks
    terrain_height: 0.02
    sensor_noise: 0.05
  reflexes: false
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
  empty_outputs: zero
strategy:
  name: cmaes
  popsize: 8
  sigma0: 0.15
  restarts: null
  max_restarts: 4
evaluation:
  seeds:
  - 2000000
  - 2000001
  heldout_seeds:
  - 2000002
  threads: 1
  chunk_size: 8
backend:
  name: serial
  workers: 1
  address: null
  retries: 2
