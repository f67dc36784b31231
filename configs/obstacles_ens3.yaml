# Experiment 2 (obstacle avoidance under noise), structure: ENS3 grows the preprocessing NP3 and
# NP4 of AMOS-WD06 from empty modules (only their outputs NP3, NP3.R2, NP4.o1, NP4.o2 kept, as
# the routing of Fig. 28 reads them), the rest of the network frozen, IR noise sigma 0.05.
# Report: python -m evolve.report --out docs/evolution.md.
# amos evolve configs/obstacles_ens3.yaml --out docs/evolution/obstacles_ens3
name: obstacles_ens3
seed: 0
generations: 30
task:
  env_id: AmosWD06Obstacles-v0
  seconds: 30.0
  controller: sensor
  objective: {ground_covered: 1.0, stuck_time: -0.01, collision_events: -0.02}
  env_kwargs: {sensor_noise: 0.05}
search:
  empty: [np3, np4]
  frozen: [inputs, sensors, cpg, psn, vrn, motor, np1, np2]
strategy:
  name: ens3
  popsize: 12
  neuron_cost: 0.01
  synapse_cost: 0.001
  p_insert_neuron: 0.2
  p_insert_synapse: 0.4
evaluation:
  seeds: [0, 1, 2, 3]
  heldout_seeds: [500, 501]
  chunk_size: 4
backend:
  name: process
  workers: 2
