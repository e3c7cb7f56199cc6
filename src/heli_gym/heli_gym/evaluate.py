"""A policy flown over fixed seeds of an environment, and the figures that compare
learned and classical controllers on the same flights."""
from __future__ import annotations

import gymnasium as gym
import numpy as np

from heli_control.mlp import MlpPolicy

from . import checked_id
from .baseline import LqrPolicy
from .config import EnvConfig

#: Most episodes one evaluation flies.
MAX_EPISODES = 10_000


class FilePolicy:
    """A policy file (:class:`heli_control.mlp.MlpPolicy`) with the evaluation's
    interface; ValueError when its observation or control rate is not the env's."""

    def __init__(self, path, config: EnvConfig):
        self.mlp = MlpPolicy(path)
        if self.mlp.observation != config.observation:
            raise ValueError(f'the policy flies on the {self.mlp.observation} observation, '
                             f'the env gives the {config.observation}')
        if self.mlp.control_rate != config.control_rate:
            raise ValueError(f'the policy acts at {self.mlp.control_rate:g} Hz, the env at '
                             f'{config.control_rate:g} Hz')
        self.act = self.mlp.act

    def reset(self) -> None:
        """A new episode: the network has no memory."""


def policy_of(name: str):
    """The policy maker of ``name``: ``lqr`` (:class:`.baseline.LqrPolicy`) or the path
    of a policy file."""
    if name == 'lqr':
        return LqrPolicy
    return lambda config: FilePolicy(name, config)


def evaluate(make_policy, env_id: str, episodes: int, seed: int = 0, **options) -> dict:
    """Fly ``episodes`` episodes of ``env_id`` with ``options`` (seeds ``seed`` to seed +
    episodes - 1) with the policy ``make_policy(config)`` makes for the env's
    :class:`.config.EnvConfig` (``reset()``, ``act(observation) -> action``). Returns
    ``mean_return``, ``rms_hold_error_m`` and ``max_hold_error_m`` (the position error to
    the target over every step of every episode), ``control_effort`` (the mean squared
    action, 0 at the trim, 4 at every stop) and ``crashes`` (episodes that ended in one)."""
    if isinstance(episodes, bool) or not isinstance(episodes, int) \
            or not 1 <= episodes <= MAX_EPISODES:
        raise ValueError(f'episodes must be an integer from 1 to {MAX_EPISODES}, got {episodes!r:.40}')
    env = gym.make(checked_id(env_id), **options)
    policy = make_policy(env.unwrapped.config)   # type: ignore[attr-defined]  # a heli_gym env
    returns, errors, effort, crashes = [], [], [], 0
    for k in range(episodes):
        obs, _ = env.reset(seed=seed + k)
        policy.reset()
        total, done = 0.0, False
        while not done:
            action = policy.act(obs)
            obs, reward, terminated, truncated, _ = env.step(action)
            total += float(reward)
            errors.append(float(np.linalg.norm(obs[0:3])))
            effort.append(float(np.sum(np.square(action))))
            done = terminated or truncated
        crashes += int(bool(terminated))
        returns.append(total)
    env.close()
    error = np.array(errors)
    return {'env': env_id, 'episodes': episodes, 'seed': seed,
            'mean_return': float(np.mean(returns)),
            'rms_hold_error_m': float(np.sqrt(np.mean(error ** 2))),
            'max_hold_error_m': float(np.max(error)),
            'control_effort': float(np.mean(effort)), 'crashes': crashes}
