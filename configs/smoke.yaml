# A tiny run: 4 generations of CMA-ES on the CPG weights of AMOS-WD06 for forward walking.
# amos evolve configs/smoke.yaml --out runs/smoke   (finishes within 60 s on 2 cores)
name: smoke
seed: 0
generations: 4
task:
  env_id: AmosWD06-v1
  seconds: 4.0
  controller: forward
  objective: forward_velocity
search:
  params: [cpg]
  start: paper
strategy:
  name: cmaes
  popsize: 8
  sigma0: 0.15
evaluation:
  seeds: [0]
  heldout_seeds: [1000]
  chunk_size: 4
backend:
  name: process
  workers: 2
