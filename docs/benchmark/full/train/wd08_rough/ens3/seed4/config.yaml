name: wd08_rough_ens3_seed4
seed: 4
generations: null
budget: 300000
snapshots:
- 100000
task:
  env_id: AmosWD08Rough-v0
  seconds: 40.0
  controller: sensor
  objective: episode_return
  env_kwargs:
    terrain: blocks
    terrain_height: 0.04
    sensor_noise: 0.05
  reflexes: false
search:
  params:
  - cpg
  start: paper
  frozen:
  - inputs
  - sensors
  - psn
  - vrn
  - np1
  - np2
  - np3
  - np4
  empty: []
  empty_outputs: rest
strategy:
  name: ens3
  popsize: 8
  selection_pressure: 1.5
  elite: 1
  reevaluate_elite: false
  p_insert_neuron: 0.05
  p_split: 0.5
  p_delete_neuron: 0.05
  p_insert_synapse: 0.2
  p_delete_synapse: 0.1
  p_weight: 0.2
  p_bias: 0.2
  sigma: 0.3
  init_std: 1.0
  w_max: 10.0
  max_hidden: 20
  max_synapses: 200
  neuron_cost: 0.01
  synapse_cost: 0.001
  transfers:
  - tanh
  module: null
  self_connections: true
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
