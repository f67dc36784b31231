"""The evaluation floor: run_episode, evaluate and the invariants that keep them honest."""

from __future__ import annotations

import dataclasses
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
import pytest

import amos_gym  # noqa: F401  (registers the ids)
from amos_gym.control import LocomotionPolicy, SensorDrivenPolicy
from amos_gym.envs import env_ids
from amos_gym.envs.sensing import clear_ray_mean_std
from amos_gym.neural import ParameterSet
from amos_gym.rollout import Task, evaluate, run_episode
from amos_gym.rollout import metrics as M

#: Metrics the issue requires evaluate to report.
REQUIRED = (
    "x_position",
    "y_position",
    "forward_velocity",
    "yaw_rate",
    "path_length",
    "stuck_time",
    "collision_events",
    "cost_of_transport",
    "fell",
)


def _population(n: int, seed: int = 0) -> list[ParameterSet]:
    """n perturbed copies of the paper's parameters (CPG and motor groups), inside the bounds."""
    ps = ParameterSet()
    lo, hi = ps.bounds(["cpg", "motor"])
    x0 = ps.to_vector(["cpg", "motor"])
    rng = np.random.default_rng(seed)
    xs = np.clip(x0 + 0.05 * (hi - lo) * rng.standard_normal((n, len(x0))), lo, hi)
    return [ps.from_vector(x, ["cpg", "motor"]) for x in xs]


def _policy(task: Task, env: gym.Env, params: ParameterSet):
    if task.controller == "sensor":
        return SensorDrivenPolicy.from_env(env, params=params)
    return LocomotionPolicy(env.unwrapped.robot.name, pattern=task.controller, params=params)


def _task(env_id: str, seconds: float = 3.0) -> Task:
    walking = "Obstacles" not in env_id and "Escape" not in env_id and "Reflex" not in env_id
    return Task(
        env_id,
        seconds=seconds,
        controller="forward" if walking else "sensor",
        env_kwargs={"sensor_noise": 0.05},
    )


@pytest.mark.parametrize("env_id", env_ids())
def test_evaluate_equals_run_episode(env_id: str) -> None:
    """The invariant: a candidate's metrics from evaluate equal run_episode's on gym.make."""
    task = _task(env_id)
    pop = _population(2)
    seeds = (3, 11)
    ev = evaluate(task, pop, seeds, threads=2)
    assert ev.fitness.shape == (2,)
    for name in REQUIRED:
        assert ev.metrics[name].shape == (2, 2)
    for i in (0, 1):
        for j, seed in enumerate(seeds):
            env = task.make_env()
            tr = run_episode(env, _policy(task, env, pop[i]), seed, steps=task.steps)
            env.close()
            got = M.compute(tr)
            for name, value in got.items():
                assert abs(ev.metrics[name][i, j] - value) <= 1e-9, (name, i, seed)
    np.testing.assert_allclose(ev.fitness, ev.metrics["forward_velocity"].mean(axis=1))


def test_candidate_independent_of_neighbours_and_threads() -> None:
    """Alone, or inside a batch of 32, on 1 or 2 threads: identical numbers."""
    task = Task("AmosWD06Obstacles-v0", seconds=4.0, env_kwargs={"sensor_noise": 0.05})
    pop = _population(32, seed=1)
    big1 = evaluate(task, pop, seeds=[5], threads=1)
    big2 = evaluate(task, pop, seeds=[5], threads=2)
    alone = evaluate(task, [pop[17]], seeds=[5], threads=1)
    for name in M.METRICS:
        np.testing.assert_array_equal(big1.metrics[name], big2.metrics[name])
        np.testing.assert_array_equal(alone.metrics[name][0], big1.metrics[name][17])
    assert len(np.unique(big1.metrics["x_position"])) > 16  # the candidates do differ


def test_population_forms_agree() -> None:
    """A (B, k) array over groups, and the ParameterSets it stands for, give the same numbers."""
    task = _task("AmosWD08-v0", seconds=2.0)
    pop = _population(3)
    x = np.stack([p.to_vector(["cpg", "motor"]) for p in pop])
    a = evaluate(task, x, seeds=[0], groups=["cpg", "motor"])
    b = evaluate(task, pop, seeds=[0])
    np.testing.assert_array_equal(a.fitness, b.fitness)
    assert a.env_steps == 3 * task.steps


def test_objective_weighted_sum_and_seeds_average() -> None:
    task = Task(
        "AmosWD06-v0",
        seconds=2.0,
        controller="forward",
        objective={"forward_velocity": 1.0, "cost_of_transport": -0.01},
    )
    ev = evaluate(task, _population(2), seeds=[0, 1, 2])
    want = (ev.metrics["forward_velocity"] - 0.01 * ev.metrics["cost_of_transport"]).mean(axis=1)
    np.testing.assert_allclose(ev.fitness, want, rtol=0, atol=1e-12)


def test_walking_forward_moves_forward() -> None:
    """Direction of motion: the paper's forward pattern walks along +x from the origin."""
    ev = evaluate(Task("AmosWD06-v0", seconds=6.0, controller="forward"), [ParameterSet()], [0])
    assert ev.metrics["x_position"][0, 0] > 0.2
    assert abs(ev.metrics["y_position"][0, 0]) < 0.1
    assert ev.metrics["fell"][0, 0] == 0.0
    assert 0.0 < ev.metrics["cost_of_transport"][0, 0] < 1e3


def test_bad_tasks_and_populations() -> None:
    with pytest.raises(ValueError, match="unknown controller"):
        Task("AmosWD06-v0", seconds=1.0, controller="moonwalk")
    with pytest.raises(ValueError, match="unknown metric"):
        Task("AmosWD06-v0", seconds=1.0, objective="speed_of_light")
    with pytest.raises(ValueError, match="positive"):
        Task("AmosWD06-v0", seconds=-1.0)
    with pytest.raises(gym.error.Error):
        Task("NoSuchEnv-v0", seconds=1.0)
    task = Task("AmosWD06-v0", seconds=1.0, controller="forward")
    with pytest.raises(ValueError, match="groups="):
        evaluate(task, np.zeros((2, 6)), seeds=[0])
    with pytest.raises(ValueError, match="shape"):
        evaluate(task, np.zeros((2, 5)), seeds=[0], groups=["cpg"])
    with pytest.raises(ValueError, match="seed"):
        evaluate(task, [ParameterSet()], seeds=[])


def test_run_episode_trace() -> None:
    env = gym.make("AmosWD06Obstacles-v0", max_episode_steps=50)
    tr = run_episode(env, SensorDrivenPolicy.from_env(env), seed=2)
    env.close()
    assert tr.steps == 50 and tr.truncated and not tr.terminated
    assert tr.position.shape == (50, 3) and tr.foot_contacts.shape == (50, 6)
    assert tr.actions.shape == (50, 18)
    assert set(tr.observations) >= {"ir", "ud", "joint_angles"}
    assert "NP4.o1" in tr.signals and tr.signals["NP4.o1"].shape == (50,)
    np.testing.assert_allclose(tr.t[-1], 2.0)


def test_ir_noise_reaches_rays_that_see_nothing() -> None:
    """Honest sensors: in open space, noise sigma 0.05 gives every IR reading the spread and the
    mean that the noise model (Gaussian, then clipped into [0, 1]) predicts."""
    sigma = 0.05
    env = gym.make("AmosWD06-v0", sensor_noise=sigma, max_episode_steps=600)
    u = env.unwrapped
    env.reset(seed=0)
    hold = -np.ones(18)
    hold[0::3] = 0.0
    ir = []
    for _ in range(600):
        obs, *_ = env.step(hold)
        ir.append(obs[u.observation_structure["ir"]])
    env.close()
    ir = np.array(ir)
    mean, std = clear_ray_mean_std(sigma)
    assert np.all(ir.std(axis=0) > 0.02)
    np.testing.assert_allclose(ir.mean(axis=0), mean, atol=0.004)
    np.testing.assert_allclose(ir.std(axis=0), std, atol=0.004)
    assert 0.4 < np.mean(ir == 0.0) < 0.6  # half the draws are clipped at 0


def test_ir_models_share_the_noise_path() -> None:
    """The linear IR model reads through the same pipeline: noise reaches its clear rays too."""
    from amos_gym.envs.core import Rows
    from amos_gym.envs.walk import WalkScenario

    sc = WalkScenario(robot="wd06", sensor_noise=0.05)
    rows = Rows(sc, 2)
    sd = np.tile(rows.physics.sensordata[:1], (2, 1))
    ir_adr = [rows.model.sensor_adr[rows.model.sensor(f"IR_{n}").id] for n in rows.robot.ir_names]
    sd[:, ir_adr] = -1.0  # no hit on any ray
    for model in ("gp2d120", "linear"):
        rows.sensing.robot = dataclasses.replace(rows.robot, ir_model=model)
        rngs = [np.random.default_rng(0), np.random.default_rng(1)]
        ir = rows.sensing.ir(rows.sensing.read(sd, rngs))
        assert ir.min() == 0.0 and 0.0 < ir.max() <= 1.0, model
    rows.close()


def test_network_candidates_equal_their_single_env_runs() -> None:
    """Structure evolution: a population of edited networks of one topology is evaluated in one
    batch, and each equals its own single-env run with ``SensorDrivenPolicy(network=...)``."""
    from amos_gym.neural import build_network

    base, _ = build_network(6, sensor_driven=True)
    nets = []
    for w in (0.0, 0.6, -0.6):
        net = base.copy()
        net.connect("H1", "NP4.o1", w, "np4")  # a new synapse, different weights
        nets.append(net)
    task = Task("AmosWD06Obstacles-v0", seconds=3.0, env_kwargs={"sensor_noise": 0.05})
    ev = evaluate(task, nets, seeds=[4])
    assert len(np.unique(ev.metrics["x_position"])) == 3  # the edits change the behaviour
    for i, net in enumerate(nets):
        env = task.make_env()
        tr = run_episode(env, SensorDrivenPolicy.from_env(env, network=net), 4, steps=task.steps)
        env.close()
        for name, value in M.compute(tr).items():
            assert abs(ev.metrics[name][i, 0] - value) <= 1e-9, (name, i)
    other = base.copy()
    other.remove_neuron("NP3.h2")
    with pytest.raises(ValueError, match=r"NP3\.h2"):
        evaluate(task, [nets[0], other], seeds=[4])


def test_one_recorder_builds_every_trace() -> None:
    """Only the recorder constructs a Trace in amos_gym, so a metric is recorded one way."""
    import re
    from pathlib import Path

    root = Path(M.__file__).parents[1]  # amos_gym/
    sites = [
        f"{path.relative_to(root)}:{n}"
        for path in sorted(root.rglob("*.py"))
        for n, line in enumerate(path.read_text().splitlines(), 1)
        if re.search(r"\bTrace\(", line) and not line.lstrip().startswith(("class ", "#"))
    ]
    assert len(sites) == 1 and sites[0].startswith("rollout/recorder.py"), sites


def test_trace_foot_contacts_do_not_depend_on_the_observation() -> None:
    """The recorder takes the foot contacts from the step's info, observed or not."""

    class Hold:
        def reset(self) -> None:
            pass

        def predict(self, obs, deterministic=True):
            return np.zeros(18), None

    traces = []
    for include in (True, False):
        env = gym.make("AmosWD06-v0", max_episode_steps=40, include_foot_contacts=include)
        traces.append(run_episode(env, Hold(), 0))
        env.close()
    np.testing.assert_array_equal(traces[0].foot_contacts, traces[1].foot_contacts)
    assert traces[0].foot_contacts.max() > 0 and traces[0].steps == 40
    assert "foot_contacts" in traces[0].observations
    assert "foot_contacts" not in traces[1].observations


def test_evaluate_with_options_and_phases_equals_run_episode() -> None:
    """Seeded CPG phases (and reset options) give evaluate the numbers of run_episode with
    ``policy.reset(seed=...)`` on gym.make, and the phases change the episodes."""
    task = Task("AmosWD06Obstacles-v0", 2.0, "sensor", env_kwargs={"sensor_noise": 0.05})
    pop, seeds = _population(2), (3, 11)
    opts = [{"arena_seed": 7}, {"arena_seed": 8}]
    ev = evaluate(task, pop, seeds, threads=2, options=opts, phases=[5, 6])
    plain = evaluate(task, pop, seeds, threads=1, options=opts)
    assert not np.array_equal(ev.metrics["x_position"], plain.metrics["x_position"])
    for i in (0, 1):
        for j, seed in enumerate(seeds):
            env = task.make_env()
            pol = _policy(task, env, pop[i])
            tr = run_episode(env, pol, seed, steps=task.steps, options=opts[j], phase=5 + j)
            env.close()
            for name, value in M.compute(tr).items():
                assert abs(ev.metrics[name][i, j] - value) <= 1e-9, (name, i, seed)


def test_phases_must_match_the_seeds() -> None:
    task = _task("AmosWD06-v0")
    with pytest.raises(ValueError, match="CPG phase seeds"):
        evaluate(task, _population(1), (1, 2), phases=[1])
