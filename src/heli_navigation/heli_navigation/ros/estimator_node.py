"""``estimator`` node: the navigation filter on the sim's sensor topics, publishing its
estimate as an autopilot's filter does (../shared/notes/navigation-filters.md).

Subscribes ``imu/data`` (sensor_msgs/Imu: rates and specific force; the message's own
orientation is not used), ``gps/fix`` (NavSatFix) with ``gps/vel``
(TwistWithCovarianceStamped, ENU), ``baro`` (FluidPressure), ``mag`` (MagneticField) and
``/clock``. Publishes ``odom/estimate`` (nav_msgs/Odometry, ``odom_frame`` ENU to
``base_frame`` FLU as REP 105 has them, the filter's covariance in the message) at
``publish_rate`` (default 50 Hz, the controllers' rate; every IMU sample at 100 Hz), and
once a wall second ``/diagnostics`` (the status, test ratios, counts and time-outs of
:mod:`heli_navigation.health`). It publishes no transform: ``odom -> base_link`` is the
sim's (the truth); an estimate's frame beside it would be a second owner of one edge.

Parameters (read-only) the sim has too and must match it: ``parameter_set`` (the field
elevation and temperature offset of the barometer's density), ``origin_latitude_deg``,
``origin_longitude_deg``, ``geoid_height`` (the NED origin the estimate is in) and
``magnetic_date`` (the IGRF-14 field the heading is taken against), ``mag_rate`` (the
magnetometer's rate: its per-sample noise).
"""
from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, Imu, MagneticField, NavSatFix
from std_msgs.msg import Header

from heli_msgs_py.messages import fill_odometry
from heli_msgs_py.sensors import (
    gps_velocity_ned,
    imu_sample,
    magnetic_field_frd,
    navsat_values,
    stamp_seconds,
)
from heli_ros.entry import spin
from heli_ros.parameters import declare

from ..ekf import NavigationFilter
from ..estimator import Estimator
from ..health import health
from ..spec import FilterSpec
from .site import declare_site

#: Sensor topics are streams: keep the latest few (as the sim publishes them).
DEPTH = 10


class EstimatorNode(Node):
    """The filter on the sensor topics."""

    def __init__(self, **node_options):
        super().__init__('estimator', **node_options)

        def fixed(name, value, text, **options):
            return declare(self, name, value, text, read_only=True, **options)

        site = declare_site(self)
        mag_rate = fixed('mag_rate', 50.0, 'the magnetometer\'s rate [Hz] (the sim\'s)',
                         float_range=(1.0, 1000.0))
        publish_rate = fixed('publish_rate', 50.0, 'rate of odom/estimate [Hz of the clock]; '
                             'at most the IMU\'s', float_range=(1.0, 1000.0))
        frames = (fixed('odom_frame', 'odom', 'frame_id of odom/estimate (ENU, REP 105)'),
                  fixed('base_frame', 'base_link', 'child_frame_id of odom/estimate (FLU)'))
        field = site.field_ned
        spec = FilterSpec.from_sensors(mag_period=1.0 / mag_rate,
                                       field_horizontal=math.hypot(field[0], field[1]))

        def make_filter():
            return NavigationFilter(spec, site.origin, field, site.params.field_elevation,
                                    site.params.temperature_offset)

        self.estimator = Estimator(make_filter, 1.0 / publish_rate)
        self.frames = frames
        self.clock = -math.inf
        self.published = 0
        self.odometry = Odometry()
        self.pub = self.create_publisher(Odometry, 'odom/estimate', DEPTH)
        self.diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', DEPTH)
        self.create_subscription(Imu, 'imu/data', self.on_imu, DEPTH)
        self.create_subscription(NavSatFix, 'gps/fix', self.on_fix, DEPTH)
        self.create_subscription(TwistWithCovarianceStamped, 'gps/vel', self.on_velocity, DEPTH)
        self.create_subscription(FluidPressure, 'baro', self.on_baro, DEPTH)
        self.create_subscription(MagneticField, 'mag', self.on_mag, DEPTH)
        self.create_subscription(ClockMsg, '/clock', self.on_clock, DEPTH)
        self.create_timer(1.0, self.on_status, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'navigation filter on imu/data, gps/fix, gps/vel, baro, mag; '
                               f'odom/estimate at {publish_rate:g} Hz')

    def on_clock(self, msg) -> None:
        """The latest /clock [s]: what the diagnostics' time-outs count against; far back,
        the filter restarts."""
        self.clock = stamp_seconds(msg.clock)
        self.estimator.clock(self.clock)

    def on_imu(self, msg) -> None:
        """Predict; publish the estimate when one is due."""
        gyro, accel = imu_sample(msg)
        estimate = self.estimator.imu(stamp_seconds(msg.header.stamp), gyro, accel)
        if estimate is None:
            return
        self.pub.publish(fill_odometry(
            self.odometry, estimate.position, estimate.attitude, estimate.velocity_body,
            estimate.rates, msg.header.stamp, *self.frames, estimate.pose_covariance,
            estimate.twist_covariance))
        self.published += 1

    def on_fix(self, msg) -> None:
        """The position half of a GNSS fix."""
        self.estimator.gnss_fix(stamp_seconds(msg.header.stamp), *navsat_values(msg))

    def on_velocity(self, msg) -> None:
        """The velocity half of a GNSS fix."""
        self.estimator.gnss_velocity(stamp_seconds(msg.header.stamp), gps_velocity_ned(msg))

    def on_baro(self, msg) -> None:
        """A static pressure [Pa]."""
        self.estimator.baro(stamp_seconds(msg.header.stamp), float(msg.fluid_pressure))

    def on_mag(self, msg) -> None:
        """A magnetometer sample."""
        self.estimator.mag(stamp_seconds(msg.header.stamp), magnetic_field_frd(msg))

    def on_status(self) -> None:
        """The filter's health on /diagnostics, once a wall second."""
        now = self.clock if math.isfinite(self.clock) else self.estimator.nav.time
        level, message, values = health(self.estimator, now)
        status = DiagnosticStatus(name=f'{self.get_name()}: navigation filter',
                                  hardware_id='xcell60', level=bytes([level]), message=message,
                                  values=[KeyValue(key=k, value=v) for k, v in values])
        header = Header()
        header.stamp = self.odometry.header.stamp
        self.diagnostics_pub.publish(DiagnosticArray(header=header, status=[status]))


def main(args=None):
    """Entry point of ``ros2 run heli_navigation estimator``."""
    return spin(EstimatorNode, args)
