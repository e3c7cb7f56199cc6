"""GNSS receiver: geodetic position and NED velocity with noise, a slow correlated
position error, a latency, and dropouts on demand.

Position error = white noise + a first-order Gauss-Markov error per axis (the slow
wander of a real fix); velocity error = white noise. A fix measured at time t is
delivered at t + latency. Positions go to WGS-84 latitude, longitude and ellipsoid height
through pymap3d from the origin of the local NED frame. Defaults and their sources are in
docs/sensors.md.
"""
from __future__ import annotations

import collections
import math
from dataclasses import dataclass

import numpy as np
import pymap3d

from .noise import Bias, NormalStream


@dataclass(frozen=True)
class Origin:
    """Geodetic origin of the sim's NED frame: latitude, longitude [rad] and height above
    the WGS-84 ellipsoid [m] of the ground point under the start."""

    latitude: float
    longitude: float
    height: float

    def __post_init__(self):
        if not (abs(self.latitude) <= math.pi / 2 and abs(self.longitude) <= math.pi
                and math.isfinite(self.height)):
            raise ValueError(f'origin must have |latitude| <= 90 deg, |longitude| <= 180 deg '
                             f'and a finite height, got {math.degrees(self.latitude)} deg, '
                             f'{math.degrees(self.longitude)} deg, {self.height} m')


@dataclass(frozen=True)
class GnssSpec:
    """GNSS error parameters (SI); horizontal figures per axis, 1 sigma."""

    latency: float = 0.1                 # s, ArduPilot SITL SIM_GPS1_LAG_MS 100
    horizontal_white: float = 0.2        # m, choice (see docs/sensors.md)
    vertical_white: float = 0.4          # m, choice
    horizontal_drift: float = 0.7        # m, Gauss-Markov settled deviation, choice
    vertical_drift: float = 1.5          # m, choice
    drift_tau: float = 60.0              # s, PX4 gazebo_gps_plugin.h correlation time
    horizontal_velocity: float = 0.05    # m/s, choice (u-blox M8 class)
    vertical_velocity: float = 0.1       # m/s, choice

    def position_variance(self) -> np.ndarray:
        """Per-axis variance of the position error, N, E, D [m^2]."""
        return np.array([self.horizontal_white ** 2 + self.horizontal_drift ** 2] * 2
                        + [self.vertical_white ** 2 + self.vertical_drift ** 2])

    def velocity_variance(self) -> np.ndarray:
        """Per-axis variance of the velocity error, N, E, D [(m/s)^2]."""
        return np.array([self.horizontal_velocity ** 2] * 2 + [self.vertical_velocity ** 2])


@dataclass(frozen=True)
class GnssFix:
    """One delivered fix: measured at ``time`` [s]; latitude, longitude [rad], ellipsoid
    height [m] (NaN without a fix), velocity NED [m/s]."""

    time: float
    fix: bool
    latitude: float
    longitude: float
    height: float
    velocity_ned: tuple


class Gnss:
    """One receiver sampled every ``period`` [s]; with ``noisy`` False it reads the truth
    (the latency stays: it is timing, not noise)."""

    def __init__(self, spec: GnssSpec, origin: Origin, period: float,
                 rng: np.random.Generator, noisy: bool):
        self.spec, self.origin, self.noisy = spec, origin, noisy
        self.dropout = False
        self._normals = NormalStream(rng, 9)
        drift = [spec.horizontal_drift] * 2 + [spec.vertical_drift]
        self._drift = Bias.settled(drift, spec.drift_tau, period, rng.standard_normal(3))
        self._white = np.array([spec.horizontal_white] * 2 + [spec.vertical_white])
        self._velocity_white = np.sqrt(spec.velocity_variance())
        self._pending: collections.deque = collections.deque()

    def measure(self, time: float, position_ned, velocity_ned) -> None:
        """Take a fix of the true position [m] and velocity [m/s] (NED) at ``time`` [s]; it
        is delivered by :meth:`release` ``latency`` seconds later."""
        position = np.asarray(position_ned, dtype=float)
        velocity = np.asarray(velocity_ned, dtype=float)
        if self.noisy:
            n = self._normals.next()
            position = position + self._drift.advance(n[0:3]) + self._white * n[3:6]
            velocity = velocity + self._velocity_white * n[6:9]
        if self.dropout:
            fix = GnssFix(time, False, math.nan, math.nan, math.nan, (math.nan,) * 3)
        else:
            o = self.origin
            lat, lon, h = pymap3d.ned2geodetic(*position, o.latitude, o.longitude, o.height,
                                               deg=False)
            fix = GnssFix(time, True, float(lat), float(lon), float(h),
                          tuple(float(v) for v in velocity))
        self._pending.append(fix)

    def release(self, time: float) -> GnssFix | None:
        """The newest fix whose latency has passed by ``time`` [s] (older ones are
        dropped, as a receiver's serial line would overwrite them), or None."""
        ready = None
        while self.due_by(time):
            ready = self._pending.popleft()
        return ready

    def due_by(self, time: float) -> bool:
        """True when a fix waits whose latency has passed by ``time`` [s]."""
        # a hair of tolerance: sample times are multiples of the physics step
        return bool(self._pending) and self._pending[0].time + self.spec.latency <= time + 1e-9

    def next_release(self) -> float | None:
        """When [s] the oldest waiting fix is due (None: none waits)."""
        return self._pending[0].time + self.spec.latency if self._pending else None

    def reset(self) -> None:
        """Forget the fixes in flight (the vehicle jumped)."""
        self._pending.clear()
