name: obstacles_ens3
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
  - cpg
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
  empty:
  - np3
  - np4
strategy:
  name: ens3
  popsize: 12
  selection_pressure: 1.5
  elite: 1
  reevaluate_elite: false
  p_insert_neuron: 0.2
  p_split: 0.5
  p_delete_neuron: 0.05
  p_insert_synapse: 0.4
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
