"""The navigation filter's noise settings and limits, from the sensor models' own specs.

Process noise: the IMU's white-noise densities and bias random walks
(:class:`heli_dynamics.sensors.imu.ImuSpec`: PX4's iris.sdf, an ADIS16448), per sample
``sigma^2 = density^2 / dt`` integrated over dt. Initial bias uncertainty: the IMU's
turn-on bias (1 sigma). Measurement noise: GNSS position (white and drift) and velocity
(:class:`~heli_dynamics.sensors.gnss.GnssSpec`), barometer (white and drift, in Pa,
:class:`~heli_dynamics.sensors.barometer.BaroSpec`) and the magnetometer's heading from
its noise density at its rate (:class:`~heli_dynamics.sensors.magnetometer.MagSpec`).

Gates, in standard deviations of the innovation, are PX4 EKF2's defaults
(``EKF2_GPS_P_GATE`` 5, ``EKF2_GPS_V_GATE`` 5, ``EKF2_BARO_GATE`` 5, ``EKF2_HDG_GATE``
2.6 rounded to 3, ``EKF2_MAG_GATE`` 3) and the time without horizontal aiding after which
the solution is no longer valid is ``EKF2_NOAID_TOUT`` 5 s (../shared/notes/
navigation-filters.md, section 1).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from heli_dynamics.sensors.barometer import BaroSpec
from heli_dynamics.sensors.gnss import GnssSpec
from heli_dynamics.sensors.imu import ImuSpec
from heli_dynamics.sensors.magnetometer import MagSpec

#: The heading noise floor [rad]: the field's direction is known to the IGRF's accuracy
#: and the hover's downwash and servos disturb a real magnetometer (a choice, 1 deg).
HEADING_FLOOR = math.radians(1.0)
#: Pressure change per metre of height near sea level [Pa/m] (ISA: 1.225 kg/m^3 x g), for
#: the barometer's drift in metres.
BARO_PASCAL_PER_METRE = 12.0


@dataclass(frozen=True)
class FilterSpec:
    """Noise settings (SI, 1 sigma) and limits of the navigation filter."""

    gyro_noise: float            # rad/s/sqrt(Hz)
    accel_noise: float           # m/s^2/sqrt(Hz)
    gyro_bias_walk: float        # rad/s^2/sqrt(Hz)
    accel_bias_walk: float       # m/s^3/sqrt(Hz)
    gyro_bias: float             # rad/s, initial uncertainty
    accel_bias: float            # m/s^2, initial uncertainty
    gps_position: np.ndarray     # m, N E D
    gps_velocity: np.ndarray     # m/s, N E D
    gps_latency: float           # s
    baro_pressure: float         # Pa
    heading: float               # rad
    #: m, N E D: the part of the position measurements' error that drifts (the fixes'
    #: horizontal drift, correlated over a minute; the barometer's, over five): fused as if
    #: white, the filter cannot see it, so the reported position covariance adds it
    #: (without it the filter said 0.09 m after 25 s of fixes whose error against the
    #: truth is 0.7 m per axis)
    position_drift: np.ndarray = field(default_factory=lambda: np.zeros(3))
    position_gate: float = 5.0   # SD, EKF2_GPS_P_GATE
    velocity_gate: float = 5.0   # SD, EKF2_GPS_V_GATE
    height_gate: float = 5.0     # SD, EKF2_BARO_GATE
    heading_gate: float = 3.0    # SD, EKF2_MAG_GATE
    no_aid_timeout: float = 5.0  # s, EKF2_NOAID_TOUT
    gyro_range: float = math.inf   # rad/s: a reading at it is saturated
    accel_range: float = math.inf  # m/s^2
    max_step: float = 0.1        # s: a longer IMU gap is integrated as this (and counted)

    @classmethod
    def from_sensors(cls, imu: ImuSpec = ImuSpec(), gps: GnssSpec = GnssSpec(),
                     baro: BaroSpec = BaroSpec(), mag: MagSpec = MagSpec(),
                     mag_period: float = 0.02, field_horizontal: float = 2e-5) -> 'FilterSpec':
        """The settings of the sensor models' specs (the defaults: the sim's); the heading
        noise is the magnetometer's per-sample noise over the field's horizontal strength
        ``field_horizontal`` [T], at least :data:`HEADING_FLOOR`."""
        mag_sigma = mag.noise_density / math.sqrt(mag_period)
        return cls(imu.gyro_noise_density, imu.accel_noise_density, imu.gyro_bias_walk,
                   imu.accel_bias_walk, imu.gyro_turn_on_bias, imu.accel_turn_on_bias,
                   np.sqrt(gps.position_variance()), np.sqrt(gps.velocity_variance()),
                   gps.latency, math.sqrt(baro.variance()),
                   max(HEADING_FLOOR, mag_sigma / field_horizontal),
                   np.array([gps.horizontal_drift] * 2 + [baro.drift / BARO_PASCAL_PER_METRE]),
                   gyro_range=imu.gyro_range, accel_range=imu.accel_range)
