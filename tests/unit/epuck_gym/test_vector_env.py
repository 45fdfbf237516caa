"""gymnasium.make_vec("EpuckSeek-v0") is the batched env (vector_env.py), and its episodes
are those of Gymnasium's SyncVectorEnv over the single env: the same observations,
rewards and ends, step by step, through resets."""
import gymnasium as gym
import numpy as np
import pytest

import epuck_gym  # noqa: F401  (registers the env)
from epuck_gym.vector_env import EpuckSeekVectorEnv


def _pair(n, **kwargs):
    batched = gym.make_vec("EpuckSeek-v0", num_envs=n, **kwargs)
    sync = gym.make_vec("EpuckSeek-v0", num_envs=n, vectorization_mode="sync", **kwargs)
    return batched, sync


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    return np.array_equal(a, b)


@pytest.mark.parametrize("observation", ["sensors", "report"])
def test_batched_episodes_are_the_single_envs(observation):
    batched, sync = _pair(5, observation=observation, budget_s=2.0)
    assert isinstance(batched.unwrapped, EpuckSeekVectorEnv)
    assert batched.single_observation_space == sync.single_observation_space
    assert batched.observation_space == sync.observation_space and batched.action_space == sync.action_space
    (ob, ib), (os_, is_) = batched.reset(seed=11), sync.reset(seed=11)
    assert _same(ob, os_) and list(ib["world"]) == list(is_["world"])
    rng = np.random.default_rng(0)
    ends = 0
    for step in range(70):            # 2 s budgets: every world ends and resets at least twice
        actions = rng.uniform(-6.28, 6.28, (5, 2)).astype(np.float32)
        rb, rs = batched.step(actions), sync.step(actions)
        assert _same(rb[0], rs[0]), step
        for got, want in zip(rb[1:4], rs[1:4]):
            assert np.array_equal(got, want), step
        assert np.array_equal(rb[4]["distance_m"], rs[4]["distance_m"]) and list(rb[4]["world"]) == list(rs[4]["world"])
        ends += int(np.sum(rb[2] | rb[3]))
        assert batched.observation_space.contains(rb[0])
    assert ends >= 10


def test_batched_env_refuses_what_it_cannot_do():
    with pytest.raises(ValueError, match="compiled"):
        gym.make_vec("EpuckSeek-v0", num_envs=2, engine="reference")
    with pytest.raises(ValueError, match="num_envs"):
        EpuckSeekVectorEnv(num_envs=0)
    env = gym.make_vec("EpuckSeek-v0", num_envs=2)
    with pytest.raises(ValueError, match="seeds"):
        env.reset(seed=[1, 2, 3])
