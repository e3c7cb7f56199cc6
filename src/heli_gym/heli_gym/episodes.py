"""What the learner sees and earns, for a fleet of vehicles: the target of each episode
(a point and a heading; the setpoint task steps them), the observation, the classic
hovering reward and the crash.

Observation (13, float32), body axes FRD unless said:

=====  ==========================================================  =======
index  quantity                                                    unit
=====  ==========================================================  =======
0-2    position error, vehicle minus target, in body axes          m
3-5    body velocity u, v, w                                       m/s
6-8    body rates p, q, r                                          rad/s
9-12   attitude relative to the target heading, w x y z (w >= 0)   -
=====  ==========================================================  =======

Reward per step: -(w_p |e|^2 + w_v |v|^2 + w_r |omega|^2 + w_q |q_xyz|^2) times the
control step over the classic domain's 0.1 s. A crash (position error, speed, rate or
tilt beyond its limit, the ground, or the sim's divergence limits) ends the episode with
the reward of a step at every limit times the steps left.
"""
from __future__ import annotations

import math

import numpy as np

from heli_dynamics import labels
from heli_dynamics.physics.rigid_body import euler_from_quaternion

from .config import EnvConfig

OBSERVATION_SIZE = 13


def _dcm(q: np.ndarray) -> np.ndarray:
    """Body -> NED rotation matrices (n x 3 x 3) of quaternions (n x 4, w x y z)."""
    w, x, y, z = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def relative_attitude(q: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """The attitudes ``q`` (n x 4) relative to a level attitude at ``heading`` [rad]:
    conj(q_heading) * q, with w >= 0."""
    c, s = np.cos(0.5 * heading), np.sin(0.5 * heading)
    w, x, y, z = q.T
    rel = np.stack([c * w + s * z, c * x + s * y, c * y - s * x, c * z - s * w], -1)
    return rel * np.where(rel[:, :1] < 0.0, -1.0, 1.0)


class Episodes:
    """Targets, step counts and random streams of ``n`` episodes of ``config``."""

    def __init__(self, config: EnvConfig, n: int, trim_state):
        self.config, self.n = config, n
        self.home = np.asarray(trim_state[labels.POSITION_NED], dtype=float).copy()
        self.home_heading = euler_from_quaternion(*trim_state[labels.ATTITUDE])[2]
        self.targets = np.tile(self.home, (n, 1))
        self.headings = np.full(n, self.home_heading)
        self.steps = np.zeros(n, dtype=np.int64)
        self.rngs = [np.random.default_rng() for _ in range(n)]
        self.every = max(1, int(round(config.setpoint_interval * config.control_rate)))
        c = config
        self.worst = -c.reward_scale * (
            c.weight_position * c.crash_position ** 2 + c.weight_velocity * c.crash_speed ** 2
            + c.weight_rates * c.crash_rate ** 2
            + c.weight_attitude * math.sin(0.5 * math.radians(c.crash_tilt_deg)) ** 2)
        self._cos_tilt = math.cos(math.radians(c.crash_tilt_deg))

    def begin(self, i: int, seed) -> np.random.Generator:
        """Episode ``i`` from its first step: a new random stream from ``seed`` (None:
        the stream goes on), the home target. Returns the stream."""
        if seed is not None:
            self.rngs[i] = np.random.default_rng(seed)
        self.targets[i], self.headings[i], self.steps[i] = self.home, self.home_heading, 0
        return self.rngs[i]

    def next_targets(self) -> None:
        """Count a step; the setpoint task moves the target every setpoint_interval."""
        self.steps += 1
        if self.config.task != 'setpoint':
            return
        c = self.config
        for i in np.flatnonzero(self.steps % self.every == 0):
            step = self.rngs[i].uniform(-1.0, 1.0, 4)
            self.targets[i] += c.setpoint_offset * step[:3] * (1.0, 1.0, 0.5)
            self.headings[i] = math.remainder(
                self.headings[i] + math.radians(c.setpoint_heading_deg) * step[3], 2 * math.pi)

    def observe(self, states: np.ndarray) -> np.ndarray:
        """The observations (n x 13, float32) of quaternion-layout ``states``."""
        q = states[:, labels.ATTITUDE]
        error = states[:, labels.POSITION_NED] - self.targets
        body_error = np.einsum('nji,nj->ni', _dcm(q), error)
        return np.concatenate([body_error, states[:, labels.VELOCITY], states[:, labels.RATES],
                               relative_attitude(q, self.headings)], axis=1).astype(np.float32)

    def judge(self, states: np.ndarray, crashed: np.ndarray):
        """(rewards, terminated, truncated) after a step of vehicles at ``states``, of
        which ``crashed`` met the ground or the divergence limits."""
        c = self.config
        q = states[:, labels.ATTITUDE]
        error = np.linalg.norm(states[:, labels.POSITION_NED] - self.targets, axis=1)
        speed = np.linalg.norm(states[:, labels.VELOCITY], axis=1)
        rates = states[:, labels.RATES]
        relative = relative_attitude(q, self.headings)[:, 1:]
        reward = -c.reward_scale * (
            c.weight_position * error ** 2 + c.weight_velocity * speed ** 2
            + c.weight_rates * np.sum(rates ** 2, axis=1)
            + c.weight_attitude * np.sum(relative ** 2, axis=1))
        tilt_cos = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2)
        crash = (crashed | (error > c.crash_position) | (speed > c.crash_speed)
                 | (np.max(np.abs(rates), axis=1) > c.crash_rate) | (tilt_cos < self._cos_tilt)
                 | ~np.all(np.isfinite(states), axis=1))
        left = c.episode_steps - self.steps + 1           # this step and those after it
        reward = np.where(crash, self.worst * left, reward)
        truncated = ~crash & (self.steps >= c.episode_steps)
        return reward, crash, truncated
