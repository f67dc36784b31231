"""The benchmark suite: RL Zoo hyperparameters, configs, the residual policy, resumable SB3
training, the robustness conditions and an end-to-end ``amos bench`` on a tiny config."""

from __future__ import annotations

import json
import pickle
import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
import yaml

import amos_gym  # noqa: F401
from amos_gym.bench import agents, zoo
from amos_gym.bench.conditions import NOMINAL, conditions, key
from amos_gym.bench.config import ConfigError, load_config, resolve
from amos_gym.bench.residual import ResidualPolicy, ResidualWrapper
from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.neural import ParameterSet
from amos_gym.rollout import Task, evaluate, evaluate_policy, run_episode
from tests import REPO

RL = REPO / "configs" / "rl"


# ---------------------------------------------------------------------------- zoo files
@pytest.mark.parametrize("name,algo", [("ppo", "ppo"), ("sac", "sac"), ("residual_ppo", "ppo")])
def test_zoo_files_parse_for_every_benchmark_env(name: str, algo: str) -> None:
    cfg = load_config(REPO / "configs" / "bench.yaml")
    for t in cfg["tasks"].values():
        hp = zoo.load(RL / f"{name}.yml", algo, t["env_id"])
        assert hp.policy == "MlpPolicy" and hp.n_envs == (4 if algo == "sac" else 16)
        if algo == "ppo":  # the rollout of the zoo's MuJoCo PPO: 2048 steps per update
            assert hp.n_envs * hp.kwargs["n_steps"] == 2048
        assert "policy_kwargs" in hp.kwargs and isinstance(hp.kwargs["policy_kwargs"], dict)
        # every other key is an argument of the SB3 constructor
        import inspect

        params = inspect.signature(hp.algo_class().__init__).parameters
        assert set(hp.kwargs) <= set(params), set(hp.kwargs) - set(params)
    res = zoo.load(RL / "residual_ppo.yml", "ppo", "AmosWD06Obstacles-v0")
    assert res.wrappers == [
        ("amos_gym.bench.residual.ResidualWrapper", {"controller": "sensor", "scale": 0.3})
    ]


def test_zoo_parse_reads_the_zoo_conventions_and_names_bad_keys() -> None:
    hp = zoo.parse(
        {"n_timesteps": 1e4, "normalize": "dict(norm_obs=True, norm_reward=False)",
         "learning_rate": "lin_1e-3", "policy_kwargs": "dict(net_arch=[8])"},
        "ppo", "AmosWD06-v0",
    )  # fmt: skip
    assert hp.n_timesteps == 10_000 and hp.normalize == {"norm_obs": True, "norm_reward": False}
    assert hp.kwargs["learning_rate"](1.0) == pytest.approx(1e-3)
    assert hp.kwargs["learning_rate"](0.5) == pytest.approx(5e-4)
    assert hp.kwargs["policy_kwargs"] == {"net_arch": [8]}
    with pytest.raises(ValueError, match="n_timesteps is missing"):
        zoo.parse({}, "ppo", "AmosWD06-v0")
    with pytest.raises(ValueError, match="unknown algorithm 'dqn2'"):
        zoo.parse({"n_timesteps": 1}, "dqn2", "AmosWD06-v0")
    with pytest.raises(ValueError, match="policy_kwargs: cannot read"):
        zoo.parse({"n_timesteps": 1, "policy_kwargs": "dict(net_arch=[8]"}, "ppo", "x")
    with pytest.raises(ValueError, match="no section for 'AmosWD08Escape-v0'"):
        zoo.load(RL / "ppo.yml", "ppo", "AmosWD08Escape-v0")
    with pytest.raises(ValueError, match=r"cannot import 'amos_gym\.nope\.Wrapper'"):
        zoo.parse({"n_timesteps": 1, "env_wrapper": "amos_gym.nope.Wrapper"}, "ppo", "x").wrapper()


# ---------------------------------------------------------------------------- configs
def test_bench_configs_profiles_and_errors(tmp_path: Path) -> None:
    quick = load_config(REPO / "configs" / "bench_quick.yaml")
    full = load_config(REPO / "configs" / "bench_quick.yaml", "full")
    assert quick["profile"] == "quick" and full["profile"] == "full"
    assert quick["budget"] < full["budget"]
    assert quick["tasks"]["wd06_obstacles"]["seconds"] < full["tasks"]["wd06_obstacles"]["seconds"]
    assert set(full["conditions"]) == {"sensor_noise", "servo_latency", "floor_friction",
                                       "trunk_mass_scale"}  # fmt: skip
    assert full["tasks"]["wd06_obstacles"]["env_kwargs"] == {"sensor_noise": 0.05}
    assert full["evaluation"]["episodes"] >= 10 and len(full["train_seeds"]) >= 5
    base = yaml.safe_load((REPO / "configs" / "bench.yaml").read_text())
    root = REPO / "configs"
    for patch, msg in [
        ({"evaluation": {"episods": 3}}, "evaluation.episods: unknown key"),
        ({"profile": "medium"}, "profile: must be one of"),
        ({"budget": 0}, "budget: Input should be greater than or equal to 1"),
        ({"budget": 2.5}, "budget: Input should be a valid integer"),
        ({"contenders": {"x": {"kind": "dqn"}}}, "contenders.x.kind: must be one of"),
        ({"contenders": {"x": {"kind": "paper", "tasks": ["moon"]}}}, "unknown task 'moon'"),
        ({"contenders": {"x": {"kind": "ppo", "hyperparams": "rl/none.yml"}}}, "not found"),
        ({"tasks": {"t": {"env_id": "AmosWD09-v0"}}}, "tasks.t.env_id: unknown id"),
        (
            {"tasks": {"t": {"env_id": "AmosWD06-v0", "controler": "x"}}},
            r"tasks.t.controler: unknown key \(valid: env_id, seconds, eval_seconds, controller, ",
        ),
        (
            {"tasks": {"t": {"env_id": "AmosWD06-v0", "env_kwargs": {"sensor_nosie": 0.1}}}},
            r"tasks.t.env_kwargs: AmosWD06-v0 has no argument 'sensor_nosie' \(did you mean "
            r"'sensor_noise'\?\); valid: robot, ",
        ),
        (
            {"profiles": {"full": {"evaluation": {"episods": 3}}}},
            r"profiles.full.evaluation.episods: unknown key \(valid: episodes, seed, arena_seed, ",
        ),
        ({"conditions": {"gravity": [1.0]}}, "unknown argument 'gravity'"),
        (
            {
                "tasks": {
                    "t": {
                        "env_id": "AmosWD06-v0",
                        "env_kwargs": {"randomize": {"leg_mass": [2, 1]}},
                    }
                }
            },
            r"tasks.t.env_kwargs: randomize\['leg_mass'\]: low > high",
        ),
    ]:
        data = json.loads(json.dumps(base))
        for k, v in patch.items():
            if k in ("contenders", "tasks") and isinstance(v, dict):
                data[k] = v if k == "tasks" else {**data[k], **v}
            else:
                data[k] = {**data[k], **v} if isinstance(v, dict) and k in data else v
        if "tasks" in patch:
            data["contenders"] = {"paper": {"kind": "paper"}}
        with pytest.raises(ConfigError, match=msg):
            resolve(data, root)


def test_bench_config_files_base_and_schema(tmp_path: Path) -> None:
    from amos_gym.bench.config import BenchConfig

    (tmp_path / "empty.yaml").write_text("")
    with pytest.raises(ConfigError, match="empty"):
        load_config(tmp_path / "empty.yaml")
    # a base file relative to the file; profiles merge key by key, a grid is replaced whole
    base = REPO / "configs" / "bench.yaml"
    grid = "profiles: {quick: {conditions: {servo_latency: [1]}}}"
    (tmp_path / "mine.yaml").write_text(f"base: {base}\nname: mine\n{grid}\n")
    mine = load_config(tmp_path / "mine.yaml", "quick")
    assert mine["name"] == "mine" and mine["conditions"] == {"servo_latency": [1]}
    assert mine["budget"] == load_config(REPO / "configs" / "bench_quick.yaml")["budget"]
    assert mine["contenders"]["ppo"]["hyperparams"] == "configs/rl/ppo.yml"  # the base's folder
    (tmp_path / "loop.yaml").write_text("base: loop.yaml\n")
    with pytest.raises(ConfigError, match="base configs form a loop"):
        load_config(tmp_path / "loop.yaml")
    schema = BenchConfig.model_json_schema()
    assert {"tasks", "contenders", "profiles", "conditions"} <= set(schema["properties"])
    assert schema["$defs"]["TaskSpec"]["additionalProperties"] is False


# ---------------------------------------------------------------------------- conditions
def test_conditions_change_one_argument_and_merge_duplicates() -> None:
    grid = {"sensor_noise": [0.0, 0.05, 0.1], "servo_latency": [0, 2]}
    c = conditions({"sensor_noise": 0.05}, grid)
    assert list(c) == [NOMINAL, "sensor_noise=0", "sensor_noise=0.05", "sensor_noise=0.1",
                       "servo_latency=0", "servo_latency=2"]  # fmt: skip
    assert c["servo_latency=2"] == {"sensor_noise": 0.05, "servo_latency": 2}
    assert key(c[NOMINAL]) == key(c["sensor_noise=0.05"]) == key(c["servo_latency=0"])
    assert key(c[NOMINAL]) != key(c["sensor_noise=0.1"])


def test_physics_conditions_share_the_nominal_model_with_the_compiled_bits() -> None:
    """``floor_friction`` / ``trunk_mass_scale`` conditions are degenerate ``randomize`` ranges
    (no compile per condition) and give the bits of the compiled variant."""
    from amos_gym.envs.core import _MODELS

    grid = {"floor_friction": [0.6], "trunk_mass_scale": [1.15]}
    c = conditions({"sensor_noise": 0.05}, grid)
    assert c["floor_friction=0.6"] == {"sensor_noise": 0.05, "randomize": {"friction": (0.6, 0.6)}}
    assert c["trunk_mass_scale=1.15"]["randomize"] == {"trunk_mass": (1.15, 1.15)}
    for name, arg in (("floor_friction=0.6", {"floor_friction": 0.6}),
                      ("trunk_mass_scale=1.15", {"trunk_mass_scale": 1.15})):  # fmt: skip
        before = len(_MODELS)
        t = Task("AmosWD06-v0", 2.0, "forward", "episode_return", c[name])
        a = evaluate(t, [ParameterSet()], [3, 4], keep_traces=True)
        assert len(_MODELS) <= before + 1  # at most the nominal model, never the variant
        kw = {"sensor_noise": 0.05, **arg}
        t = Task("AmosWD06-v0", 2.0, "forward", "episode_return", kw)
        b = evaluate(t, [ParameterSet()], [3, 4], keep_traces=True)
        for ta, tb in zip(a.traces[0], b.traces[0], strict=True):
            np.testing.assert_array_equal(ta.position, tb.position)
        for m in a.metrics:
            np.testing.assert_array_equal(a.metrics[m], b.metrics[m], err_msg=m)


def test_robustness_conditions_reach_the_robot() -> None:
    """Each varied argument changes the paper's walking (the condition is not a label)."""
    base = Task("AmosWD06-v0", 4.0, "forward", "episode_return")
    ref = evaluate(base, [ParameterSet()], [3]).metrics["distance"][0, 0]
    for kw in ({"servo_latency": 2}, {"floor_friction": 0.3}, {"trunk_mass_scale": 1.15}):
        t = Task("AmosWD06-v0", 4.0, "forward", "episode_return", kw)
        d = evaluate(t, [ParameterSet()], [3]).metrics["distance"][0, 0]
        assert d != ref, kw
    # sensor noise reaches the sensor-driven controller's inputs in the obstacle arenas
    t0 = Task("AmosWD06Obstacles-v0", 4.0, "sensor", "episode_return", {"sensor_noise": 0.0})
    t1 = Task("AmosWD06Obstacles-v0", 4.0, "sensor", "episode_return", {"sensor_noise": 0.1})
    opts = [{"arena_seed": 7}]
    a = evaluate(t0, [ParameterSet()], [1], options=opts, keep_traces=True).traces[0][0]
    b = evaluate(t1, [ParameterSet()], [1], options=opts, keep_traces=True).traces[0][0]
    assert not np.array_equal(a.position, b.position)


# ---------------------------------------------------------------------------- residual
class _Linear:
    """A fixed 'learned' policy: a = tanh(W x), for tests without training."""

    def __init__(self, n_in: int, n_out: int, seed: int = 0) -> None:
        self.w = np.random.default_rng(seed).normal(0, 0.3, (n_out, n_in))

    def predict(self, x: np.ndarray, deterministic: bool = True):
        x = np.asarray(x, dtype=np.float64)
        return np.tanh(x @ self.w.T), None


class _Zero:
    def predict(self, x: np.ndarray, deterministic: bool = True):
        return np.zeros((len(x), 18)), None


def test_residual_with_zero_correction_is_the_paper_controller() -> None:
    task = Task("AmosWD06-v0", 3.0, "forward", "episode_return")
    paper = evaluate(task, [ParameterSet()], [4, 5])
    res = evaluate_policy(
        task, lambda rows: ResidualPolicy(LocomotionPolicy("wd06", "forward"), _Zero()), [4, 5]
    )
    for m in ("episode_return", "forward_velocity", "cost_of_transport"):
        np.testing.assert_array_equal(paper.metrics[m], res.metrics[m])


def test_residual_correction_is_bounded_and_batch_equals_the_wrapper() -> None:
    task = Task("AmosWD06Obstacles-v0", 2.0, "sensor", "episode_return", {"sensor_noise": 0.05})
    env = ResidualWrapper(task.make_env(), controller="sensor", scale=0.3)
    assert env.observation_space.shape == (env.env.observation_space.shape[0] + 18,)
    learned = _Linear(env.observation_space.shape[0], 18)
    returns = []
    for seed in (11, 12):
        obs, _ = env.reset(seed=seed, options={"arena_seed": 30 + seed})
        total = 0.0
        for _ in range(task.steps):
            u = obs[-18:].astype(np.float64)
            a = learned.predict(obs[None])[0][0]
            sent = np.clip(u + 0.3 * a, -1, 1)
            assert np.all(np.abs(sent - u) <= 0.3 + 1e-6)
            obs, r, term, trunc, _ = env.step(a)
            total += r
            if term or trunc:
                break
        returns.append(total)

    def make(rows):
        ctrl = SensorDrivenPolicy("wd06", observation_structure=rows.observation_structure)
        return ResidualPolicy(ctrl, learned, 0.3)

    batch = evaluate_policy(task, make, [11, 12], options=[{"arena_seed": 41}, {"arena_seed": 42}])
    np.testing.assert_allclose(batch.metrics["episode_return"][0], returns, rtol=1e-6)
    with pytest.raises(ValueError, match="residual scale"):
        ResidualWrapper(gym.make("AmosWD06-v0"), scale=0.0)
    with pytest.raises(ValueError, match="unknown controller 'trot'"):
        ResidualWrapper(gym.make("AmosWD06-v0"), controller="trot")


# ---------------------------------------------------------------------------- RL training
def test_sb3_training_resumes_from_its_checkpoint(tmp_path: Path, monkeypatch) -> None:
    section = {"n_timesteps": 1, "policy": "MlpPolicy", "n_envs": 2, "normalize": True,
               "n_steps": 64, "batch_size": 64, "n_epochs": 1}  # fmt: skip
    hp = zoo.parse(section, "ppo", "AmosWD06-v1")
    calls = {"n": 0}
    real = agents._checkpoint

    def stop_after_first(*args, **kw):
        real(*args, **kw)
        calls["n"] += 1
        if calls["n"] == 1:
            raise KeyboardInterrupt  # the run is killed after its first checkpoint

    monkeypatch.setattr(agents, "_checkpoint", stop_after_first)
    with pytest.raises(KeyboardInterrupt):
        agents.train(tmp_path, hp, {}, 50, seed=0, budget=512, checkpoint_every=256)
    state = json.loads((tmp_path / "checkpoint" / "state.json").read_text())
    assert state["env_steps"] == 256 and not (tmp_path / "done.json").exists()
    done = agents.train(tmp_path, hp, {}, 50, seed=0, budget=512, checkpoint_every=256)
    assert done["env_steps"] == 512 and done["segments"] == 2
    x, y = agents.learning_curve(tmp_path)
    # 2 envs x 2 episodes of 50 steps per segment (the env restarts its episodes on resume)
    assert x.tolist() == [50 * i for i in range(1, 9)] and np.all(np.isfinite(y))
    assert sorted(p.name for p in (tmp_path / "monitor").iterdir()) == ["seg0", "seg1"]
    for seg in ("seg0", "seg1"):  # one VecMonitor file per segment, in SB3's Monitor format
        (path,) = (tmp_path / "monitor" / seg).iterdir()
        lines = path.read_text().splitlines()
        assert path.name == "vec.monitor.csv" and "t_start" in json.loads(lines[0][1:])
        assert lines[1] == "r,l,t" and len(lines) == 2 + 4
    with open(tmp_path / "vecnormalize.pkl", "rb") as f:  # the statistics went on after resume
        assert pickle.load(f).obs_rms.count >= 512
    # the trained agent, with its saved normalisation, as a batched policy
    task = Task("AmosWD06-v1", 1.0, "forward", "episode_return")
    ev = evaluate_policy(task, lambda rows: agents.batch_policy(tmp_path, hp, rows), [1, 2])
    assert ev.metrics["duration"].tolist() == [[1.0, 1.0]]
    single = run_episode(task.make_env(), agents.load_agent(tmp_path, hp), seed=1)
    assert single.reward.sum() == pytest.approx(ev.metrics["episode_return"][0, 0], rel=1e-6)


# ---------------------------------------------------------------------------- end to end
TINY = """
name: tiny
workers: 1
budget: 600
snapshots: [300]
checkpoint_every: 300
train_seeds: [0, 1]
evaluation: {episodes: 2, seed: 900, arena_seed: 950}
conditions: {servo_latency: [2]}
tasks:
  walk:
    env_id: AmosWD06-v1
    seconds: 2.0
    controller: forward
    paper: {speed: 0.065}
contenders:
  stand: {kind: stand}
  paper: {kind: paper}
  cmaes: {kind: cmaes, popsize: 2}
  ppo: {kind: ppo, hyperparams: RL/ppo.yml, override: {n_envs: 1, n_steps: 100, batch_size: 50}}
"""


def test_amos_bench_end_to_end_and_resume(tmp_path: Path) -> None:
    from amos_gym.cli import main

    (tmp_path / "RL").mkdir()
    shutil.copy(RL / "ppo.yml", tmp_path / "RL" / "ppo.yml")
    (tmp_path / "tiny.yaml").write_text(TINY)
    out = tmp_path / "out"
    assert main(["bench", str(tmp_path / "tiny.yaml"), "--out", str(out), "--quiet"]) == 0
    res = json.loads((out / "results.json").read_text())
    assert res["complete"] and res["format"] == "amos-gym/bench" and res["machine"]["cores"]
    walk = res["results"]["walk"]
    assert set(walk) == {"stand", "paper", "cmaes", "ppo"}
    assert walk["ppo"]["training"]["env_steps"][0] == 600  # 6 rollouts of 100
    # evolution: until the generation (2 candidates x 2 seeds + 1 check, 50 steps) reaching 600
    assert 600 <= walk["cmaes"]["training"]["env_steps"][0] < 600 + 5 * 50
    for rec in res["jobs"]:  # every run kept and evaluated its snapshot at 300 steps
        if rec["kind"] in ("cmaes", "ppo"):
            (snap,) = rec["snapshots"]
            assert snap["budget"] == 300 and 300 <= snap["env_steps"] < 600
            assert len(snap["metrics"]["episode_return"]) == 2
        # the sampled-action side check: SB3 agents only, on the nominal held-out episodes
        assert ("sampled" in rec) == (rec["kind"] == "ppo")
        if rec["kind"] == "ppo":
            assert rec["sampled"]["seeds"] == rec["conditions"]["nominal"]["seeds"]
    from amos_gym.bench.stochastic import compare

    rows = compare(out)
    assert len(rows) == 3 and rows[2].startswith("| walk | ppo | ") and rows[2].endswith(" 2 |")
    assert walk["paper"]["conditions"]["nominal"]["forward_velocity"][0] > 0.03
    assert set(walk["paper"]["conditions"]) == {"nominal", "servo_latency=2"}
    table = (out / "table.md").read_text()
    assert "| paper |" in table and "6.5 cm/s" in table and "servo_latency=2" in table
    for png in ("learning_curves.png", "speed.png", "robustness.png"):
        assert (out / png).stat().st_size > 5000
    assert set(res["curves"]["walk"]) == {"cmaes", "ppo"}
    # the same folder again: an error; --resume recomputes only what is missing
    assert main(["bench", str(tmp_path / "tiny.yaml"), "--out", str(out), "--quiet"]) == 2
    victim = out / "eval" / "walk" / "ppo" / "seed1.json"
    before = json.loads(victim.read_text())
    victim.unlink()
    stamp = (out / "eval" / "walk" / "cmaes" / "seed0.json").stat().st_mtime_ns
    assert main(["bench", "--resume", str(out), "--quiet"]) == 0
    after = json.loads(victim.read_text())["conditions"]
    assert {c: v["metrics"] for c, v in after.items()} == {
        c: v["metrics"] for c, v in before["conditions"].items()
    }  # deterministic: the same training seed gives the same agent and the same numbers
    assert (out / "eval" / "walk" / "cmaes" / "seed0.json").stat().st_mtime_ns == stamp


@pytest.mark.slow
def test_shipped_quick_profile_runs_every_job(tmp_path: Path) -> None:
    """``configs/bench_quick.yaml`` as shipped: every contender, task and seed finishes, uses
    its whole budget, keeps its snapshots, and is evaluated on the held-out protocol."""
    from amos_gym.cli import main

    out = tmp_path / "quick"
    assert main(["bench", str(REPO / "configs" / "bench_quick.yaml"), "--out", str(out),
                 "--quiet"]) == 0  # fmt: skip
    res = json.loads((out / "results.json").read_text())
    assert res["complete"] and not res["missing_jobs"]
    cfg = res["config"]
    ev = cfg["evaluation"]
    seeds = list(range(ev["seed"], ev["seed"] + ev["episodes"]))
    for rec in res["jobs"]:
        c = cfg["contenders"][rec["contender"]]
        nominal = rec["conditions"]["nominal"]
        assert nominal["seeds"] == seeds
        if rec["seed"] is not None:  # trained: the whole budget, at most one update more
            budget = c["budgets"][rec["task"]]
            assert budget <= rec["training"]["env_steps"] <= 1.1 * budget + 4250, rec["task"]
            assert [s["budget"] for s in rec["snapshots"]] == [
                s for s in cfg["snapshots"] if s < budget
            ]
        if rec["task"] == "wd06_obstacles":
            assert [o["arena_seed"] for o in nominal["options"]] == list(
                range(ev["arena_seed"], ev["arena_seed"] + ev["episodes"])
            )
            assert (
                max(nominal["metrics"]["duration"])
                <= cfg["tasks"]["wd06_obstacles"]["eval_seconds"]
            )
        if rec["task"] == "wd06_walk":
            assert len({o["heading"] for o in nominal["options"]}) == len(seeds)
            assert nominal["phases"] == seeds
        assert "randomized" in rec["conditions"]
    jobs = {(r["task"], r["contender"]) for r in res["jobs"]}
    for name, c in cfg["contenders"].items():
        assert {(t, name) for t in c["tasks"]} <= jobs
    assert "statistics" in res and res["findings"]


def test_amos_bench_command_errors_name_the_problem(tmp_path: Path, capsys) -> None:
    from amos_gym.cli import main

    assert main(["bench"]) == 2
    assert "give a CONFIG.yaml" in capsys.readouterr().err
    assert main(["bench", "--resume", str(tmp_path)]) == 2
    assert "holds no benchmark run (config.yaml)" in capsys.readouterr().err
    cfg = str(REPO / "configs" / "bench_quick.yaml")
    assert main(["bench", cfg, "--resume", str(tmp_path)]) == 2
    assert "--resume takes the folder's own config" in capsys.readouterr().err
    assert main(["bench", cfg, "--out", str(tmp_path / "x"), "--workers", "0"]) == 2
    assert "--workers must be >= 1" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()  # nothing written for a refused command
    # a misspelt env argument: exit 2, named with the valid ones, before any folder is written
    bad_kw = yaml.safe_load(TINY)
    bad_kw["tasks"]["walk"]["env_kwargs"] = {"servo_latncy": 1}
    (tmp_path / "kw.yaml").write_text(yaml.safe_dump(bad_kw))
    assert main(["bench", str(tmp_path / "kw.yaml"), "--out", str(tmp_path / "kw")]) == 2
    err = capsys.readouterr().err
    assert "tasks.walk.env_kwargs: AmosWD06-v1 has no argument 'servo_latncy'" in err
    assert "did you mean 'servo_latency'" in err and "valid: robot, " in err
    assert not (tmp_path / "kw").exists()
    (tmp_path / "bad.yaml").write_text("name: x\nbudget: -5\n")
    assert main(["bench", str(tmp_path / "bad.yaml")]) == 2
    assert "budget: Input should be greater than or equal to 1" in capsys.readouterr().err


def test_time_limit_starts_only_the_jobs_that_fit(tmp_path: Path, monkeypatch, capsys) -> None:
    """``--time-limit``: the jobs whose estimate would end after it are not started (on the
    process pool; the schedule runs in the main process, so its estimate can be set here), the
    command says how many and how to resume, and the report holds the finished jobs."""
    from amos_gym.bench import suite
    from amos_gym.cli import main

    (tmp_path / "RL").mkdir()
    shutil.copy(RL / "ppo.yml", tmp_path / "RL" / "ppo.yml")
    (tmp_path / "tiny.yaml").write_text(TINY)
    out = tmp_path / "out"
    monkeypatch.setattr(suite, "estimated_seconds", lambda cfg, job: 0.0 if job.seed is None
                        else 1e9)  # fmt: skip
    args = ["bench", str(tmp_path / "tiny.yaml"), "--out", str(out), "--quiet", "--workers", "2"]
    assert main([*args, "--time-limit", "30"]) == 0
    err = capsys.readouterr().err
    assert "the time limit left 4 jobs not started" in err and f"--resume {out}" in err
    done = sorted(p.relative_to(out / "eval").as_posix() for p in out.glob("eval/*/*/*.json"))
    assert done == ["walk/paper/paper.json", "walk/stand/paper.json"]
    assert not json.loads((out / "results.json").read_text())["complete"]
    assert not list(out.glob("train/*/cmaes/*"))  # nothing started half-way
    # the serial path stops the same way
    left: list = []
    cfg = yaml.safe_load((out / "config.yaml").read_text())
    cfg["workers"] = 1
    assert suite.run(cfg, out, progress=False, time_limit=30.0, left=left) == []
    assert [(j.contender, j.seed) for j in left] == [
        ("cmaes", 0), ("cmaes", 1), ("ppo", 0), ("ppo", 1)]  # shortest first  # fmt: skip
    assert main(["bench", "--resume", str(out), "--time-limit", "-1"]) == 2
    assert "--time-limit must be a number of minutes >= 0, got -1" in capsys.readouterr().err


PAPERS = """
name: papers
workers: 1
evaluation: {episodes: 1, seed: 900}
tasks:
  walk: {env_id: AmosWD06-v0, seconds: 1.0, controller: forward}
contenders:
  paper: {kind: paper}
  bias: {kind: paper, preset: np4_bias}
  ablation: {kind: paper, preset: ablation}
"""


def test_ctrl_c_says_what_was_saved_and_how_to_resume(tmp_path: Path, monkeypatch, capsys) -> None:
    from amos_gym.bench import suite
    from amos_gym.cli import main

    (tmp_path / "papers.yaml").write_text(PAPERS)
    out = tmp_path / "out"
    real = suite.run_job
    calls = []

    def ctrl_c_on_the_second_job(cfg, out_, job, start=None):
        calls.append(job)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(cfg, out_, job, start)

    monkeypatch.setattr(suite, "run_job", ctrl_c_on_the_second_job)
    assert main(["bench", str(tmp_path / "papers.yaml"), "--out", str(out), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    first = calls[0]
    name = f"{first.task}/{first.contender}/{first.tag}"
    assert f"1 of 3 jobs finished ({name}), saved in {out}" in err
    assert err.strip().endswith(f"resume with: amos bench --resume {out}")
    assert [p.name for p in (out / "eval" / "walk").iterdir()] == [first.contender]
    assert not (out / "results.json").exists()
    monkeypatch.setattr(suite, "run_job", real)
    assert main(["bench", "--resume", str(out), "--quiet"]) == 0
    assert json.loads((out / "results.json").read_text())["complete"]
    # every job names the start it finished under, whose entry names the code and the machine
    starts = json.loads((out / "starts.json").read_text())
    assert len(starts) == 2
    assert all(s["machine"]["cores"] >= 1 and s["code_version"] for s in starts)
    runs = {r["contender"]: r["run"] for r in suite.records(out)}
    assert runs[first.contender]["start"] == 0
    assert sorted(r["start"] for r in runs.values()) == [0, 1, 1]
    assert runs[first.contender]["finished"] <= starts[1]["time"]
    assert all(starts[r["start"]]["time"] <= r["began"] <= r["finished"] for r in runs.values())
