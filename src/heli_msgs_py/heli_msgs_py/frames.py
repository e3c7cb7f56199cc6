"""Frame conversions between the model's axes and ROS conventions (no rclpy).

The model (the paper) uses earth axes north-east-down (NED) and body axes
forward-right-down (FRD). ROS uses, by REP 103 and REP 105, an ENU world frame
(``odom``: x east, y north, z up) and FLU body frames (``base_link``: x forward,
y left, z up). Quaternions are (w, x, y, z) and rotate body vectors into the world.

* position NED (n, e, d) -> ENU (e, n, -d);
* body vectors FRD (x, y, z) -> FLU (x, -y, -z), for velocities, rates and forces;
* attitude q_ENU<-FLU = q_ENU<-NED * q_NED<-FRD * q_FRD<-FLU.
"""
from __future__ import annotations

import math

import numpy as np

_H = math.sqrt(0.5)
#: Rotation taking NED vectors to ENU (a half turn about the axis (1, 1, 0) / sqrt 2).
Q_ENU_NED = np.array([0.0, _H, _H, 0.0])
#: Rotation taking FLU vectors to FRD (a half turn about x).
Q_FRD_FLU = np.array([0.0, 1.0, 0.0, 0.0])


def quaternion_multiply(a, b) -> np.ndarray:
    """Hamilton product a * b of (w, x, y, z) quaternions."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw])


def ned_to_enu(vector) -> np.ndarray:
    """A vector in NED (north, east, down) as ENU (east, north, up)."""
    n, e, d = vector
    return np.array([e, n, -d])


def frd_to_flu(vector) -> np.ndarray:
    """A body vector in FRD (forward, right, down) as FLU (forward, left, up)."""
    x, y, z = vector
    return np.array([x, -y, -z])


def enu_flu_attitude(qw: float, qx: float, qy: float, qz: float) -> tuple:
    """Q_ENU_NED * (qw, qx, qy, qz) * Q_FRD_FLU as a tuple (unit, w >= 0): the product
    written out, for the publishers (three times faster than the numpy products)."""
    w, x, y, z = -_H * (qw + qz), -_H * (qx + qy), _H * (qy - qx), -_H * (qw - qz)
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    if w < 0.0:
        norm = -norm
    return w / norm, x / norm, y / norm, z / norm


def attitude_ned_frd_to_enu_flu(q_ned_frd) -> np.ndarray:
    """Attitude of the FRD body in NED as the attitude of the FLU body in ENU (unit, w >= 0)."""
    return np.array(enu_flu_attitude(*(float(v) for v in q_ned_frd)))


def yaw_enu_from_heading(psi_ned: float) -> float:
    """ENU yaw [rad] (from east, counter-clockwise) of a NED heading psi (from north, clockwise)."""
    return math.remainder(math.pi / 2.0 - psi_ned, 2.0 * math.pi)


def enu_to_ned(vector) -> np.ndarray:
    """A vector in ENU (east, north, up) as NED (north, east, down)."""
    e, n, u = vector
    return np.array([n, e, -u])


def flu_to_frd(vector) -> np.ndarray:
    """A body vector in FLU (forward, left, up) as FRD (forward, right, down)."""
    return frd_to_flu(vector)


def attitude_enu_flu_to_ned_frd(q_enu_flu) -> np.ndarray:
    """Attitude of the FLU body in ENU as the attitude of the FRD body in NED (unit, w >= 0).

    The inverse of :func:`attitude_ned_frd_to_enu_flu` (both fixed rotations are half turns).
    """
    return attitude_ned_frd_to_enu_flu(q_enu_flu)

