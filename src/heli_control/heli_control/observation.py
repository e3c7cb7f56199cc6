"""The observation a learned policy flies on (13 numbers), defined once for the
environments (heli_gym) and the policy node, from a quaternion-layout state
(:mod:`heli_dynamics.labels`) and the target.

=====  ==========================================================  =======
index  quantity                                                    unit
=====  ==========================================================  =======
0-2    position error, vehicle minus target, in body axes          m
3-5    velocity error, vehicle minus target, in body axes          m/s
6-8    body rates p, q, r                                          rad/s
9-12   attitude relative to the target heading, w x y z (w >= 0)   -
=====  ==========================================================  =======
"""
from __future__ import annotations

import math

from heli_dynamics.jit import hot
from heli_dynamics.labels import QUAT_W, QUAT_X_N
from heli_dynamics.physics.rigid_body import dcm_from_quaternion

OBSERVATION_SIZE = 13


@hot
def relative_attitude(qw: float, qx: float, qy: float, qz: float, heading: float) -> tuple:
    """Attitude (w, x, y, z) relative to a level attitude at ``heading`` [rad]:
    conj(q_heading) * q, with w >= 0."""
    c, s = math.cos(0.5 * heading), math.sin(0.5 * heading)
    w, x, y, z = c * qw + s * qz, c * qx + s * qy, c * qy - s * qx, c * qz - s * qw
    if w < 0.0:
        return -w, -x, -y, -z
    return w, x, y, z


@hot
def observe(x, target, velocity, heading: float, out) -> None:
    """Fill ``out`` (13) with the observation of state ``x`` flying to ``target`` [m,
    NED], whose velocity is ``velocity`` [m/s, NED] and heading ``heading`` [rad]."""
    qw, qx, qy, qz = x[QUAT_W], x[QUAT_W + 1], x[QUAT_W + 2], x[QUAT_W + 3]
    dcm = dcm_from_quaternion(qw, qx, qy, qz)
    e0, e1, e2 = x[QUAT_X_N] - target[0], x[QUAT_X_N + 1] - target[1], x[QUAT_X_N + 2] - target[2]
    for k in range(3):
        out[k] = dcm[0][k] * e0 + dcm[1][k] * e1 + dcm[2][k] * e2
        out[3 + k] = x[k] - (dcm[0][k] * velocity[0] + dcm[1][k] * velocity[1]
                             + dcm[2][k] * velocity[2])
        out[6 + k] = x[3 + k]
    out[9], out[10], out[11], out[12] = relative_attitude(qw, qx, qy, qz, heading)
