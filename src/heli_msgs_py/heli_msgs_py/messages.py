"""Vehicle state <-> nav_msgs/Odometry, sensor_msgs/Imu; sticks <-> StickCommand (no rclpy).

Positions NED, body vectors FRD and the attitude of FRD in NED (the model's axes) go
through :mod:`.frames` to REP 103/105 (odom ENU, base_link FLU), and back. The values are ground truth,
exact to the integration error, so covariances are a small diagonal
(:data:`TRUTH_VARIANCE`), not zero: by the sensor_msgs/Imu convention an all-zero
covariance means "unknown".
"""
from __future__ import annotations

import math

import numpy as np

from .frames import (
    attitude_enu_flu_to_ned_frd,
    enu_flu_attitude,
    enu_to_ned,
    flu_to_frd,
)

#: Variance put on the diagonal of every covariance (SI units squared).
TRUTH_VARIANCE = 1e-9
#: Stick fields of heli_msgs/StickCommand in the model's input order (eq. 47).
STICK_FIELDS = ('collective', 'pedal', 'lateral', 'longitudinal')


def _diagonal(n: int) -> tuple:
    return tuple(TRUTH_VARIANCE if i % (n + 1) == 0 else 0.0 for i in range(n * n))


#: The truth covariances, built once (a message field takes the same values every time).
TRUTH_COVARIANCE_3, TRUTH_COVARIANCE_6 = _diagonal(3), _diagonal(6)


def _set_xyz(target, values) -> None:
    target.x, target.y, target.z = (float(v) for v in values)


def _flu(frd) -> tuple:
    x, y, z = frd
    return float(x), -float(y), -float(z)


def odometry_values(position_ned, attitude, velocity_frd, rates_frd) -> tuple:
    """What :func:`fill_odometry` writes, in the message's order: the ENU position [m], the
    FLU-in-ENU orientation (x, y, z, w), the FLU velocity [m/s] and rates [rad/s]."""
    n, e, d = position_ned
    w, x, y, z = enu_flu_attitude(*attitude)
    return ((float(e), float(n), -float(d), x, y, z, w) + _flu(velocity_frd)
            + _flu(rates_frd))


def fill_odometry(msg, position_ned, attitude, velocity_frd, rates_frd, stamp, frame_id: str,
                  child_frame_id: str, pose_covariance=TRUTH_COVARIANCE_6,
                  twist_covariance=TRUTH_COVARIANCE_6):
    """Odometry of ``child_frame_id`` in ``frame_id``: position [m] NED, attitude quaternion
    (w, x, y, z) FRD -> NED, body velocity [m/s] and rates [rad/s] FRD; the covariances
    (36 values each, ENU pose and FLU twist) default to the truth's."""
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.child_frame_id = child_frame_id
    v = odometry_values(position_ned, attitude, velocity_frd, rates_frd)
    pose, twist = msg.pose.pose, msg.twist.twist
    pose.position.x, pose.position.y, pose.position.z = v[0:3]
    o = pose.orientation
    o.x, o.y, o.z, o.w = v[3:7]
    twist.linear.x, twist.linear.y, twist.linear.z = v[7:10]
    twist.angular.x, twist.angular.y, twist.angular.z = v[10:13]
    msg.pose.covariance = pose_covariance
    msg.twist.covariance = twist_covariance
    return msg


def imu_values(attitude, rates_frd, specific_force_frd, covariances=None) -> tuple:
    """What :func:`fill_imu` writes: the ENU orientation (x, y, z, w), the FLU rates
    [rad/s] and specific force [m/s^2], and the three covariances (the truth's small
    diagonal for None)."""
    w, x, y, z = enu_flu_attitude(*attitude)
    return ((x, y, z, w), _flu(rates_frd), _flu(specific_force_frd),
            covariances or (TRUTH_COVARIANCE_3,) * 3)


def fill_imu(msg, attitude, rates_frd, specific_force_frd, stamp, frame_id: str,
             covariances=None):
    """REP 145 IMU: orientation in ENU, body rates [rad/s] and specific force [m/s^2] in the
    FLU IMU frame, from the attitude FRD -> NED and FRD body vectors. ``covariances``:
    (orientation, angular velocity, linear acceleration) as 9-element row-major lists;
    None gives the truth's small diagonal."""
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    q, rates, accel, (c_q, c_w, c_a) = imu_values(attitude, rates_frd, specific_force_frd,
                                                  covariances)
    o = msg.orientation
    o.x, o.y, o.z, o.w = q
    _set_xyz(msg.angular_velocity, rates)
    _set_xyz(msg.linear_acceleration, accel)
    msg.orientation_covariance = c_q
    msg.angular_velocity_covariance = c_w
    msg.linear_acceleration_covariance = c_a
    return msg


def _enu(ned) -> tuple:
    n, e, d = ned
    return float(e), float(n), -float(d)


def air_data_values(data, vortex_ring: bool) -> tuple:
    """What :func:`fill_air_data` writes, in the message's order: the wind and the
    turbulence ENU [m/s], the turbulence rates [rad/s] and the air velocity [m/s] FLU, the
    airspeed, density, static pressure, temperature and height, the vortex ring flag."""
    return (_enu(data.wind) + _enu(data.turbulence) + _flu(data.turbulence_rates)
            + _flu(data.air_velocity)
            + (float(data.airspeed), float(data.density), float(data.pressure),
               float(data.temperature), float(data.height), bool(vortex_ring)))


def fill_air_data(msg, data, vortex_ring: bool, stamp, frame_id: str, child_frame_id: str):
    """Fill a heli_msgs/AirData from the model's air data (NED world and FRD body vectors,
    SI; see heli_dynamics.air.AirData): world vectors to ENU, body vectors to FLU."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    msg.child_frame_id = child_frame_id
    v = air_data_values(data, vortex_ring)
    for k, vector in enumerate((msg.wind, msg.turbulence, msg.turbulence_rates,
                                msg.air_velocity)):
        vector.x, vector.y, vector.z = v[3 * k:3 * k + 3]
    (msg.airspeed, msg.density, msg.static_pressure, msg.temperature, msg.height_above_ground,
     msg.vortex_ring_state) = v[12:]
    return msg


def odometry_state(msg) -> tuple:
    """The inverse of :func:`fill_odometry`: (body velocity FRD [m/s], body rates FRD
    [rad/s], attitude quaternion (w, x, y, z) of FRD in NED, position NED [m])."""
    twist, pose = msg.twist.twist, msg.pose.pose
    o, p = pose.orientation, pose.position
    return (flu_to_frd((twist.linear.x, twist.linear.y, twist.linear.z)),
            flu_to_frd((twist.angular.x, twist.angular.y, twist.angular.z)),
            attitude_enu_flu_to_ned_frd((o.w, o.x, o.y, o.z)), enu_to_ned((p.x, p.y, p.z)))


def sticks_from_msg(msg) -> np.ndarray:
    """The four stick inputs [rad] of a StickCommand in model order; ValueError if not finite."""
    values = np.array([float(getattr(msg, name)) for name in STICK_FIELDS])
    bad = [name for name, value in zip(STICK_FIELDS, values) if not math.isfinite(value)]
    if bad:
        raise ValueError(f'StickCommand {", ".join(bad)} not finite: {values.tolist()}')
    return values


def fill_sticks(msg, sticks, stamp=None):
    """Set a StickCommand from the four inputs [rad] in model order (the inverse of
    :func:`sticks_from_msg`) and, when given, its header stamp; returns it."""
    if len(sticks) != len(STICK_FIELDS):
        raise ValueError(f'expected {len(STICK_FIELDS)} stick values, got {len(sticks)}')
    if stamp is not None:
        msg.header.stamp = stamp
    for name, value in zip(STICK_FIELDS, sticks):
        setattr(msg, name, float(value))
    return msg


def sticks_from_joy(axes, mapping, scales, trim, limits) -> np.ndarray:
    """Stick inputs [rad] from sensor_msgs/Joy axes: trim + scale * axis * limit per input.

    ``mapping`` gives the axis index of each input in model order (-1: not mapped, hold trim).
    """
    out = np.array(trim, dtype=float)
    for i, (index, scale) in enumerate(zip(mapping, scales)):
        if 0 <= index < len(axes):
            value = float(axes[index])
            if not math.isfinite(value):
                raise ValueError(f'Joy axis {index} not finite: {value}')
            out[i] = trim[i] + scale * value * limits[i]
    return out
