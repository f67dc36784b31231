"""The batched vector env of every id (``gym.make_vec``) against Gymnasium's reference semantics.

Gymnasium ships no checker for custom vector envs; its ``SyncVectorEnv`` over the single env is
the reference. These tests step both with the same seeds and actions through episode ends and
compare every observation, reward, flag and info array exactly (``data_equivalence``), in both
autoreset modes, and run Gymnasium's vector wrappers and SB3's PPO on it.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode

import amos_gym  # noqa: F401
from amos_gym.envs import env_ids
from amos_gym.envs.vector import AmosVectorEnv


def _pair(env_id: str, n: int, mode: str, **kw):
    ours = gym.make_vec(env_id, num_envs=n, autoreset_mode=mode, **kw)
    ref = gym.make_vec(
        env_id, num_envs=n, vectorization_mode="sync", vector_kwargs={"autoreset_mode": mode}, **kw
    )
    return ours, ref


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
@pytest.mark.parametrize("env_id", env_ids())
def test_equals_sync_vector_env(env_id: str, mode: str) -> None:
    ours, ref = _pair(env_id, 3, mode, max_episode_steps=12, sensor_noise=0.05)
    assert isinstance(ours.unwrapped, AmosVectorEnv)
    assert ours.metadata["autoreset_mode"] == AutoresetMode(mode)
    assert ours.observation_space == ref.observation_space
    assert ours.action_space == ref.action_space
    assert ours.single_observation_space == ref.single_observation_space
    a_obs, a_info = ours.reset(seed=7)
    b_obs, b_info = ref.reset(seed=7)
    assert data_equivalence(a_obs, b_obs, exact=True)
    assert data_equivalence(a_info, b_info, exact=True)
    rng = np.random.default_rng(0)
    ended = 0
    for _ in range(30):  # two and a half episodes per env
        act = rng.uniform(-1, 1, ours.action_space.shape).astype(np.float32)
        a, b = ours.step(act), ref.step(act)
        for x, y in zip(a, b, strict=True):
            assert data_equivalence(x, y, exact=True)
        assert ours.observation_space.contains(a[0])
        ended += int(np.sum(a[2] | a[3]))
    assert ended >= 6
    ours.close()
    ref.close()


def test_seeding_reset_mask_and_errors() -> None:
    env = gym.make_vec("AmosWD06Escape-v0", num_envs=4)
    o1, _ = env.reset(seed=3)
    o2, _ = env.reset(seed=[3, 4, 5, 6])
    np.testing.assert_array_equal(o1, o2)
    o3, _ = env.reset(seed=4)
    assert not np.array_equal(o1, o3)
    np.testing.assert_array_equal(o1[1:], o3[:3])  # env i is seeded with seed + i
    env.step(np.zeros(env.action_space.shape))
    mask = np.array([True, False, False, False])
    o4, info = env.reset(seed=3, options={"reset_mask": mask})
    np.testing.assert_array_equal(o4[0], o1[0])
    assert info["_x_position"].tolist() == mask.tolist()
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((3, 18)))
    bad = np.zeros(env.action_space.shape)
    bad[2, 4] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        env.step(bad)
    with pytest.raises(ValueError, match="reset_mask"):
        env.reset(options={"reset_mask": np.zeros(4, dtype=bool)})
    env.close()


def test_render_and_wrappers() -> None:
    env = gym.make_vec("AmosWD08-v0", num_envs=2, render_mode="rgb_array", width=96, height=64)
    env = gym.wrappers.vector.RecordEpisodeStatistics(env)
    env.reset(seed=0)
    for _ in range(3):
        env.step(np.zeros(env.action_space.shape))
    frames = env.render()
    assert len(frames) == 2 and frames[0].shape == (64, 96, 3) and frames[0].std() > 1.0
    env.close()


def test_sb3_ppo_trains_on_the_vector_env() -> None:
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor

    from amos_gym.envs.sb3 import make_sb3_vec_env

    venv = VecMonitor(make_sb3_vec_env("AmosWD06-v0", num_envs=4, max_episode_steps=32))
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=1, seed=0, verbose=0)
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=256)
    assert model.num_timesteps == 256
    assert len(model.ep_info_buffer) == 8  # 4 envs x 2 episodes of 32 steps, through autoreset
    after = list(model.policy.parameters())
    assert any(
        not np.allclose(b.numpy(), a.detach().numpy()) for b, a in zip(before, after, strict=True)
    )
    venv.close()
