name: bench
profile: full
workers: 2
budget: 300000
snapshots:
- 100000
- 300000
- 1000000
checkpoint_every: 50000
train_seeds:
- 0
- 1
- 2
- 3
- 4
evaluation:
  episodes: 10
  seed: 10000
  arena_seed: 20000
  start: true
  position: 0.5
  phases: true
conditions:
  sensor_noise:
  - 0.0
  - 0.05
  - 0.1
  servo_latency:
  - 1
  - 2
  floor_friction:
  - 0.6
  - 1.4
  trunk_mass_scale:
  - 0.85
  - 1.15
randomized:
  friction:
  - 0.5
  - 1.25
  trunk_mass:
  - 0.8
  - 1.2
  leg_mass:
  - 0.8
  - 1.2
  servo_gain:
  - 0.8
  - 1.2
  servo_force:
  - 0.8
  - 1.2
tasks:
  wd06_walk:
    env_id: AmosWD06-v1
    seconds: 10.0
    eval_seconds: 10.0
    controller: forward
    env_kwargs: {}
    eval_kwargs: {}
    evolve:
      params:
      - cpg
      - motor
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
      seeds: 2
    paper:
      speed: 0.065
  wd08_walk:
    env_id: AmosWD08-v1
    seconds: 10.0
    eval_seconds: 10.0
    controller: forward
    env_kwargs: {}
    eval_kwargs: {}
    evolve:
      params:
      - cpg
      - motor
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
      seeds: 2
    paper: {}
  wd06_obstacles:
    env_id: AmosWD06Obstacles-v0
    seconds: 60.0
    eval_seconds: 120.0
    controller: sensor
    env_kwargs:
      sensor_noise: 0.05
    eval_kwargs: {}
    evolve:
      params:
      - np3
      - np4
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
      empty_outputs: rest
      seeds: 2
    paper: {}
  wd06_rough:
    env_id: AmosWD06Rough-v0
    seconds: 40.0
    eval_seconds: 40.0
    controller: forward
    env_kwargs:
      terrain: blocks
      terrain_height: 0.02
      sensor_noise: 0.05
    eval_kwargs:
      terrain_split: eval
    evolve:
      params:
      - cpg
      - motor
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
      seeds: 2
    paper: {}
  wd08_rough:
    env_id: AmosWD08Rough-v0
    seconds: 40.0
    eval_seconds: 40.0
    controller: forward
    env_kwargs:
      terrain: blocks
      terrain_height: 0.04
      sensor_noise: 0.05
    eval_kwargs:
      terrain_split: eval
    evolve:
      params:
      - cpg
      - motor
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
      seeds: 2
    paper: {}
contenders:
  stand:
    kind: stand
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget: null
    budgets:
      wd06_walk: 300000
      wd08_walk: 300000
      wd06_obstacles: 300000
      wd06_rough: 300000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  paper:
    kind: paper
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget: null
    budgets:
      wd06_walk: 300000
      wd08_walk: 300000
      wd06_obstacles: 300000
      wd06_rough: 300000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  paper_np4_bias:
    kind: paper
    tasks:
    - wd06_obstacles
    budget: null
    budgets:
      wd06_obstacles: 300000
    preset: np4_bias
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  paper_reflexes:
    kind: paper
    tasks:
    - wd06_rough
    - wd08_rough
    budget: null
    budgets:
      wd06_rough: 300000
      wd08_rough: 300000
    preset: paper
    reflexes: legs
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  cmaes:
    kind: cmaes
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget:
      wd06_walk: 1000000
      wd06_obstacles: 1000000
      wd06_rough: 1000000
    budgets:
      wd06_walk: 1000000
      wd08_walk: 300000
      wd06_obstacles: 1000000
      wd06_rough: 1000000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  ens3:
    kind: ens3
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget: null
    budgets:
      wd06_walk: 300000
      wd08_walk: 300000
      wd06_obstacles: 300000
      wd06_rough: 300000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: null
    override: {}
  ppo:
    kind: ppo
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget:
      wd06_walk: 1000000
      wd06_obstacles: 1000000
      wd06_rough: 1000000
    budgets:
      wd06_walk: 1000000
      wd08_walk: 300000
      wd06_obstacles: 1000000
      wd06_rough: 1000000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: configs/rl/ppo.yml
    override: {}
  residual_ppo:
    kind: residual
    tasks:
    - wd06_walk
    - wd08_walk
    - wd06_obstacles
    - wd06_rough
    - wd08_rough
    budget: null
    budgets:
      wd06_walk: 300000
      wd08_walk: 300000
      wd06_obstacles: 300000
      wd06_rough: 300000
      wd08_rough: 300000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: configs/rl/residual_ppo.yml
    override: {}
  sac:
    kind: sac
    tasks:
    - wd06_walk
    budget: 100000
    budgets:
      wd06_walk: 100000
    preset: paper
    reflexes: false
    popsize: 8
    sigma0: 0.15
    hyperparams: configs/rl/sac.yml
    override: {}
profiles:
  quick:
    budget: 4096
    snapshots:
    - 2048
    checkpoint_every: 2048
    train_seeds:
    - 0
    - 1
    evaluation:
      episodes: 4
    conditions:
      sensor_noise:
      - 0.1
    tasks:
      wd06_obstacles:
        seconds: 10.0
        eval_seconds: 20.0
      wd06_rough:
        seconds: 10.0
      wd08_rough:
        seconds: 10.0
    contenders:
      cmaes:
        budget: 4096
      ppo:
        budget: 4096
      sac:
        budget: 2048
        override:
          learning_starts: 512
