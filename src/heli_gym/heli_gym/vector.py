"""The natively batched environment: N X-Cells stepped in one compiled loop
(:class:`.fleet.Fleet`), each with its own seed and turbulence, Gymnasium's SAME_STEP
autoreset (an episode that ends is reset within the same step: its last observation and
info are in ``infos["final_obs"]`` and ``infos["final_info"]``, masked by
``infos["_final_obs"]``), which is also stable-baselines3's convention."""
from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from heli_control.mlp import sticks_of
from heli_dynamics.sensors.imu import ImuSpec
from heli_dynamics.vehicle import MAX_RATE_LIMIT, MAX_SPEED_LIMIT

from .config import EnvConfig, make_config
from .episodes import Episodes
from .estimate import FleetEstimates
from .fleet import Fleet
from .sensing import FleetSensors

#: The largest batch (a bound on what one request can allocate).
MAX_ENVS = 65536


def spaces(observation: str = 'truth'):
    """(observation space, action space) of one vehicle. The truth's bounds: the sim's
    divergence limits on speed and rate (100 m/s, 50 rad/s: a step beyond is not taken;
    the velocity error adds the target's speed, at most 8 m/s), a unit quaternion, and a
    position error that ends an episode before 1000 m plus a control step at 100 m/s
    (the limits of the options); the estimate's are the truth's. The sensors' add the
    GNSS errors (a few metres) to those and are bounded by their ranges
    (:mod:`.sensing`): a fix's age up to an episode's 36000 s, the IMU's gyro and
    accelerometer ranges, the height error's 2000 m, and 1000 uT of field (twenty Earth
    fields)."""
    position, speed = np.full(3, 2000.0), np.full(3, MAX_SPEED_LIMIT + 8.0)
    if observation in ('truth', 'estimate'):
        high = np.concatenate([position, speed, np.full(3, MAX_RATE_LIMIT), np.ones(4)])
    else:
        imu = ImuSpec()
        high = np.concatenate([position, speed, [36000.0], np.full(3, imu.gyro_range),
                               np.full(3, imu.accel_range), np.ones(4), [2000.0],
                               np.full(3, 1000.0)])
    space = gym.spaces.Box(-high.astype(np.float32), high.astype(np.float32), (len(high),),
                           np.float32)
    return space, gym.spaces.Box(-1.0, 1.0, (4,), np.float32)


def checked_actions(actions, n: int) -> np.ndarray:
    """``actions`` as an n x 4 float array; ValueError unless finite and within [-1, 1]."""
    try:
        a = np.asarray(actions, dtype=float).reshape(n, 4)
    except (TypeError, ValueError) as err:
        raise ValueError(f'actions must be {n} x 4 numbers in [-1, 1]: {err}') from None
    if not np.all(np.isfinite(a)):
        raise ValueError('actions must be finite, got NaN or infinity')
    if np.any(np.abs(a) > 1.0):
        raise ValueError(f'actions must lie in [-1, 1], got {np.abs(a).max():.6g}')
    return a


#: Largest seed: numpy's streams take any, Gymnasium's own seeding an unsigned 64-bit one.
MAX_SEED = 2**63 - 1


def checked_seed(seed) -> int:
    """``seed`` as an int when it is a non-negative integer (Python's or numpy's) of at
    most MAX_SEED; ValueError otherwise (bools, floats, texts, negatives)."""
    if isinstance(seed, (bool, np.bool_)) or not isinstance(seed, (int, np.integer)) \
            or not 0 <= int(seed) <= MAX_SEED:
        raise ValueError(f'a seed is an integer from 0 to {MAX_SEED} or None, got '
                         f'{seed!r:.40}')
    return int(seed)


class EpisodeSpec:
    """The registered spec of an env with its own episode length as ``max_episode_steps``
    (episode_seconds x control_rate, whatever the options): tools that read the spec
    (wrappers, RL libraries' helpers) see the limit the env truncates at. The ids are
    registered without one, so gymnasium adds no TimeLimit of a fixed length on top."""

    config: EnvConfig
    _spec = None

    @property
    def spec(self):
        return self._spec

    @spec.setter
    def spec(self, value) -> None:
        self._spec = None if value is None else dataclasses.replace(
            value, max_episode_steps=self.config.episode_steps)


class HeliVectorEnv(EpisodeSpec, VectorEnv):
    """``num_envs`` vehicles of one configuration (keywords: :class:`.config.EnvConfig`)."""

    metadata = {'autoreset_mode': AutoresetMode.SAME_STEP, 'render_modes': []}

    def __init__(self, num_envs: int = 1, max_episode_steps=None, **options):
        if isinstance(num_envs, bool) or not isinstance(num_envs, int) \
                or not 1 <= num_envs <= MAX_ENVS:
            raise ValueError(f'num_envs must be an integer from 1 to {MAX_ENVS}, got {num_envs!r:.40}')
        self.config = make_config(**options)
        # a limit given to gymnasium.make_vec must be the episode's own
        if max_episode_steps is not None and max_episode_steps != self.config.episode_steps:
            raise ValueError(f'max_episode_steps {max_episode_steps!r:.20} is not the episode\'s '
                             f'{self.config.episode_steps} steps (episode_seconds x '
                             'control_rate): give both, or neither')
        self.num_envs = num_envs
        self.fleet = Fleet(self.config, num_envs)
        self.episodes = Episodes(self.config, num_envs, self.fleet.trim_state)
        sensing = {'sensors': FleetSensors, 'estimate': FleetEstimates}.get(self.config.observation)
        self.sensing = (None if sensing is None
                        else sensing(num_envs, self.config.control_rate,
                                     self.config.sensor_noise, self.config.outage))
        self.single_observation_space, self.single_action_space = spaces(self.config.observation)
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        #: False: an episode that ends is not reset here (the single env resets on request).
        self.autoreset = True

    def reset(self, *, seed=None, options=None):
        """Every episode from its start; ``seed`` an int (env i gets seed + i) or a list
        of one per env (None: each stream goes on)."""
        seeds = self.checked_seeds(seed)
        if options:
            raise ValueError(f'reset takes no options, got {sorted(options)!r:.80}')
        for i, s in enumerate(seeds):
            self._restart(i, s)
        return self._observe(range(self.num_envs), self.episodes.observe(self.fleet.states)), {}

    def checked_seeds(self, seed) -> list:
        """One seed (a non-negative int, numpy's too, or None) per env from ``seed``;
        ValueError, before anything changes, for any other value."""
        if isinstance(seed, (list, tuple)):
            if len(seed) != self.num_envs:
                raise ValueError(f'one seed per env: {self.num_envs}, got {len(seed)}')
            return [None if s is None else checked_seed(s) for s in seed]
        if seed is None:
            return [None] * self.num_envs
        first = checked_seed(seed)
        return [checked_seed(first + i) for i in range(self.num_envs)]

    def _restart(self, i: int, seed) -> None:
        rng = self.episodes.begin(i, seed)
        self.fleet.start(i, rng)
        if self.sensing is not None:
            self.sensing.begin(i, rng, self.fleet.models[i], self.fleet.states[i],
                               self.fleet._air_banks[i])

    def _observe(self, rows, truth: np.ndarray) -> np.ndarray:
        """The observations: ``truth`` (n x 13), or with the sensors (or the estimate)
        those the vehicles of ``rows`` read now (the other rows are those of their last
        reading)."""
        if self.sensing is None:
            return truth
        f, e = self.fleet, self.episodes
        return self.sensing.observe(rows, f.states, f._params, f.inputs, f._air_banks,
                                    e.steps, e.targets, e.velocities, e.headings)

    def step(self, actions):
        """One control step of every vehicle with ``actions`` (num_envs x 4 in [-1, 1]:
        collective, pedal, lateral, longitudinal about the trim, +-1 the input limits)."""
        a = checked_actions(actions, self.num_envs)
        fleet = self.fleet
        fleet.hold(sticks_of(a, fleet.trim_inputs, fleet.limits))
        fleet.advance()
        self.episodes.next_targets()
        truth, rewards, terminated, truncated = self.episodes.judge(fleet.states, fleet.crashed)
        observations = self._observe(range(self.num_envs), truth)   # a new array
        infos: dict = {}
        ended = np.flatnonzero(terminated | truncated)
        if self.autoreset and len(ended):
            for i in ended.tolist():
                infos = self._add_info(infos, {'final_obs': observations[i].copy(),
                                               'final_info': {}}, i)
                self._restart(i, None)
            observations[ended] = self._observe(ended.tolist(),
                                                self.episodes.observe(fleet.states))[ended]
        return observations, rewards, terminated, truncated, infos
