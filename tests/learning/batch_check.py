"""A check the environment tests share: a batch of heli_gym vehicles flies as single envs
with the same seeds."""
import gymnasium as gym
import numpy as np


def assert_batch_equals_single_envs(options: dict, seeds: list, steps: int, seed: int = 0):
    """Fly ``steps`` small random actions (from ``seed``) on a batch of Hover-v0 with
    ``options`` reset with ``seeds`` and on one single env per seed (reset again at each
    episode's end): the observations equal bit for bit."""
    n = len(seeds)
    actions = np.random.default_rng(seed).uniform(-0.05, 0.05, (steps, n, 4)).astype(np.float32)
    vec = gym.make_vec('heli_gym/Hover-v0', num_envs=n, vectorization_mode='vector_entry_point',
                       **options)
    vec.reset(seed=list(seeds))
    batched = [vec.step(actions[k])[0] for k in range(steps)]
    for i in range(n):
        env = gym.make('heli_gym/Hover-v0', **options)
        env.reset(seed=seeds[i])
        for k in range(steps):
            obs, _, terminated, truncated, _ = env.step(actions[k, i])
            if terminated or truncated:
                obs, _ = env.reset()
            assert np.array_equal(obs, batched[k][i]), (i, k)
