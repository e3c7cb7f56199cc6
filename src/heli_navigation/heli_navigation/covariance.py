"""The filter's error covariance as nav_msgs/Odometry carries it: 6x6 row-major, pose in
the world frame ENU (x, y, z, then rotations about its fixed x, y, z axes), twist in the
body frame FLU (linear, then angular), REP 103/105.

The error state (:mod:`.ekf`) has the position error NED, the velocity error NED and the
attitude error as a small rotation in body FRD axes. First order: the world-frame
rotation error is ``C dtheta`` (C the body FRD -> NED matrix); the body velocity
``v_b = C^T v`` errs by ``C^T dv + [v_b x] dtheta``; the rates ``gyro - b_g`` err by
``-d b_g`` and the gyro's white noise (``rate_variance``, per sample)."""
from __future__ import annotations

import numpy as np

from .ekf import BG, N_ERROR, THETA, P, V
from .kernels import skew

#: NED -> ENU (a proper rotation: it maps rotation vectors as it maps vectors).
NED_TO_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
#: FRD -> FLU.
FRD_TO_FLU = np.diag([1.0, -1.0, -1.0])


def _row_major(matrix: np.ndarray) -> list:
    symmetric = 0.5 * (matrix + matrix.T)
    return [float(v) for v in symmetric.ravel()]


def pose_covariance(covariance: np.ndarray, c: np.ndarray, position_floor=np.zeros(3)) -> list:
    """Position ENU [m^2] and world-axis rotation [rad^2] covariance, 36 values; the
    position's variances gain ``position_floor`` [m, 1 sigma, N E D]: errors the filter
    does not model (:attr:`FilterSpec.position_drift`)."""
    h = np.zeros((6, N_ERROR))
    h[0:3, P] = NED_TO_ENU
    h[3:6, THETA] = NED_TO_ENU @ c
    out = h @ covariance @ h.T
    out[0:3, 0:3] += np.diag(NED_TO_ENU ** 2 @ np.asarray(position_floor) ** 2)
    return _row_major(out)


def twist_covariance(covariance: np.ndarray, c: np.ndarray, velocity_body,
                     rate_variance: float) -> list:
    """Body FLU velocity [m^2/s^2] and rate [rad^2/s^2] covariance, 36 values."""
    h = np.zeros((6, N_ERROR))
    h[0:3, V] = FRD_TO_FLU @ c.T
    h[0:3, THETA] = FRD_TO_FLU @ skew(velocity_body)
    h[3:6, BG] = -FRD_TO_FLU
    out = h @ covariance @ h.T
    out[3:6, 3:6] += rate_variance * np.eye(3)
    return _row_major(out)
