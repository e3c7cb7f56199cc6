"""The options of the environments, checked: task, rates, episode, air, servos, start,
reward weights and crash limits (SI; degrees only in the names that say so)."""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from heli_dynamics.turbulence import LEVELS

#: The tasks: hold a point in the air, fly random steps of position and heading, or
#: follow a target that flies random waypoints at a speed.
TASKS = ('hover', 'setpoint', 'track')
#: What the learner sees: the truth (heli_control.observation), the vehicle's sensors
#: (heli_gym.sensing) or the truth's observation of the navigation filter's estimate
#: (heli_gym.estimate).
OBSERVATIONS = ('truth', 'sensors', 'estimate')
#: The classic hovering domain's step [s]: the reward is scaled to it, so that a second of
#: flight earns the same at any control rate.
CLASSIC_STEP = 0.1


@dataclass(frozen=True)
class EnvConfig:
    """One environment's options (every one a keyword of ``gymnasium.make``)."""

    task: str = 'hover'
    observation: str = 'truth'       # truth, sensors or estimate
    control_rate: float = 50.0       # [Hz] actions a second; divides physics_rate
    physics_rate: float = 200.0      # [Hz] the sim's RK4 step, as the sim node's default
    episode_seconds: float = 30.0    # [s] then truncated
    altitude: float = 10.0           # [m] of the start and the first target above ground
    turbulence: str = 'none'         # Dryden level (none, light, moderate, severe)
    wind_speed: float = 0.0          # [m/s] steady wind
    wind_from_deg: float = 0.0       # [deg] clockwise from north
    servos: bool = True              # the servo dynamics (the sim node's default)
    sensor_noise: bool = True        # sensors and estimate: noise, biases and errors on
    #                                  (False: they read the truth, with the GNSS latency)
    gps_outage_start: float = 0.0    # [s] into each episode, sensors and estimate: no fix
    gps_outage_seconds: float = 0.0  # [s] from then (0: none), as the sim's gps_dropout
    start_position_sigma: float = 0.5   # [m] per axis, the start's offset from the target
    start_velocity_sigma: float = 0.2   # [m/s] per axis
    setpoint_interval: float = 5.0   # [s] between the setpoint task's steps
    setpoint_offset: float = 3.0     # [m] largest step per axis (half of it in height)
    setpoint_heading_deg: float = 90.0  # [deg] largest heading step
    track_speed: float = 3.0         # [m/s] of the track task's target along its legs
    track_legs: int = 6              # legs of the track, each 0.5 to 1.5 track_leg_length
    track_leg_length: float = 10.0   # [m] mean leg
    weight_position: float = 1.0     # reward weights of the squared errors
    weight_velocity: float = 1.0
    weight_rates: float = 1.0
    weight_attitude: float = 1.0
    crash_position: float = 20.0     # [m] position error that ends an episode as a crash
    crash_speed: float = 10.0        # [m/s]
    crash_rate: float = 4.0 * math.pi   # [rad/s]
    crash_tilt_deg: float = 30.0     # [deg] of the body's z axis from the vertical
    randomize: str = ''              # a campaign spec (YAML) whose distributions draw each
    #                                  episode's vehicle (heli_gym.randomize); '': none

    @property
    def outage(self) -> tuple:
        """(start, end) [s of each episode] of the GNSS outage."""
        return (self.gps_outage_start, self.gps_outage_start + self.gps_outage_seconds)

    @property
    def control_every(self) -> int:
        """Physics steps per action."""
        return int(round(self.physics_rate / self.control_rate))

    @property
    def episode_steps(self) -> int:
        """Actions per episode before truncation."""
        return int(round(self.episode_seconds * self.control_rate))

    @property
    def reward_scale(self) -> float:
        """The reward's factor: one control step over the classic domain's 0.1 s."""
        return 1.0 / (self.control_rate * CLASSIC_STEP)


#: Each option's bounds (inclusive); the booleans and the names are checked apart.
_BOUNDS = {'control_rate': (1.0, 1000.0), 'physics_rate': (10.0, 2000.0),
           'episode_seconds': (0.1, 36000.0), 'altitude': (1.0, 1000.0),
           'wind_speed': (0.0, 20.0), 'wind_from_deg': (-360.0, 360.0),
           'start_position_sigma': (0.0, 10.0), 'start_velocity_sigma': (0.0, 5.0),
           'setpoint_interval': (0.1, 3600.0), 'setpoint_offset': (0.0, 10.0),
           'setpoint_heading_deg': (0.0, 180.0), 'track_speed': (0.0, 8.0),
           'track_leg_length': (1.0, 200.0), 'weight_position': (0.0, 1e6),
           'weight_velocity': (0.0, 1e6), 'weight_rates': (0.0, 1e6),
           'weight_attitude': (0.0, 1e6), 'crash_position': (0.1, 1e3),
           'crash_speed': (0.1, 100.0), 'crash_rate': (0.1, 50.0), 'crash_tilt_deg': (1.0, 90.0),
           'gps_outage_start': (0.0, 36000.0), 'gps_outage_seconds': (0.0, 36000.0)}


def make_config(**options) -> EnvConfig:
    """An EnvConfig from keyword options; ValueError naming the first bad one."""
    known = {f.name for f in fields(EnvConfig)}
    unknown = sorted(set(options) - known)
    if unknown:
        raise ValueError(f'unknown option {unknown[0]!r}: the options are {", ".join(sorted(known))}')
    for name, value in options.items():
        if name == 'task':
            if value not in TASKS:
                raise ValueError(f'task must be one of {", ".join(TASKS)}, got {value!r:.40}')
        elif name == 'observation':
            if value not in OBSERVATIONS:
                raise ValueError(f'observation must be one of {", ".join(OBSERVATIONS)}, '
                                 f'got {value!r:.40}')
        elif name == 'turbulence':
            if value not in LEVELS:
                raise ValueError(f'turbulence must be one of {", ".join(LEVELS)}, got {value!r:.40}')
        elif name in ('servos', 'sensor_noise'):
            if not isinstance(value, bool):
                raise ValueError(f'{name} must be true or false, got {value!r:.40}')
        elif name == 'randomize':
            if not isinstance(value, str) or len(value) > 4096 or '\0' in value:
                raise ValueError(f'randomize must be the path of a campaign spec, got {value!r:.60}')
        elif name == 'track_legs':
            if isinstance(value, bool) or not isinstance(value, int) or not 1 <= value <= 100:
                raise ValueError(f'track_legs must be an integer from 1 to 100, got {value!r:.40}')
        else:
            low, high = _BOUNDS[name]
            if isinstance(value, bool) or not isinstance(value, (int, float)) \
                    or not (math.isfinite(value) and low <= value <= high):
                raise ValueError(f'{name} must be a number from {low:g} to {high:g}, got {value!r:.40}')
    values: dict[str, Any] = {k: (float(v) if k in _BOUNDS else v) for k, v in options.items()}
    config = EnvConfig(**values)
    ratio = config.physics_rate / config.control_rate
    if abs(ratio - round(ratio)) > 1e-9:
        raise ValueError(f'control_rate {config.control_rate:g} Hz must divide physics_rate '
                         f'{config.physics_rate:g} Hz')
    return config
