"""The navigation filter's per-sample arithmetic, compiled like the vehicle's step
(:func:`heli_dynamics.jit.hot`; ``HELI_JIT=0`` runs it as plain Python): the strapdown
prediction with its covariance, one scalar update in Joseph form, and the reset of the
error into the nominal state. Arrays are updated in place. The error state's layout is
:mod:`.ekf`'s: dp, dv, dtheta (body axes), d bias_gyro, d bias_accel (15)."""
from __future__ import annotations

import math

import numpy as np

from heli_dynamics.jit import hot
from heli_dynamics.physics.rigid_body import dcm_from_quaternion

N_ERROR = 15


@hot
def skew(x) -> np.ndarray:
    """The cross-product matrix of a 3-vector."""
    out = np.zeros((3, 3))
    out[0, 1], out[0, 2], out[1, 2] = -x[2], x[1], -x[0]
    out[1, 0], out[2, 0], out[2, 1] = x[2], -x[1], x[0]
    return out


@hot
def quaternion_product(a, b) -> np.ndarray:
    """Hamilton product ``a (x) b`` of two quaternions (scalar first)."""
    aw, ax, ay, az = a[0], a[1], a[2], a[3]
    bw, bx, by, bz = b[0], b[1], b[2], b[3]
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])


@hot
def rotation_quaternion(angle) -> np.ndarray:
    """The unit quaternion of the rotation vector ``angle`` [rad]."""
    size = math.sqrt(angle[0] ** 2 + angle[1] ** 2 + angle[2] ** 2)
    if size < 1e-12:
        return np.array([1.0, 0.5 * angle[0], 0.5 * angle[1], 0.5 * angle[2]])
    k = math.sin(0.5 * size) / size
    return np.array([math.cos(0.5 * size), k * angle[0], k * angle[1], k * angle[2]])


@hot
def dcm(attitude) -> np.ndarray:
    """The body -> NED matrix of a quaternion, as an array."""
    c = dcm_from_quaternion(attitude[0], attitude[1], attitude[2], attitude[3])
    out = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            out[i, j] = c[i][j]
    return out


@hot
def turn(attitude, angle) -> None:
    """``attitude`` turned by the body-axis rotation vector ``angle`` [rad], normalized."""
    q = quaternion_product(attitude, rotation_quaternion(angle))
    attitude[:] = q / math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)


@hot
def predict(position, velocity, attitude, covariance, rate, force, dt: float, g: float,
            noise) -> None:
    """One IMU sample: bias-corrected ``rate`` [rad/s] and ``force`` [m/s^2] (FRD) over
    ``dt`` [s]; ``noise`` holds the densities of the accelerometer, the gyro and their
    bias walks (the process noise, integrated over dt)."""
    c = dcm(attitude)
    acceleration = c @ force
    acceleration[2] += g
    for k in range(3):
        position[k] += velocity[k] * dt + 0.5 * acceleration[k] * dt * dt
        velocity[k] += acceleration[k] * dt
    turn(attitude, rate * dt)
    f = np.eye(N_ERROR)
    f[0:3, 3:6] += np.eye(3) * dt
    f[3:6, 6:9] -= (c @ skew(force)) * dt
    f[3:6, 12:15] -= c * dt
    f[6:9, 6:9] -= skew(rate) * dt
    f[6:9, 9:12] -= np.eye(3) * dt
    p = f @ covariance @ f.T
    for k in range(3):
        p[3 + k, 3 + k] += noise[0] ** 2 * dt
        p[6 + k, 6 + k] += noise[1] ** 2 * dt
        p[9 + k, 9 + k] += noise[2] ** 2 * dt
        p[12 + k, 12 + k] += noise[3] ** 2 * dt
    covariance[:, :] = p


@hot
def scalar_update(covariance, row, innovation: float, variance: float) -> np.ndarray:
    """One scalar measurement ``row`` (its innovation and variance) fused into
    ``covariance`` (Joseph form); returns the error-state correction."""
    ph = covariance @ row
    gain = ph / (row @ ph + variance)
    keep = np.eye(N_ERROR) - np.outer(gain, row)
    covariance[:, :] = keep @ covariance @ keep.T + variance * np.outer(gain, gain)
    return gain * innovation


@hot
def inject(position, velocity, attitude, gyro_bias, accel_bias, error) -> None:
    """The error-state ``error`` added into the nominal state."""
    position += error[0:3]
    velocity += error[3:6]
    turn(attitude, error[6:9])
    gyro_bias += error[9:12]
    accel_bias += error[12:15]
