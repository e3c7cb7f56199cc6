"""6-DOF rigid body in body axes (FRD) over a flat NED earth, paper eqs. (3)-(11).

Euler angles (phi, theta, psi, Z-Y-X) serve trim and linearization; the unit
quaternion (w, x, y, z), body to NED, serves simulation at any attitude.
"""
from __future__ import annotations

import math

from ..jit import hot

#: Gain [1/s] of the term that pulls the integrated quaternion back to unit norm.
QUATERNION_NORM_GAIN = 1.0


@hot
def body_accelerations(p, u, v, w, p_rate, q_rate, r_rate, force, moment, gravity_b):
    """Linear [m/s^2] and angular [rad/s^2] accelerations in body axes, eqs. (3)-(8).

    ``force`` and ``moment`` are the aerodynamic totals (N, N m); ``gravity_b`` the
    gravity vector in body axes [m/s^2].
    """
    x, y, z = force
    l, m_, n = moment
    gx, gy, gz = gravity_b
    u_dot = r_rate * v - q_rate * w + x / p.m + gx
    v_dot = p_rate * w - r_rate * u + y / p.m + gy
    w_dot = q_rate * u - p_rate * v + z / p.m + gz
    p_dot = (q_rate * r_rate * (p.I_yy - p.I_zz) + l) / p.I_xx
    q_dot = (p_rate * r_rate * (p.I_zz - p.I_xx) + m_) / p.I_yy
    r_dot = (p_rate * q_rate * (p.I_xx - p.I_yy) + n) / p.I_zz
    return u_dot, v_dot, w_dot, p_dot, q_dot, r_dot


@hot
def gravity_from_euler(g, phi, theta):
    """Gravity in body axes [m/s^2] for roll phi and pitch theta [rad]."""
    ct = math.cos(theta)
    return -g * math.sin(theta), g * math.sin(phi) * ct, g * math.cos(phi) * ct


@hot
def euler_rates(phi, theta, p_rate, q_rate, r_rate):
    """Euler-angle rates [rad/s], eqs. (9)-(11); singular at theta = +-90 deg."""
    sp, cp = math.sin(phi), math.cos(phi)
    ct = math.cos(theta)
    a = q_rate * sp + r_rate * cp
    return p_rate + a * math.tan(theta), q_rate * cp - r_rate * sp, a / ct


@hot
def dcm_from_euler(phi, theta, psi):
    """Rotation matrix body -> NED (rows N, E, D) for Z-Y-X Euler angles [rad]."""
    sf, cf = math.sin(phi), math.cos(phi)
    st, ct = math.sin(theta), math.cos(theta)
    ss, cs = math.sin(psi), math.cos(psi)
    return ((ct * cs, sf * st * cs - cf * ss, cf * st * cs + sf * ss),
            (ct * ss, sf * st * ss + cf * cs, cf * st * ss - sf * cs),
            (-st, sf * ct, cf * ct))


@hot
def dcm_from_quaternion(qw, qx, qy, qz):
    """Rotation matrix body -> NED of a unit quaternion (scalar first)."""
    return ((1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)),
            (2 * (qx * qy + qw * qz), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qw * qx)),
            (2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx * qx + qy * qy)))


@hot
def quaternion_from_euler(phi, theta, psi):
    """Unit quaternion (w, x, y, z) body -> NED of Z-Y-X Euler angles [rad]."""
    cf, sf = math.cos(phi / 2), math.sin(phi / 2)
    ct, st = math.cos(theta / 2), math.sin(theta / 2)
    cs, ss = math.cos(psi / 2), math.sin(psi / 2)
    return (cf * ct * cs + sf * st * ss, sf * ct * cs - cf * st * ss,
            cf * st * cs + sf * ct * ss, cf * ct * ss - sf * st * cs)


@hot
def euler_from_quaternion(qw, qx, qy, qz):
    """Z-Y-X Euler angles (phi, theta, psi) [rad] of a quaternion body -> NED."""
    sin_theta = max(-1.0, min(1.0, 2.0 * (qw * qy - qz * qx)))
    return (math.atan2(2.0 * (qw * qx + qy * qz), 1.0 - 2.0 * (qx * qx + qy * qy)),
            math.asin(sin_theta),
            math.atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz)))


@hot
def quaternion_rates(qw, qx, qy, qz, p_rate, q_rate, r_rate):
    """Quaternion derivative 0.5 q x (0, omega), with a pull back to unit norm."""
    k = QUATERNION_NORM_GAIN * (1.0 - (qw * qw + qx * qx + qy * qy + qz * qz))
    return (0.5 * (-qx * p_rate - qy * q_rate - qz * r_rate) + k * qw,
            0.5 * (qw * p_rate + qy * r_rate - qz * q_rate) + k * qx,
            0.5 * (qw * q_rate + qz * p_rate - qx * r_rate) + k * qy,
            0.5 * (qw * r_rate + qx * q_rate - qy * p_rate) + k * qz)


@hot
def rotate(dcm, x, y, z):
    """dcm @ (x, y, z), for 3x3 nested tuples."""
    a, b, c = dcm
    return (a[0] * x + a[1] * y + a[2] * z, b[0] * x + b[1] * y + b[2] * z,
            c[0] * x + c[1] * y + c[2] * z)
