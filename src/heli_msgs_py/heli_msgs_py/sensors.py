"""Sensor and actuator measurements -> sensor_msgs, geometry_msgs and heli_msgs (no rclpy).

The measurements come in the model's axes (NED earth, FRD body, SI, radians); here they
go to the ROS conventions: body vectors FLU (REP 103), earth vectors and covariances ENU,
latitude and longitude in degrees, out-of-range ranges as +-Inf (REP 117). The message
constants are read from the message's own class, so this module imports no interfaces.
"""
from __future__ import annotations

import math

import numpy as np

from .messages import TRUTH_VARIANCE, _flu

#: Variance put on the twist's angular part, which GNSS does not measure [(rad/s)^2]:
#: large, so that a filter fusing the whole covariance gives it no weight.
UNMEASURED_VARIANCE = 1e6


def _diagonal3(variances) -> list:
    a, b, c = (float(v) for v in variances)
    return [a, 0.0, 0.0, 0.0, b, 0.0, 0.0, 0.0, c]


def _enu_variances(ned) -> tuple:
    """Per-axis variances N, E, D as E, N, U."""
    return ned[1], ned[0], ned[2]


def covariance3(variances) -> list:
    """A 3x3 row-major diagonal covariance of three variances; None gives the truth's."""
    return _diagonal3((TRUTH_VARIANCE,) * 3 if variances is None else variances)


def fill_navsat(msg, fix, position_variance_ned, stamp, frame_id: str):
    """sensor_msgs/NavSatFix from a GNSS fix (latitude, longitude [rad], ellipsoid height
    [m]); without a fix: status NO_FIX, NaN position, covariance unknown."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    status = type(msg.status)
    msg.status.service = status.SERVICE_GPS
    if not fix.fix:
        msg.status.status = status.STATUS_NO_FIX
        msg.latitude = msg.longitude = msg.altitude = math.nan
        msg.position_covariance = [0.0] * 9
        msg.position_covariance_type = type(msg).COVARIANCE_TYPE_UNKNOWN
        return msg
    msg.status.status = status.STATUS_FIX
    msg.latitude, msg.longitude = math.degrees(fix.latitude), math.degrees(fix.longitude)
    msg.altitude = fix.height
    msg.position_covariance = covariance3(
        None if position_variance_ned is None else _enu_variances(position_variance_ned))
    msg.position_covariance_type = type(msg).COVARIANCE_TYPE_DIAGONAL_KNOWN
    return msg


def fill_gps_velocity(msg, fix, velocity_variance_ned, stamp, frame_id: str):
    """geometry_msgs/TwistWithCovarianceStamped: the GNSS velocity in ENU (the frame_id
    names the antenna, as GNSS drivers do); angular part unmeasured."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    n, e, d = fix.velocity_ned
    linear = msg.twist.twist.linear
    linear.x, linear.y, linear.z = float(e), float(n), -float(d)
    variances = ((TRUTH_VARIANCE,) * 3 if velocity_variance_ned is None
                 else _enu_variances(velocity_variance_ned))
    if not fix.fix:
        variances = (math.nan,) * 3
    covariance = [0.0] * 36
    for i, value in enumerate(tuple(variances) + (UNMEASURED_VARIANCE,) * 3):
        covariance[7 * i] = float(value)
    msg.twist.covariance = covariance
    return msg


def pressure_values(pressure: float, variance) -> tuple:
    """What :func:`fill_pressure` writes: the pressure [Pa] and its variance [Pa^2]."""
    return float(pressure), TRUTH_VARIANCE if variance is None else float(variance)


def fill_pressure(msg, pressure: float, variance, stamp, frame_id: str):
    """sensor_msgs/FluidPressure: absolute pressure [Pa] and its variance [Pa^2]."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    msg.fluid_pressure, msg.variance = pressure_values(pressure, variance)
    return msg


def magnetic_values(field_frd, variance) -> tuple:
    """What :func:`fill_magnetic` writes: the field FLU [T] and its covariance [T^2]."""
    return _flu(field_frd) + tuple(covariance3(None if variance is None else (variance,) * 3))


def fill_magnetic(msg, field_frd, variance, stamp, frame_id: str):
    """sensor_msgs/MagneticField: the body field FRD [T] in the FLU sensor frame."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    values = magnetic_values(field_frd, variance)
    msg.magnetic_field.x, msg.magnetic_field.y, msg.magnetic_field.z = values[:3]
    msg.magnetic_field_covariance = values[3:]
    return msg


def range_values(kind, distance: float, spec, variance) -> tuple:
    """What :func:`fill_range` writes for message class ``kind`` (its constants): the
    radiation type, field of view [rad], limits [m], the range [m] and its variance."""
    radiation = kind.ULTRASOUND if spec.kind == 'ultrasound' else kind.INFRARED
    return (radiation, float(spec.field_of_view), float(spec.min_range),
            float(spec.max_range), float(distance),
            TRUTH_VARIANCE if variance is None else float(variance))


def fill_range(msg, distance: float, spec, variance, stamp, frame_id: str):
    """sensor_msgs/Range of a downward rangefinder: ``spec`` gives the kind (infrared or
    ultrasound), field of view [rad] and limits [m]; ``distance`` may be +-Inf."""
    msg.header.stamp, msg.header.frame_id = stamp, frame_id
    (msg.radiation_type, msg.field_of_view, msg.min_range, msg.max_range, msg.range,
     msg.variance) = range_values(type(msg), distance, spec, variance)
    return msg


def actuators_values(commands, positions, servo_dynamics: bool) -> tuple:
    """What :func:`fill_actuators` writes after the names: the commands and the achieved
    positions [rad] in input order, and whether the servo dynamics apply."""
    return (tuple(float(v) for v in commands), tuple(float(v) for v in positions),
            bool(servo_dynamics))


def fill_actuators(msg, names, commands, positions, servo_dynamics: bool, stamp):
    """heli_msgs/Actuators: commands and achieved positions [rad] in input order."""
    msg.header.stamp = stamp
    msg.names = list(names)
    command, position, servos = actuators_values(commands, positions, servo_dynamics)
    msg.command, msg.position, msg.servo_dynamics = list(command), list(position), servos
    return msg


# -- messages -> measurements (what a filter or a policy on the sensors reads) ------------

def stamp_seconds(stamp) -> float:
    """A builtin_interfaces/Time as seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def imu_sample(msg) -> tuple:
    """sensor_msgs/Imu -> (rates [rad/s], specific force [m/s^2]), body FRD."""
    w, a = msg.angular_velocity, msg.linear_acceleration
    return (np.array([w.x, -w.y, -w.z], dtype=float), np.array([a.x, -a.y, -a.z], dtype=float))


def magnetic_field_frd(msg) -> np.ndarray:
    """sensor_msgs/MagneticField -> the field, body FRD [T]."""
    f = msg.magnetic_field
    return np.array([f.x, -f.y, -f.z], dtype=float)


def navsat_values(msg) -> tuple:
    """sensor_msgs/NavSatFix -> (latitude, longitude [rad], ellipsoid height [m], fix): a
    fix needs a status of at least STATUS_FIX and finite values in range."""
    lat, lon, height = float(msg.latitude), float(msg.longitude), float(msg.altitude)
    fix = (msg.status.status >= type(msg.status).STATUS_FIX
           and all(math.isfinite(v) for v in (lat, lon, height))
           and abs(lat) <= 90.0 and abs(lon) <= 180.0)
    return math.radians(lat), math.radians(lon), height, bool(fix)


def gps_velocity_ned(msg) -> np.ndarray:
    """geometry_msgs/TwistWithCovarianceStamped (ENU, as :func:`fill_gps_velocity`) ->
    velocity NED [m/s]."""
    v = msg.twist.twist.linear
    return np.array([v.y, v.x, -v.z], dtype=float)
