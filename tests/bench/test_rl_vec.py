"""The learners on the batched vector env: ``zoo.scale_to_envs``, the residual wrapper's vector
form against the single-env wrapper, and SB3 training on the batched env (deterministic, and
the same numbers as SB3's ``DummyVecEnv`` of single envs)."""

from __future__ import annotations

import pickle
from pathlib import Path
from types import SimpleNamespace

import gymnasium as gym
import numpy as np
import pytest

import amos_gym  # noqa: F401
from amos_gym.bench import agents, zoo
from amos_gym.bench.contenders import KINDS
from amos_gym.bench.residual import ResidualVectorWrapper, ResidualWrapper
from tests import REPO

pytest.importorskip("stable_baselines3")

RL = REPO / "configs" / "rl"
ENV = "AmosWD06-v1"
#: The zoo's MuJoCo PPO on 4 envs and SAC at one update per 4 transitions (the shipped files
#: use other n_envs; these tests are about the scaling, not the files).
PPO = {"n_timesteps": 1, "policy": "MlpPolicy", "n_envs": 4, "n_steps": 512, "batch_size": 64}
SAC = {"n_timesteps": 1, "policy": "MlpPolicy", "n_envs": 4, "learning_starts": 5000,
       "buffer_size": 300000, "train_freq": 1, "gradient_steps": 1}  # fmt: skip


# ------------------------------------------------------------------------- scale_to_envs
def test_scale_to_envs_keeps_the_rollout_of_ppo() -> None:
    hp = zoo.parse(PPO, "ppo", ENV)
    assert (hp.n_envs, hp.kwargs["n_steps"]) == (4, 512)
    assert zoo.scale_to_envs(hp, 4) is hp
    for n, steps in ((16, 128), (8, 256), (1, 2048), (2, 1024)):
        s = zoo.scale_to_envs(hp, n)
        assert (s.n_envs, s.kwargs["n_steps"], s.n_envs * s.kwargs["n_steps"]) == (n, steps, 2048)
        assert s.raw["n_envs"] == n and s.raw["n_steps"] == steps  # re-parses the same
        assert zoo.parse(s.raw, "ppo", ENV).kwargs["n_steps"] == steps
        assert s.kwargs["batch_size"] == hp.kwargs["batch_size"]
    with pytest.raises(ValueError, match=r"2048 steps \(512 x 4 envs\) is not divisible"):
        zoo.scale_to_envs(hp, 3)
    with pytest.raises(ValueError, match="n_envs must be a positive integer"):
        zoo.scale_to_envs(hp, 0)
    default = zoo.parse({"n_timesteps": 1, "n_envs": 1}, "ppo", ENV)  # SB3's n_steps 2048
    assert zoo.scale_to_envs(default, 16).kwargs["n_steps"] == 128


def test_scale_to_envs_keeps_sacs_updates_per_transition() -> None:
    hp = zoo.parse(SAC, "sac", ENV)
    assert (hp.n_envs, hp.kwargs["train_freq"], hp.kwargs["gradient_steps"]) == (4, 1, 1)

    def per_transition(h: zoo.Hyperparams) -> float:
        return h.kwargs["gradient_steps"] / (h.kwargs["train_freq"] * h.n_envs)

    s16, s1, s2 = (zoo.scale_to_envs(hp, n) for n in (16, 1, 2))
    assert (s16.kwargs["train_freq"], s16.kwargs["gradient_steps"]) == (1, 4)
    assert (s1.kwargs["train_freq"], s1.kwargs["gradient_steps"]) == (4, 1)
    assert (s2.kwargs["train_freq"], s2.kwargs["gradient_steps"]) == (2, 1)
    for s in (s16, s1, s2):
        assert per_transition(s) == per_transition(hp) == 0.25
        assert s.kwargs["learning_starts"] == 5000 and s.kwargs["buffer_size"] == 300000
    with pytest.raises(ValueError, match="no whole number"):
        zoo.scale_to_envs(hp, 3)
    auto = zoo.parse({"n_timesteps": 1, "n_envs": 4, "gradient_steps": -1}, "sac", ENV)
    assert zoo.scale_to_envs(auto, 16).kwargs["gradient_steps"] == -1
    episodes = zoo.parse({"n_timesteps": 1, "train_freq": [1, "episode"]}, "sac", ENV)
    with pytest.raises(ValueError, match="counts episodes"):
        zoo.scale_to_envs(episodes, 4)
    steps = zoo.parse({"n_timesteps": 1, "n_envs": 2, "train_freq": [2, "step"]}, "sac", ENV)
    assert zoo.scale_to_envs(steps, 4).kwargs["gradient_steps"] == 2


def test_an_n_envs_override_rescales_the_contenders_file() -> None:
    walk = {"budgets": {"walk": 4096}}
    cfg = {
        "budget": 4096,
        "tasks": {"walk": {"env_id": ENV}},
        "contenders": {
            "ppo": {"hyperparams": str(RL / "ppo.yml"), "override": {"n_envs": 4}, **walk},
            "own": {
                "hyperparams": str(RL / "ppo.yml"),
                "override": {"n_envs": 2, "n_steps": 8},
                **walk,
            },
            "sac": {"hyperparams": str(RL / "sac.yml"), "override": {"n_envs": 16}, **walk},
        },
    }
    job = SimpleNamespace(task="walk", contender="ppo")
    hp = KINDS["ppo"].hyperparams(cfg, job)
    assert (hp.n_envs, hp.kwargs["n_steps"], hp.n_timesteps) == (4, 512, 4096)  # 16 x 128
    own = KINDS["ppo"].hyperparams(cfg, SimpleNamespace(task="walk", contender="own"))
    assert (own.n_envs, own.kwargs["n_steps"]) == (2, 8)  # the override's own n_steps wins
    sac = KINDS["sac"].hyperparams(cfg, SimpleNamespace(task="walk", contender="sac"))
    # the file's one update per transition (4 envs, gradient_steps 4) on 16 envs
    assert (sac.n_envs, sac.kwargs["gradient_steps"], sac.kwargs["train_freq"]) == (16, 16, 1)


def test_a_config_whose_n_envs_does_not_divide_the_rollout_is_refused() -> None:
    import yaml

    from amos_gym.bench.config import ConfigError, resolve

    data = yaml.safe_load((REPO / "configs" / "bench.yaml").read_text())
    data["contenders"]["ppo"]["override"] = {"n_envs": 3}
    with pytest.raises(
        ConfigError, match=r"contenders.ppo.hyperparams: .*not divisible by n_envs=3"
    ):
        resolve(data, REPO / "configs")
    data["contenders"]["ppo"]["override"] = {"n_envs": 16}
    resolve(data, REPO / "configs")


# ------------------------------------------------------------------- residual vector form
class _Sent(gym.Wrapper):
    """Records the action the residual wrapper sends to the env."""

    def step(self, action):
        self.sent = np.array(action)
        return self.env.step(action)


@pytest.mark.parametrize("mode", ["SameStep", "NextStep"])
@pytest.mark.parametrize(
    "env_id,controller", [(ENV, "forward"), ("AmosWD06Obstacles-v0", "sensor")]
)
def test_residual_vector_wrapper_equals_the_single_env_wrapper(
    env_id: str, controller: str, mode: str
) -> None:
    n, k = 3, 10  # episodes of 10 steps; row 0 restarts at step 3, so rows end apart
    venv = ResidualVectorWrapper(
        gym.make_vec(env_id, num_envs=n, autoreset_mode=mode, max_episode_steps=k),
        controller=controller,
    )
    envs = [
        ResidualWrapper(_Sent(gym.make(env_id, max_episode_steps=k)), controller=controller)
        for _ in range(n)
    ]
    assert venv.single_observation_space == envs[0].observation_space
    assert venv.single_action_space == envs[0].action_space
    rng = np.random.default_rng(0)
    obs, _ = venv.reset(seed=5)
    single = [e.reset(seed=5 + i)[0] for i, e in enumerate(envs)]
    np.testing.assert_array_equal(obs, np.stack(single))
    restart, ends = np.zeros(n, dtype=bool), 0
    for t in range(25):
        if t == 3:
            obs, _ = venv.reset(options={"reset_mask": np.array([True, False, False])})
            single[0] = envs[0].reset()[0]
            np.testing.assert_array_equal(obs, np.stack(single))
        a = rng.uniform(-1, 1, venv.action_space.shape).astype(np.float32)
        obs, r, term, trunc, info = venv.step(a)
        for i, e in enumerate(envs):
            if restart[i]:  # NEXT_STEP: the vector env resets this row instead of stepping
                o = e.reset()[0]
                assert r[i] == 0.0
            else:
                o, ri, te, tr, _ = e.step(a[i])
                np.testing.assert_array_equal(venv.sent[i], e.env.sent)
                assert (r[i], term[i], trunc[i]) == (ri, te, tr)
                if (te or tr) and mode == "SameStep":
                    np.testing.assert_array_equal(info["final_obs"][i], o)
                    o = e.reset()[0]
                ends += bool(te or tr)
            np.testing.assert_array_equal(obs[i], o)
            single[i] = o
        restart = (term | trunc) if mode == "NextStep" else restart
    assert ends >= 2 * n  # every row ended twice, row 0 at other steps
    venv.close()


def test_the_zoo_wrappers_have_a_vector_form() -> None:
    hp = zoo.load(RL / "residual_ppo.yml", "ppo", "AmosWD06Obstacles-v0")
    (wrap,) = hp.vector_wrappers()
    venv = wrap(gym.make_vec("AmosWD06Obstacles-v0", num_envs=2))
    assert isinstance(venv, ResidualVectorWrapper) and venv.controller_name == "sensor"
    assert venv.scale == 0.3
    venv.close()
    assert zoo.load(RL / "ppo.yml", "ppo", ENV).vector_wrappers() == []
    bad = zoo.parse({"n_timesteps": 1, "env_wrapper": "gymnasium.wrappers.ClipAction"}, "ppo", ENV)
    with pytest.raises(ValueError, match="has no vector form"):
        bad.vector_wrappers()


# ---------------------------------------------------------------------- SB3 on the batch
TINY = {
    "ppo": ("ppo.yml", "ppo", {"n_envs": 2, "n_steps": 32, "batch_size": 32, "n_epochs": 1}),
    "residual": ("residual_ppo.yml", "ppo",
                 {"n_envs": 2, "n_steps": 32, "batch_size": 32, "n_epochs": 1}),
    "sac": ("sac.yml", "sac", {"n_envs": 2, "learning_starts": 32, "batch_size": 16}),
}  # fmt: skip


def _hp(name: str) -> zoo.Hyperparams:
    file, algo, over = TINY[name]
    return zoo.parse({**zoo.load(RL / file, algo, ENV).raw, **over}, algo, ENV)


def _params(out: Path, hp: zoo.Hyperparams) -> list[np.ndarray]:
    model = hp.algo_class().load(out / "model.zip", device="cpu")
    return [p.detach().numpy().copy() for p in model.policy.parameters()]


@pytest.mark.parametrize("name", list(TINY))
def test_training_on_the_batch_is_deterministic_and_equals_dummy_vec_env(
    name: str, tmp_path: Path
) -> None:
    """Twice the same seed: the same weights, statistics and curve. SB3's ``DummyVecEnv`` of
    single envs (the benchmark's env before) with the same seed: the same weights."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from amos_gym.envs.sb3 import SB3VecEnv

    hp, runs = _hp(name), []
    for run in ("a", "b"):
        agents.train(tmp_path / run, hp, {}, 40, seed=3, budget=256, checkpoint_every=256)
        mean = np.zeros(0)
        if hp.normalize is not None:
            with open(tmp_path / run / "vecnormalize.pkl", "rb") as f:
                mean = pickle.load(f).obs_rms.mean
        runs.append((_params(tmp_path / run, hp), mean, agents.learning_curve(tmp_path / run)))
    (pa, ma, (xa, ya)), (pb, mb, (xb, yb)) = runs
    for a, b in zip(pa, pb, strict=True):
        np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ma, mb)
    np.testing.assert_array_equal(xa, xb)
    np.testing.assert_array_equal(ya, yb)
    assert xa.tolist() == [40, 80, 120, 160, 200, 240]  # 2 envs x 3 episodes of 40 steps

    venv = agents.make_venv(hp, {}, 40, seed=3, monitor=None)
    assert isinstance(venv, VecMonitor) and isinstance(venv.venv, SB3VecEnv)
    assert venv.num_envs == 2 and venv.venv.venv.unwrapped.num_envs == 2
    venv.close()
    ref = make_vec_env(ENV, n_envs=hp.n_envs, seed=3, wrapper_class=hp.wrapper(),
                       env_kwargs={"max_episode_steps": 40})  # fmt: skip
    if hp.normalize is not None:
        ref = VecNormalize(ref, gamma=0.99, **hp.normalize)
    model = hp.algo_class()(hp.policy, ref, seed=3, device="cpu", verbose=0, **hp.kwargs)
    model.learn(256)
    for a, b in zip(pa, model.policy.parameters(), strict=True):
        np.testing.assert_array_equal(a, b.detach().numpy())
    if hp.normalize is not None:
        np.testing.assert_array_equal(ma, ref.obs_rms.mean)
    ref.close()
