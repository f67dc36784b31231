# The benchmark suite: the paper's hand-set controller against controllers evolved with CMA-ES
# and ENS3 and against SB3 PPO, SAC and residual PPO, on the same tasks, held-out seeds, arenas
# and terrains, with the field's budgets, plus the robustness grid and a randomized condition.
#   amos bench configs/bench.yaml --out docs/benchmark/full      (profile full: hours, resumable)
#   amos bench configs/bench_quick.yaml --out runs/bench_quick   (profile quick: minutes)
#   amos bench --resume docs/benchmark/full                      (continue a stopped run)
# Wall time of the full profile, estimated before it started from the env steps per CPU second
# that `python benchmarks/bench_rates.py configs/bench.yaml` measured for every contender and
# task (20k-step runs; 2026-12-18, on the 2-vCPU AMD EPYC VM while other jobs shared it, so an
# upper bound): training 15.0 core-hours (PPO 620-920 steps/s, residual PPO 820-970, CMA-ES
# 1,500-2,150, ENS3 1,070-2,140, SAC at one update per step 80) and held-out evaluation 2.3,
# 118 jobs: about 17 core-hours, 8.6 hours on 2 workers. It runs over several sessions with
# --resume; each finished job's eval record is committed as it completes.
name: bench
profile: full
workers: 2
budget: 300000          # env steps per training run unless the contender says otherwise
snapshots: [100000, 300000, 1000000]   # every run keeps (and is evaluated at) these points
checkpoint_every: 50000
train_seeds: [0, 1, 2, 3, 4]
# Held-out episodes: seeds 10000.. (training env seeds are 1e6 * (seed + 1) + i), obstacle arenas
# 20000.., rough terrains from the eval split; walking starts at a heading and position drawn
# from the episode seed, and every controller's CPG at a phase drawn from it.
evaluation: {episodes: 10, seed: 10000, arena_seed: 20000, start: true, position: 0.5, phases: true}
conditions:
  sensor_noise: [0.0, 0.05, 0.1]
  servo_latency: [1, 2]
  floor_friction: [0.6, 1.4]
  trunk_mass_scale: [0.85, 1.15]
# Per held-out episode: friction, masses and servo strength drawn from these ranges (the
# "default" preset's, docs/randomization.md); no contender trains with randomization.
randomized:
  friction: [0.5, 1.25]
  trunk_mass: [0.8, 1.2]
  leg_mass: [0.8, 1.2]
  servo_gain: [0.8, 1.2]
  servo_force: [0.8, 1.2]
tasks:
  wd06_walk:
    env_id: AmosWD06-v1
    seconds: 10.0
    controller: forward
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
    paper: {speed: 0.065}   # normal walking speed of AMOS-WD06 (6.5 cm/s)
  wd08_walk:
    env_id: AmosWD08-v1
    seconds: 10.0
    controller: forward
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
  wd06_obstacles:
    env_id: AmosWD06Obstacles-v0
    seconds: 60.0          # training episodes: long enough for late deadlocks to show
    eval_seconds: 120.0
    controller: sensor
    env_kwargs: {sensor_noise: 0.05}
    evolve:
      params: [np3, np4]
      empty: [np3, np4]
      empty_outputs: rest  # ENS3 starts from a network that walks: NP3/NP4 hold their rest outputs
      frozen: [inputs, sensors, cpg, psn, vrn, motor, np1, np2]
      seeds: 2
  # Rough terrain (random blocks) at the height where the terrain sweep (docs/terrain.md) found
  # the paper's controller challenged but not hopeless: WD06 at 2 cm progresses 3.3 cm/s of its
  # 7.4 on flat ground (3/8 episodes off the lane), WD08 at 4 cm 3.2 of its 5.2 (3/8); one cm
  # higher the WD06 gait is stuck most of an episode, one cm lower WD08 is not challenged.
  wd06_rough:
    env_id: AmosWD06Rough-v0
    seconds: 40.0
    controller: forward
    env_kwargs: {terrain: blocks, terrain_height: 0.02, sensor_noise: 0.05}
    eval_kwargs: {terrain_split: eval}
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
  wd08_rough:
    env_id: AmosWD08Rough-v0
    seconds: 40.0
    controller: forward
    env_kwargs: {terrain: blocks, terrain_height: 0.04, sensor_noise: 0.05}
    eval_kwargs: {terrain_split: eval}
    evolve: {params: [cpg, motor], frozen: [inputs, sensors, psn, vrn, np1, np2, np3, np4]}
contenders:
  stand: {kind: stand}      # the start posture held: normalised score 0
  paper: {kind: paper}      # the paper's controller at nominal: normalised score 1
  paper_np4_bias: {kind: paper, preset: np4_bias, tasks: [wd06_obstacles]}
  paper_reflexes: {kind: paper, reflexes: legs, tasks: [wd06_rough, wd08_rough]}
  cmaes:
    kind: cmaes
    popsize: 8
    sigma0: 0.15
    budget: {wd06_walk: 1000000, wd06_obstacles: 1000000, wd06_rough: 1000000}
  ens3: {kind: ens3, popsize: 8}
  ppo:
    kind: ppo
    hyperparams: rl/ppo.yml
    budget: {wd06_walk: 1000000, wd06_obstacles: 1000000, wd06_rough: 1000000}
  residual_ppo: {kind: residual, hyperparams: rl/residual_ppo.yml}
  sac: {kind: sac, hyperparams: rl/sac.yml, tasks: [wd06_walk], budget: 100000}
profiles:
  quick:
    budget: 4096
    snapshots: [2048]
    checkpoint_every: 2048
    train_seeds: [0, 1]
    evaluation: {episodes: 4}
    conditions: {sensor_noise: [0.1]}
    tasks:
      wd06_obstacles: {seconds: 10.0, eval_seconds: 20.0}
      wd06_rough: {seconds: 10.0}
      wd08_rough: {seconds: 10.0}
    contenders:
      cmaes: {budget: 4096}
      ppo: {budget: 4096}
      sac: {budget: 2048, override: {learning_starts: 512}}
