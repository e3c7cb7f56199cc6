"""What the learner sees and earns, for a fleet of vehicles: the target of each episode
(a point and a heading; the setpoint task steps them), the observation, the classic
hovering reward and the crash.

The observation (13, float32) is :mod:`heli_control.observation`'s, which the policy
node shares. The target is still but in the track task, where it flies waypoints at
track_speed with its heading along its leg. Reward per step: -(w_p |e|^2 +
w_v |v - v_target|^2 + w_r |omega|^2 + w_q |q_xyz|^2) times the control step over the
classic domain's 0.1 s. A crash (position error, speed, rate or
tilt beyond its limit, the ground, or the sim's divergence limits) ends the episode with
the reward of a step at every limit times the steps left.
"""
from __future__ import annotations

import math

import numpy as np

from heli_control.observation import OBSERVATION_SIZE, observe
from heli_dynamics import labels
from heli_dynamics.jit import hot
from heli_dynamics.labels import QUAT_W, QUAT_X_N
from heli_dynamics.physics.rigid_body import euler_from_quaternion

from .config import EnvConfig


@hot
def assess(states, targets, velocities, headings, crashed, limits, weights, scale: float,
           observations, rewards, crashes) -> None:
    """Fill the observations (n x 13), the rewards (of the step that ended at
    ``states``) and whether each vehicle crashed: it ``crashed`` in the step, or its
    position error [m], speed [m/s], largest rate [rad/s] or cos(tilt) is past
    ``limits`` (4), or its state is not finite. ``targets`` and ``velocities``: the
    targets' positions and velocities NED; ``weights``: position, velocity, rates,
    attitude; ``scale``: the reward's factor."""
    for i in range(len(states)):
        x = states[i]
        out = observations[i]
        observe(x, targets[i], velocities[i], headings[i], out)
        e = (x[QUAT_X_N] - targets[i, 0], x[QUAT_X_N + 1] - targets[i, 1],
             x[QUAT_X_N + 2] - targets[i, 2])
        qx, qy = x[QUAT_W + 1], x[QUAT_W + 2]
        error2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2]
        slip2 = out[3] * out[3] + out[4] * out[4] + out[5] * out[5]
        speed2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2]
        rates2 = x[3] * x[3] + x[4] * x[4] + x[5] * x[5]
        tilt2 = out[10] * out[10] + out[11] * out[11] + out[12] * out[12]
        rewards[i] = -scale * (weights[0] * error2 + weights[1] * slip2 + weights[2] * rates2
                               + weights[3] * tilt2)
        rate = max(abs(x[3]), abs(x[4]), abs(x[5]))
        crashes[i] = (crashed[i] or not np.all(np.isfinite(x))
                      or math.sqrt(error2) > limits[0] or math.sqrt(speed2) > limits[1]
                      or rate > limits[2] or 1.0 - 2.0 * (qx * qx + qy * qy) < limits[3])


class Episodes:
    """Targets, step counts and random streams of ``n`` episodes of ``config``."""

    def __init__(self, config: EnvConfig, n: int, trim_state):
        self.config, self.n = config, n
        self.home = np.asarray(trim_state[labels.POSITION_NED], dtype=float).copy()
        self.home_heading = euler_from_quaternion(*trim_state[labels.ATTITUDE])[2]
        self.targets = np.tile(self.home, (n, 1))
        self.velocities = np.zeros((n, 3))
        self.headings = np.full(n, self.home_heading)
        legs = config.track_legs
        self._legs = np.zeros((n, legs, 3))          # each leg's direction (unit, NED)
        self._lengths = np.ones((n, legs))           # [m]
        self._starts = np.tile(self.home, (n, legs, 1))   # each leg's first point
        self._leg = np.zeros(n, dtype=np.int64)
        self._along = np.zeros(n)                    # [m] flown along the leg
        self.steps = np.zeros(n, dtype=np.int64)
        self.rngs = [np.random.default_rng() for _ in range(n)]
        self.every = max(1, int(round(config.setpoint_interval * config.control_rate)))
        c = config
        self.worst = -c.reward_scale * (
            c.weight_position * c.crash_position ** 2 + c.weight_velocity * c.crash_speed ** 2
            + c.weight_rates * c.crash_rate ** 2
            + c.weight_attitude * math.sin(0.5 * math.radians(c.crash_tilt_deg)) ** 2)
        self._limits = np.array([c.crash_position, c.crash_speed, c.crash_rate,
                                 math.cos(math.radians(c.crash_tilt_deg))])
        self._weights = np.array([c.weight_position, c.weight_velocity, c.weight_rates,
                                  c.weight_attitude])
        self._observations = np.empty((n, OBSERVATION_SIZE))
        self._rewards, self._crashes = np.empty(n), np.zeros(n, dtype=bool)
        self._no_crash = np.zeros(n, dtype=bool)

    def begin(self, i: int, seed) -> np.random.Generator:
        """Episode ``i`` from its first step: a new random stream from ``seed`` (None:
        the stream goes on), the home target. Returns the stream."""
        if seed is not None:
            self.rngs[i] = np.random.default_rng(seed)
        self.targets[i], self.headings[i], self.steps[i] = self.home, self.home_heading, 0
        self.velocities[i] = 0.0
        if self.config.task == 'track':
            self._draw_track(i)
        return self.rngs[i]

    def _draw_track(self, i: int) -> None:
        """Episode ``i``'s legs from its stream: the first along the home heading, then
        turns of up to 90 deg, lengths of 0.5 to 1.5 track_leg_length, height steps of
        up to 1 m."""
        c, rng = self.config, self.rngs[i]
        draws = rng.uniform(-1.0, 1.0, (c.track_legs, 3))
        heading = self.home_heading + 0.5 * math.pi * np.cumsum(draws[:, 0])
        heading[0] = self.home_heading
        length = c.track_leg_length * (1.0 + 0.5 * draws[:, 1])
        leg = np.stack([np.cos(heading) * length, np.sin(heading) * length, draws[:, 2]], 1)
        self._lengths[i] = np.linalg.norm(leg, axis=1)
        self._legs[i] = leg / self._lengths[i][:, None]
        self._starts[i] = self.home + np.concatenate([[np.zeros(3)], np.cumsum(leg, 0)[:-1]])
        self._leg[i], self._along[i] = 0, 0.0
        self.velocities[i] = c.track_speed * self._legs[i, 0]

    def next_targets(self) -> None:
        """Count a step; the setpoint task moves the target every setpoint_interval, the
        track task's target flies on along its legs (and stops at the last point)."""
        self.steps += 1
        c = self.config
        if c.task == 'track':
            self._fly_track()
        if c.task != 'setpoint':
            return
        for i in np.flatnonzero(self.steps % self.every == 0):
            step = self.rngs[i].uniform(-1.0, 1.0, 4)
            self.targets[i] += c.setpoint_offset * step[:3] * (1.0, 1.0, 0.5)
            self.headings[i] = math.remainder(
                self.headings[i] + math.radians(c.setpoint_heading_deg) * step[3], 2 * math.pi)

    def _fly_track(self) -> None:
        c, rows = self.config, np.arange(self.n)
        flying = self._leg < c.track_legs
        self._along[flying] += c.track_speed / c.control_rate
        ended = flying & (self._along >= self._lengths[rows, np.minimum(self._leg, c.track_legs - 1)])
        self._along[ended] -= self._lengths[rows[ended], self._leg[ended]]
        self._leg[ended] += 1
        last = self._leg >= c.track_legs
        self._along[last] = self._lengths[last, -1]
        leg = np.minimum(self._leg, c.track_legs - 1)
        direction = self._legs[rows, leg]
        self.targets[:] = self._starts[rows, leg] + direction * self._along[:, None]
        self.velocities[:] = np.where(last[:, None], 0.0, c.track_speed * direction)
        self.headings[:] = np.where(last, self.headings, np.arctan2(direction[:, 1],
                                                                     direction[:, 0]))

    def observe(self, states: np.ndarray) -> np.ndarray:
        """The observations (n x 13, float32) of quaternion-layout ``states``."""
        return self.judge(states, self._no_crash)[0]

    def judge(self, states: np.ndarray, crashed: np.ndarray):
        """(observations, rewards, terminated, truncated) after a step of vehicles at
        ``states``, of which ``crashed`` met the ground or the divergence limits."""
        assess(states, self.targets, self.velocities, self.headings, crashed, self._limits,
               self._weights,
               self.config.reward_scale, self._observations, self._rewards, self._crashes)
        crash = self._crashes.copy()
        left = self.config.episode_steps - self.steps + 1     # this step and those after it
        rewards = np.where(crash, self.worst * left, self._rewards)
        truncated = ~crash & (self.steps >= self.config.episode_steps)
        return self._observations.astype(np.float32), rewards, crash, truncated
