"""The sim's run-time logic that is not ROS: pacing against wall time, the command
time-out, publish decimation, the status line and the checks of run-time settings.

The ``sim`` node wires these to timers, topics and parameters; everything here runs
and is tested without rclpy. Times are seconds: sim time where it says so, else wall
time from a monotonic clock.
"""
from __future__ import annotations

import math
import time

from .air import MAX_WIND, PROFILES
from .physics.rigid_body import euler_from_quaternion
from .turbulence import LEVELS, MAX_SIGMA

#: Longest wall time [s] of one batch of steps when running as fast as possible.
BATCH_WALL_TIME = 0.02
#: Lag behind the paced clock [s of wall time] after which the pacer stops trying to catch
#: up. (It was 0.25 s of sim time: beyond a factor of 50 one 5-ms tick was already that far
#: behind, every tick resynced and ran nothing, and at 1000 sim time froze.)
MAX_LAG = 0.25
#: Most steps integrated between two looks at the wall clock.
CHUNK_STEPS = 10
#: Wall time [s] a lag keeps the pacer reported as short of its factor.
SHORT_MEMORY = 2.0
#: What the sticks do after the command time-out: back to the trim, or the last command.
HOLD_TRIM, HOLD_LAST = 'hold_trim', 'hold_last'
ON_TIMEOUT = (HOLD_TRIM, HOLD_LAST)
#: Range of ``command_timeout`` [s of sim time]; 0 disables the time-out.
COMMAND_TIMEOUT_RANGE = (0.0, 3600.0)
#: Largest Joy axis index ``joy_axes`` may name (-1: input not mapped).
MAX_JOY_AXIS = 64
#: Largest magnitude of a ``joy_scales`` entry (fraction of the control limit per unit axis).
MAX_JOY_SCALE = 10.0
#: Largest turbulence seed (numpy seeds are any integer >= 0; a ROS integer is 64-bit).
MAX_SEED = 2 ** 63 - 1
#: The air's run-time settings: wind and turbulence.
AIR_SETTINGS = ('wind_speed', 'wind_from_deg', 'wind_profile', 'turbulence', 'turbulence_sigma',
                'turbulence_seed')


class Pacer:
    """How many physics steps of ``dt`` [s] are due to follow the wall clock times the
    real-time factor ``rtf`` (rtf 0: as fast as possible). The caller runs them in
    batches of :meth:`batch`, so a factor the machine cannot reach makes the sim run as
    fast as it can (:attr:`short` says so), never stall."""

    def __init__(self, rtf: float, dt: float, clock=time.monotonic):
        self.rtf, self.dt, self._clock = float(rtf), float(dt), clock
        self._wall = clock()
        self._sim = 0.0
        #: How far behind [s of sim time] the last :meth:`steps_due` found the sim before it
        #: resynced (0: not behind).
        self.lagged = 0.0
        self._last_lag = -math.inf

    @property
    def flat_out(self) -> bool:
        """True when the sim runs as fast as possible."""
        return self.rtf == 0.0

    def resync(self, sim_time: float) -> None:
        """Follow the wall clock from now, at ``sim_time`` (after a reset or a pause)."""
        self._wall, self._sim = self._clock(), sim_time

    @property
    def short(self) -> bool:
        """True when the factor was not achieved within the last SHORT_MEMORY s of wall
        time (the sim then runs as fast as it can)."""
        return self._clock() - self._last_lag < SHORT_MEMORY

    def steps_due(self, sim_time: float) -> int:
        """Whole steps to integrate now. More than :data:`MAX_LAG` of wall time behind, the
        pacer gives up catching up: it resyncs, returns 0 and sets :attr:`lagged`; else
        lagged is 0."""
        behind = self._sim + (self._clock() - self._wall) * self.rtf - sim_time
        self.lagged = 0.0
        if behind > MAX_LAG * max(self.rtf, 1.0):
            self.lagged = behind
            self._last_lag = self._clock()
            self.resync(sim_time)
            return 0
        return max(0, int(behind / self.dt))

    def batch(self):
        """Iterate until :data:`BATCH_WALL_TIME` of clock time has passed: one flat-out batch."""
        deadline = self._clock() + BATCH_WALL_TIME
        while self._clock() < deadline:
            yield

    def chunks(self, sim_time: float):
        """The steps to integrate in one timer tick at ``sim_time``, in counts of at most
        CHUNK_STEPS, for at most BATCH_WALL_TIME of wall time: all that is due (flat out:
        as many as fit)."""
        due = math.inf if self.flat_out else self.steps_due(sim_time)
        for _ in self.batch():
            if due <= 0:
                return
            count = int(min(CHUNK_STEPS, due))
            yield count
            due -= count


class CommandTimeout:
    """After ``timeout`` s of sim time without a stick command, the ``policy`` of
    :data:`ON_TIMEOUT` acts once; 0 disables it. Both may change at run time."""

    def __init__(self, timeout: float, policy: str, now: float = 0.0):
        self.timeout, self.policy = float(timeout), policy
        self.last_command = now
        self.timed_out = False

    def command(self, now: float) -> None:
        """A command arrived at sim time ``now``."""
        self.last_command = now
        self.timed_out = False

    def expires_by(self, now: float) -> bool:
        """True when :meth:`expired` would act at sim time ``now``."""
        return not self.timed_out and self.timeout > 0.0 and now - self.last_command > self.timeout

    def expiry(self) -> float | None:
        """About when [s of sim time] the policy acts next (None: it will not)."""
        return None if self.timed_out or self.timeout <= 0.0 else self.last_command + self.timeout

    def expired(self, now: float) -> str | None:
        """The policy, once, at the first call after the time-out; None otherwise."""
        if not self.expires_by(now):
            return None
        self.timed_out = True
        return self.policy


def first_step_after(step: int, dt: float, near: float, holds) -> int:
    """The first step number after ``step`` whose time (number x ``dt`` [s]) satisfies
    ``holds``, a condition that stays true once it is, searched from about ``near`` [s]."""
    j = max(step + 1, int(near / dt))
    while j > step + 1 and holds((j - 1) * dt):
        j -= 1
    while not holds(j * dt):
        j += 1
    return j


#: Longest common period [steps] of the outputs the Decimator tabulates.
TABLE_LIMIT = 10_000


class Decimator:
    """Which outputs are due at a physics step: each publishes every
    round(physics_rate / rate) steps (at least every step)."""

    def __init__(self, physics_rate: float, rates: dict):
        self.physics_rate = physics_rate
        self.every = {name: max(1, round(physics_rate / rate)) for name, rate in rates.items()}
        self._build()

    def set_rate(self, name: str, rate: float) -> None:
        """Publish ``name`` at ``rate`` [Hz] from now on."""
        self.every[name] = max(1, round(self.physics_rate / rate))
        self._build()

    def _build(self) -> None:
        """The due sets over one common period of all outputs (looked up every step), or
        none when that period is too long to tabulate."""
        period = math.lcm(*self.every.values()) if self.every else 1
        self._table = ([frozenset(n for n, e in self.every.items() if step % e == 0)
                        for step in range(period)] if period <= TABLE_LIMIT else None)

    def steps_to_next(self, step: int) -> int:
        """Steps (>= 1) from physics step number ``step`` to the next one with an output due."""
        return min((every - step % every for every in self.every.values()), default=1)

    def due(self, step: int) -> frozenset:
        """Names of the outputs due at physics step number ``step``."""
        if self._table is not None:
            return self._table[step % len(self._table)]
        return frozenset(name for name, every in self.every.items() if step % every == 0)


class RateMeter:
    """Achieved real-time factor: sim seconds per wall second since the last reading."""

    def __init__(self, sim_time: float = 0.0, clock=time.monotonic):
        self._clock = clock
        self._wall, self._sim = clock(), sim_time

    def read(self, sim_time: float) -> float:
        """The factor since the previous reading; starts the next interval."""
        wall = self._clock()
        factor = (sim_time - self._sim) / max(wall - self._wall, 1e-9)
        self._wall, self._sim = wall, sim_time
        return factor


def status_line(sim_time: float, rtf: float, position_ned, attitude, thrust: float,
                mode: str, short_of: float | None = None) -> str:
    """One human line: sim time [s], achieved real-time factor (and the factor asked for
    when it is ``short_of`` it), ENU position [m], roll/pitch/heading [deg] of the attitude
    quaternion FRD -> NED, main-rotor thrust [N]."""
    north, east, down = position_ned
    phi, theta, psi = (math.degrees(a) for a in euler_from_quaternion(*attitude))
    short = '' if short_of is None else f' (asked {short_of:g}: as fast as it can)'
    return (f't={sim_time:8.2f} s  rtf={rtf:6.2f}{short}  ENU pos=({east:7.2f}, {north:7.2f}, '
            f'{-down:7.2f}) m  roll/pitch/heading=({phi:6.2f}, {theta:6.2f}, {psi:7.2f}) deg  '
            f'T_MR={thrust:6.2f} N  {mode}')


def _finite_numbers(value, count: int, integer: bool = False) -> bool:
    kinds = (int,) if integer else (int, float)
    return (len(value) == count and all(isinstance(v, kinds) and not isinstance(v, bool)
                                        for v in value)
            and all(math.isfinite(v) for v in value))


#: Publish rates [Hz] that may change at run time (the sensors whose noise is discretized
#: at their rate, imu, gps, baro and mag, keep theirs), their range, and the largest
#: real-time factor.
RUN_TIME_RATES = tuple(f'{name}_rate' for name in ('odom', 'clock', 'air_data', 'altimeter',
                                                   'actuators', 'rotor_disc'))
RATE_RANGE = (1.0, 5000.0)
MAX_REAL_TIME_FACTOR = 1000.0


#: Longest frame prefix [characters].
MAX_FRAME_PREFIX = 64


def frame_prefix_error(prefix: str) -> str | None:
    """Why ``prefix`` cannot start TF frame names (letters, digits, _ and /, at most
    MAX_FRAME_PREFIX characters, not starting with /), or None."""
    if (len(prefix) > MAX_FRAME_PREFIX or prefix.startswith('/')
            or any(not (c.isascii() and (c.isalnum() or c in '_/')) for c in prefix)):
        return (f'frame_prefix must be up to {MAX_FRAME_PREFIX} letters, digits, _ and / '
                f'(not starting with /), got {prefix[:MAX_FRAME_PREFIX]!r}')
    return None


def setting_error(name: str, value) -> str | None:
    """Why ``value`` is not acceptable for the run-time setting ``name``, or None.

    Settings: ``command_timeout`` [s], ``on_timeout`` (:data:`ON_TIMEOUT`), ``joy_axes``
    (four axis indices -1..MAX_JOY_AXIS), ``joy_scales`` (four finite numbers within
    +-MAX_JOY_SCALE), ``gps_dropout`` and ``sensor_noise`` (bools), ``real_time_factor`` (0 to
    MAX_REAL_TIME_FACTOR), the rates of :data:`RUN_TIME_RATES` [Hz], and the air's
    (:data:`AIR_SETTINGS`): ``wind_speed`` [m/s], ``wind_from_deg`` [deg], ``wind_profile``,
    ``turbulence`` (a level), ``turbulence_sigma`` [m/s, 0: from the level],
    ``turbulence_seed``. Other names are not run-time settings.
    """
    numeric = {'wind_speed': (0.0, MAX_WIND, 'm/s'), 'wind_from_deg': (0.0, 360.0, 'deg'),
               'turbulence_sigma': (0.0, MAX_SIGMA, 'm/s')}
    if name in numeric:
        low, high, unit = numeric[name]
        if not (isinstance(value, (int, float)) and not isinstance(value, bool)
                and math.isfinite(value) and low <= value <= high):
            return f'{name} must be a number in [{low:g}, {high:g}] {unit}, got {value!r}'
        return None
    choices = {'wind_profile': PROFILES, 'turbulence': tuple(LEVELS)}
    if name in choices:
        if value not in choices[name]:
            return f'{name} must be one of {", ".join(choices[name])}, got {value!r}'
        return None
    if name == 'turbulence_seed':
        if not (isinstance(value, int) and not isinstance(value, bool) and 0 <= value <= MAX_SEED):
            return f'turbulence_seed must be an integer in [0, {MAX_SEED}], got {value!r}'
        return None
    if name == 'command_timeout':
        low, high = COMMAND_TIMEOUT_RANGE
        if not (isinstance(value, (int, float)) and math.isfinite(value) and low <= value <= high):
            return f'command_timeout must be a number of seconds in [{low:g}, {high:g}], got {value!r}'
        return None
    if name == 'on_timeout':
        if value not in ON_TIMEOUT:
            return f'on_timeout must be one of {", ".join(ON_TIMEOUT)}, got {value!r}'
        return None
    if name == 'joy_axes':
        value = list(value)
        if not (_finite_numbers(value, 4, integer=True)
                and all(-1 <= v <= MAX_JOY_AXIS for v in value)):
            return (f'joy_axes must be 4 axis indices in [-1, {MAX_JOY_AXIS}] (collective, pedal, '
                    f'lateral, longitudinal), got {value!r}')
        return None
    if name == 'joy_scales':
        value = list(value)
        if not (_finite_numbers(value, 4) and all(abs(v) <= MAX_JOY_SCALE for v in value)):
            return (f'joy_scales must be 4 finite numbers within +-{MAX_JOY_SCALE:g}, '
                    f'got {value!r}')
        return None
    if name == 'real_time_factor' or name in RUN_TIME_RATES:
        low, high = (0.0, MAX_REAL_TIME_FACTOR) if name == 'real_time_factor' else RATE_RANGE
        if not (isinstance(value, (int, float)) and not isinstance(value, bool)
                and math.isfinite(value) and low <= value <= high):
            unit = '' if name == 'real_time_factor' else ' Hz of sim time'
            return f'{name} must be a number in [{low:g}, {high:g}]{unit}, got {value!r}'
        return None
    if name in ('gps_dropout', 'sensor_noise'):
        if not isinstance(value, bool):
            return f'{name} must be true or false, got {value!r}'
        return None
    return f'{name} is not a run-time setting'
