"""stable-baselines3's ``VecEnv`` over the natively batched environment
(:class:`.vector.HeliVectorEnv`): SB3 has no adapter for Gymnasium's vector envs. Needs
the training extra (requirements-train.txt).

SB3's conventions: ``dones`` is terminated or truncated, the last observation of an
episode that ended is ``infos[i]["terminal_observation"]`` (the batch has already reset
it, as SB3's own vector envs do), ``infos[i]["TimeLimit.truncated"]`` says a truncation,
and :meth:`seed` sets the seeds of the next :meth:`reset`.
"""
from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from .vector import HeliVectorEnv


class Sb3VecEnv(VecEnv):
    """The N vehicles of ``batch`` as one SB3 vector env."""

    def __init__(self, batch: HeliVectorEnv):
        self.batch = batch
        self.render_mode = None
        super().__init__(batch.num_envs, batch.single_observation_space,
                         batch.single_action_space)
        self._actions = np.zeros((batch.num_envs, 4), dtype=np.float32)

    def reset(self):
        """Every episode from its start, with the seeds :meth:`seed` set (else each
        stream goes on)."""
        seeds = None if all(s is None for s in self._seeds) else list(self._seeds)
        observations, _ = self.batch.reset(seed=seeds)
        self._reset_seeds()
        self.reset_infos = [{} for _ in range(self.num_envs)]
        return observations

    def step_async(self, actions: np.ndarray) -> None:
        """Take ``actions`` (num_envs x 4) for the next :meth:`step_wait`."""
        self._actions = actions

    def step_wait(self):
        """(observations, rewards, dones, infos) of one control step of every vehicle."""
        observations, rewards, terminated, truncated, extra = self.batch.step(self._actions)
        dones = terminated | truncated
        infos: list[dict] = [{} for _ in range(self.num_envs)]
        for i in np.flatnonzero(dones).tolist():
            infos[i] = {'terminal_observation': extra['final_obs'][i],
                        'TimeLimit.truncated': bool(truncated[i] and not terminated[i])}
        return observations, rewards.astype(np.float32), dones, infos

    def close(self) -> None:
        """Nothing to release: the batch lives in this process."""

    def get_attr(self, attr_name: str, indices=None) -> list:
        """The batch's attribute, once per index (the N vehicles are one object)."""
        value = getattr(self if attr_name == 'render_mode' else self.batch, attr_name)
        return [value for _ in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        """Refused: the vehicles share one configuration, set when the batch is made."""
        raise AttributeError(f'{attr_name} cannot be set per vehicle: make a new batch')

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        """Refused: the vehicles are one batch, not N environments with methods."""
        raise AttributeError(f'{method_name} cannot be called per vehicle of a batch')

    def env_is_wrapped(self, wrapper_class, indices=None) -> list:
        """No vehicle is wrapped: the batch is one environment."""
        return [False for _ in self._get_indices(indices)]
