"""Inertial measurement unit at the CG: gyro, accelerometer and the attitude of its filter.

Each axis reads truth x (1 + scale factor) through a fixed misalignment, plus a bias
(turn-on plus Gauss-Markov, :class:`.noise.Bias`) plus white noise, clipped to the
full-scale range. Defaults are PX4's Gazebo-classic IMU of the iris model (ADIS16448
figures) before PX4 commit 70683dc (2025-03): see docs/sensors.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..jit import hot
from .noise import BLOCK, Bias, white_sigma

G0 = 9.80665


@dataclass(frozen=True)
class ImuSpec:
    """IMU error parameters (SI). Densities per sqrt(Hz); biases per axis."""

    gyro_noise_density: float = 1.8665e-4    # rad/s/sqrt(Hz), PX4 iris.sdf (ADIS16448)
    gyro_bias_walk: float = 3.8785e-5        # rad/s^2/sqrt(Hz), same
    gyro_bias_tau: float = 1000.0            # s, PX4 gazebo_imu_plugin.h
    gyro_turn_on_bias: float = 0.0087        # rad/s (1 sigma), PX4 iris.sdf
    accel_noise_density: float = 1.86e-3     # m/s^2/sqrt(Hz), PX4 iris.sdf
    accel_bias_walk: float = 6.0e-3          # m/s^3/sqrt(Hz), same
    accel_bias_tau: float = 300.0            # s, PX4 gazebo_imu_plugin.h
    accel_turn_on_bias: float = 0.196        # m/s^2 (1 sigma), PX4 iris.sdf
    scale_factor: float = 0.0                # 1 sigma, fraction (optional, off by default)
    misalignment: float = 0.0                # rad, 1 sigma per axis (optional, off)
    gyro_range: float = math.radians(2000.0)  # rad/s, a common MEMS full scale (choice)
    accel_range: float = 16.0 * G0           # m/s^2, same
    #: Attitude error of the IMU's own filter (roll, pitch, yaw) [rad, 1 sigma] and its
    #: correlation time [s]: a choice (MEMS AHRS class, 0.5 deg level, 2 deg heading).
    attitude_sigma: tuple = (math.radians(0.5), math.radians(0.5), math.radians(2.0))
    attitude_tau: float = 30.0

    def variances(self, period: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-sample error variances of gyro, accelerometer and attitude (3 each, SI^2)
        at a sample ``period`` [s]: white noise plus the settled bias."""
        gyro = (white_sigma(self.gyro_noise_density, period) ** 2
                + Bias.sigma(self.gyro_turn_on_bias, self.gyro_bias_walk, self.gyro_bias_tau) ** 2)
        accel = (white_sigma(self.accel_noise_density, period) ** 2
                 + Bias.sigma(self.accel_turn_on_bias, self.accel_bias_walk,
                              self.accel_bias_tau) ** 2)
        return np.full(3, gyro), np.full(3, accel), np.square(self.attitude_sigma)


def _axes_matrix(scale: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """(I + diag(scale)) times the small rotation of ``angles`` (x, y, z) [rad]."""
    x, y, z = angles
    rotation = np.array([[1.0, -z, y], [z, 1.0, -x], [-y, x, 1.0]])
    return np.diag(1.0 + scale) @ rotation


@hot
def reading(rates, force, attitude, error, gyro_range: float, accel_range: float, out) -> None:
    """One sample into ``out``: gyro [rad/s] (0:3) and accelerometer [m/s^2] (3:6), the
    true ``rates`` and specific ``force`` (FRD, through the axes already) plus the
    sample's ``error`` (gyro 0:3, accelerometer 3:6), clipped to the full scales, and the
    attitude quaternion (6:10, w x y z) of ``attitude`` followed by the small body
    rotation error[6:9] [rad], renormalized."""
    for k in range(3):
        out[k] = min(max(rates[k] + error[k], -gyro_range), gyro_range)
        out[3 + k] = min(max(force[k] + error[3 + k], -accel_range), accel_range)
    x2, y2, z2 = 0.5 * error[6], 0.5 * error[7], 0.5 * error[8]
    w1, x1, y1, z1 = attitude[0], attitude[1], attitude[2], attitude[3]
    w = w1 - x1 * x2 - y1 * y2 - z1 * z2
    x = w1 * x2 + x1 + y1 * z2 - z1 * y2
    y = w1 * y2 - x1 * z2 + y1 + z1 * x2
    z = w1 * z2 + x1 * y2 - y1 * x2 + z1
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    out[6], out[7], out[8], out[9] = w / norm, x / norm, y / norm, z / norm


class Imu:
    """One IMU sampled every ``period`` [s]; with ``noisy`` False it reads the truth."""

    def __init__(self, spec: ImuSpec, period: float, rng: np.random.Generator, noisy: bool):
        self.spec, self.period, self.noisy = spec, float(period), noisy
        self._rng = rng
        self._errors = np.empty((0, 9))
        self._next = BLOCK
        turn_on = rng.standard_normal((5, 3))
        s = spec
        self.gyro_bias = Bias(s.gyro_turn_on_bias, s.gyro_bias_walk, s.gyro_bias_tau, period,
                              turn_on[0])
        self.accel_bias = Bias(s.accel_turn_on_bias, s.accel_bias_walk, s.accel_bias_tau,
                               period, turn_on[1])
        self.attitude_error = Bias.settled(s.attitude_sigma, s.attitude_tau, period, turn_on[2])
        self.axes = _axes_matrix(s.scale_factor * turn_on[3], s.misalignment * turn_on[4])
        self._exact_axes = s.scale_factor == 0.0 and s.misalignment == 0.0
        self._gyro_white = white_sigma(s.gyro_noise_density, period)
        self._accel_white = white_sigma(s.accel_noise_density, period)

    def _refill(self) -> None:
        """The errors of the next BLOCK samples (they do not depend on the truth): rows of
        gyro [rad/s], accelerometer [m/s^2] and attitude [rad] errors, 3 each."""
        n = self._rng.standard_normal((BLOCK, 15))
        self._errors = np.hstack((
            self.gyro_bias.series(n[:, 0:3]) + self._gyro_white * n[:, 3:6],
            self.accel_bias.series(n[:, 6:9]) + self._accel_white * n[:, 9:12],
            self.attitude_error.series(n[:, 12:15])))
        self._next = 0

    def measure(self, rates_frd, specific_force_frd, attitude) -> tuple:
        """(body rates [rad/s], specific force [m/s^2], both FRD, and the attitude quaternion
        FRD -> NED) as the IMU reads the true ones."""
        if not self.noisy:
            return (np.asarray(rates_frd, dtype=float), np.asarray(specific_force_frd, dtype=float),
                    np.asarray(attitude, dtype=float))
        if self._next == BLOCK:
            self._refill()
        error = self._errors[self._next]
        self._next += 1
        rates = np.asarray(rates_frd, dtype=float)
        force = np.asarray(specific_force_frd, dtype=float)
        if not self._exact_axes:
            rates, force = self.axes @ rates, self.axes @ force
        out = np.empty(10)
        reading(rates, force, np.asarray(attitude, dtype=float), error, self.spec.gyro_range,
                self.spec.accel_range, out)
        return out[0:3], out[3:6], out[6:10]
