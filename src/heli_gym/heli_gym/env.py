"""One X-Cell as a ``gymnasium.Env``: the batched environment of one vehicle
(:class:`.vector.HeliVectorEnv`), so one env and one of a batch fly the same arithmetic."""
from __future__ import annotations

import gymnasium as gym
import numpy as np

from .vector import HeliVectorEnv, spaces


class HeliEnv(gym.Env):
    """One vehicle of :class:`.config.EnvConfig` (keywords: its options)."""

    metadata = {'render_modes': []}

    def __init__(self, render_mode=None, **options):
        if render_mode is not None:
            raise ValueError(f'render_mode must be None for now, got {render_mode!r:.40}')
        self._batch = HeliVectorEnv(1, **options)
        self._batch.autoreset = False
        self.config = self._batch.config
        self.observation_space, self.action_space = spaces()

    def reset(self, *, seed=None, options=None):
        """The episode from its start; ``seed`` restarts its random stream."""
        super().reset(seed=seed)
        observations, _ = self._batch.reset(seed=None if seed is None else [seed],
                                            options=options)
        return observations[0], {}

    def step(self, action):
        """One control step with ``action`` (4 in [-1, 1], :meth:`.vector.HeliVectorEnv.step`);
        after the episode ends, call :meth:`reset`."""
        observations, rewards, terminated, truncated, _ = self._batch.step(
            np.asarray(action).reshape(1, -1))
        return observations[0], float(rewards[0]), bool(terminated[0]), bool(truncated[0]), {}
