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
