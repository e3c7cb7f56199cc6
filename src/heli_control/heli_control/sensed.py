"""The observation of a policy that flies on the vehicle's own sensors (21 numbers),
defined once for the environments (heli_gym's ``observation="sensors"``) and the policy
node (which reads it from the sim's sensor topics), from the sensors' readings and the
target. Axes: "heading axes" are x along the target's heading, y to its right, z down.

=====  =====================================================================  ======
index  quantity                                                               unit
=====  =====================================================================  ======
0-2    GNSS position minus the target, heading axes (the newest fix)          m
3-5    GNSS velocity minus the target's, heading axes                         m/s
6      age of that fix: now minus when it was measured                        s
7-9    gyro: body rates p, q, r (FRD)                                          rad/s
10-12  accelerometer: specific force (FRD)                                    m/s^2
13-16  the IMU's attitude relative to the target heading, w x y z (w >= 0)    -
17     barometric height minus the target's: the pressure difference over     m
       rho g at the target's height (the ISA)
18-20  magnetometer: the field in body axes FRD                               uT
=====  =====================================================================  ======
"""
from __future__ import annotations

import math

import numpy as np

from heli_dynamics.physics.atmosphere import isa

from .observation import relative_attitude

SENSED_SIZE = 21
#: Microtesla per tesla: the magnetometer's unit in the observation.
MICROTESLA = 1e6


def height_error(pressure: float, target_height: float, field_elevation: float,
                 temperature_offset: float, g: float) -> float:
    """The barometer's height above the target's [m]: the ISA's pressure at the target's
    height above the field minus ``pressure`` [Pa], over rho g there."""
    _, at_target, density = isa(field_elevation + target_height, temperature_offset)
    return (at_target - pressure) / (density * g)


def sensed_observation(fix, now: float, rates, force, attitude, height: float, field,
                       target, velocity, heading: float, out) -> None:
    """Fill ``out`` (21) from the newest GNSS fix ``fix`` (position NED [m], velocity NED
    [m/s], the time it was measured [s]), the time ``now`` [s], the IMU's rates [rad/s],
    specific force [m/s^2] (FRD) and attitude (w, x, y, z, FRD -> NED), the height error
    of :func:`height_error` [m] and the magnetometer's field [T, FRD], flying to ``target``
    [m, NED] whose velocity is ``velocity`` [m/s, NED] at ``heading`` [rad]."""
    c, s = math.cos(heading), math.sin(heading)
    e = np.asarray(fix[0:3]) - target
    v = np.asarray(fix[3:6]) - velocity
    out[0:6] = (c * e[0] + s * e[1], -s * e[0] + c * e[1], e[2],
                c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2])
    out[6] = now - fix[6]
    out[7:10], out[10:13] = rates, force
    out[13:17] = relative_attitude(*attitude, heading)
    out[17] = height
    out[18:21] = MICROTESLA * np.asarray(field)


class SensedReadings:
    """The newest reading of each sensor topic as a node receives them, and when the policy
    acts: on the first IMU sample of each control period of the clock (periods counted
    from 0, as the sim decimates its topics), once the barometer's and the magnetometer's
    samples of its stamp are in too (the sim publishes a stamp's GNSS fix before them), or,
    when they do not come (sensors at other rates), as the next IMU sample arrives.
    ``origin`` (:class:`heli_dynamics.sensors.gnss.Origin`) places the fixes in NED;
    ``latency`` [s] dates a fix before its stamp; ``params`` gives the field elevation,
    temperature offset and g of the barometer's height."""

    def __init__(self, origin, latency: float, params, control_rate: float):
        from heli_navigation.gnss_pair import GnssPairs
        self.origin, self.params, self.period = origin, params, 1.0 / control_rate
        self.pairs = GnssPairs(latency)
        self.fix: np.ndarray | None = None        # N E D [m], vN vE vD [m/s], measured [s]
        self.pressure: float | None = None
        self.field: np.ndarray | None = None
        self.stamps = {'baro': -math.inf, 'mag': -math.inf}
        self.pending: tuple | None = None         # (stamp, rates, force, attitude) to act on
        self.last_period = -1

    def gnss(self, fix) -> None:
        """A paired fix (:class:`heli_dynamics.sensors.gnss.GnssFix`), kept when it is one."""
        if fix is None or not fix.fix:
            return
        import pymap3d
        o = self.origin
        ned = pymap3d.geodetic2ned(fix.latitude, fix.longitude, fix.height, o.latitude,
                                   o.longitude, o.height, deg=False)
        value = np.array([*ned, *fix.velocity_ned, fix.time], dtype=float)
        if np.all(np.isfinite(value)):
            self.fix = value

    def baro(self, stamp: float, pressure: float) -> tuple | None:
        """A static pressure [Pa] (a non-finite one is not kept); the sample to act on."""
        if math.isfinite(pressure):
            self.pressure, self.stamps['baro'] = float(pressure), stamp
        return self._complete()

    def mag(self, stamp: float, field) -> tuple | None:
        """A field [T, FRD] (a non-finite one is not kept); the sample to act on."""
        field = np.asarray(field, dtype=float)
        if np.all(np.isfinite(field)):
            self.field, self.stamps['mag'] = field, stamp
        return self._complete()

    def imu(self, stamp: float, rates, force, attitude) -> tuple | None:
        """An IMU sample; the sample to act on now: a pending one that a newer sample ends
        the wait of, or this one when it is due and complete."""
        flushed, self.pending = self.pending, None
        period = math.floor((stamp + 1e-6) / self.period)
        if period > self.last_period:
            self.last_period = period
            self.pending = (stamp, rates, force, attitude)
        if flushed is not None and self.has_read():
            return flushed
        return self._complete()

    def has_read(self) -> bool:
        """Whether every sensor has given a reading (a fix among them)."""
        return self.fix is not None and self.pressure is not None and self.field is not None

    def _complete(self) -> tuple | None:
        ready = self.pending
        if ready is None or not self.has_read():
            return None
        if min(self.stamps.values()) < ready[0] - 1e-9:
            return None
        self.pending = None
        return ready

    def observe(self, sample: tuple, target, heading: float, out) -> None:
        """Fill ``out`` (21) for ``sample`` (of :meth:`imu`, :meth:`baro` or :meth:`mag`)
        flying to ``target`` (NED, at rest) at ``heading``."""
        p = self.params
        assert self.pressure is not None and self.fix is not None    # has_read() was true
        height = height_error(self.pressure, -target[2], p.field_elevation,
                              p.temperature_offset, p.g)
        stamp, rates, force, attitude = sample
        sensed_observation(self.fix, stamp, rates, force, attitude, height, self.field,
                           target, np.zeros(3), heading, out)
