"""``policy`` node: a learned policy (a file of :mod:`..mlp`, as ``heli train`` exports)
flies the vehicle: on every ``odom`` message it builds the policy's observation
(:mod:`..observation`, the environments' own) against its target and publishes
``cmd_sticks`` stamped with the odometry's time.

Parameters (read-only): ``policy_file`` (default: the hover policy installed with this
package), ``target`` (ENU position [m] in the odom frame, three numbers; empty: where the
first odometry flown on is) and ``heading_deg`` (the target's heading from north [deg];
NaN: the first odometry's), ``odom_topic`` (the odometry flown on, default ``odom``, as
hover_hold's), ``odom_frame``, ``base_frame`` and ``odom_max_age`` (the
odometry gate of hover_hold, :class:`~..odom_gate.OdomGate`, at the policy's control
rate). A policy of the ``estimate`` observation (trained in heli_gym on a navigation
filter's estimate) flies on the estimator's odometry: ``odom_topic:=odom/estimate``.

A policy of the ``sensors`` observation flies on the sensor topics instead (``imu/data``,
``gps/fix`` with ``gps/vel``, ``baro``, ``mag``): the observation of
:mod:`..sensed` (heli_gym's own) from their newest readings, one action at the first IMU
sample of each control period once the barometer's and magnetometer's of its stamp are in
(stamped with the sample's time); the sim's site parameters
(``parameter_set``, ``origin_latitude_deg``, ``origin_longitude_deg``, ``geoid_height``,
``magnetic_date``) and ``gps_latency`` must match the sim's. Run the sim's IMU at the
policy's control rate (``imu_rate:=50``) to give it the noise per sample it trained
with. A policy file that cannot be read, has the wrong shapes or non-finite weights
stops the node at start with the reason (exit 2). Odometry the gate refuses (another rate
than the policy's control rate among its reasons), an IMU sample older than
``odom_max_age`` behind /clock, or input that is not finite gets no command (the sim's
command time-out then holds its trim); a non-finite stick is never published.
"""
from __future__ import annotations

import math
import os

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import TwistWithCovarianceStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import FluidPressure, Imu, MagneticField, NavSatFix

from heli_dynamics import labels
from heli_dynamics.physics.rigid_body import euler_from_quaternion
from heli_dynamics.sensors.gnss import GnssSpec
from heli_msgs.msg import StickCommand
from heli_msgs_py.frames import attitude_enu_flu_to_ned_frd, enu_to_ned
from heli_msgs_py.messages import fill_sticks, odometry_state
from heli_msgs_py.sensors import (
    gps_velocity_ned,
    imu_sample,
    magnetic_field_frd,
    navsat_values,
    stamp_seconds,
)
from heli_navigation.ros.site import declare_site
from heli_ros.entry import spin
from heli_ros.parameters import declare, declare_topic

from ..mlp import MlpPolicy
from ..observation import OBSERVATION_SIZE, observe
from ..odom_gate import MAX_AGE_RANGE, ODOM_TOPIC_TEXT, OdomGate
from ..sensed import SENSED_SIZE, SensedReadings

#: The hover policy installed with this package (docs/gym.md says how it was made).
DEFAULT_POLICY = 'hover_ppo.npz'


def installed_policy(name: str = DEFAULT_POLICY) -> str:
    """The path of a policy installed with heli_control (share/heli_control/policies)."""
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('heli_control'), 'policies', name)


class PolicyFlight(Node):
    """Thin ROS shell over :class:`~..mlp.MlpPolicy`."""

    def __init__(self):
        super().__init__('policy')

        def fixed(name, value, text, **options):
            return declare(self, name, value, text, read_only=True, **options)
        path = fixed('policy_file', '', 'policy file (.npz of heli train); empty: the hover '
                     'policy installed with heli_control')
        try:
            self.policy = MlpPolicy(path or installed_policy())
        except ValueError as err:
            raise SystemExit(f'policy: {err}') from None
        target = fixed('target', [0.0], 'target position ENU [m] in odom_frame (x, y, z); '
                       '[] or one number: where the first odometry flown on is')
        self.heading = fixed('heading_deg', math.nan, 'target heading from north [deg]; NaN: '
                             "the first odometry's")
        if len(target) == 3:
            if not all(math.isfinite(v) and abs(v) < 1e6 for v in target):
                raise SystemExit(f'policy: target must be three finite numbers, got {target}')
            self.target: np.ndarray | None = np.asarray(enu_to_ned(target), dtype=float)
        elif len(target) <= 1:
            self.target = None
        else:
            raise SystemExit(f'policy: target must be three numbers (x, y, z), got {len(target)}')
        if math.isfinite(self.heading):
            if abs(self.heading) > 360.0:
                raise SystemExit(f'policy: heading_deg must lie in [-360, 360], got {self.heading}')
            self.heading = math.radians(self.heading)
        elif not math.isnan(self.heading):
            raise SystemExit('policy: heading_deg must be finite or NaN')
        self.max_age = fixed('odom_max_age', 0.5, 'oldest odometry (or IMU sample) flown on, '
                             'behind /clock [s of sim time]', float_range=MAX_AGE_RANGE)
        self.flown = 0
        self.pub = self.create_publisher(StickCommand, 'cmd_sticks', 10)
        if self.policy.observation == 'sensors':
            self._start_sensors()
        else:
            self._start_odometry(fixed)
        self.create_subscription(ClockMsg, '/clock', self.on_clock, 10)
        self.create_timer(1.0, self.on_status, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'flying {path or installed_policy()} at '
                               f'{self.policy.control_rate:g} Hz on the '
                               f'{self.policy.observation} observation '
                               f'({self.policy.provenance[:200]})')

    def _start_odometry(self, fixed) -> None:
        """The truth or estimate observation: one action per odometry the gate accepts."""
        self.odom_topic = declare_topic(self, 'odom_topic', 'odom', ODOM_TOPIC_TEXT)
        self.gate = OdomGate(fixed('odom_frame', 'odom', 'frame of odom'),
                             fixed('base_frame', 'base_link', 'child frame of odom'),
                             1.0 / self.policy.control_rate, self.max_age)
        self.state = np.zeros(len(labels.QUATERNION_STATES))
        self.observation = np.zeros(OBSERVATION_SIZE)
        self.still = np.zeros(3)
        # compile (or load) the observation now, not at the first odometry
        observe(self.state, self.still, self.still, 0.0, self.observation)
        self.create_subscription(Odometry, self.odom_topic, self.on_odom, 10)

    def _start_sensors(self) -> None:
        """The sensors observation (:mod:`..sensed`): the sensor topics' newest readings,
        one action at the first IMU sample of each control period."""
        site = declare_site(self)
        latency = declare(self, 'gps_latency', GnssSpec.latency, "the GNSS fixes' latency "
                          "[s] (the sim's): a fix was measured this long before its stamp",
                          read_only=True, float_range=(0.0, 1.0))
        self.readings = SensedReadings(site.origin, latency, site.params,
                                       self.policy.control_rate)
        self.gate = None
        self.clock = -math.inf
        self.observation = np.zeros(SENSED_SIZE)
        readings, pairs = self.readings, self.readings.pairs
        self.create_subscription(Imu, 'imu/data', self.on_imu, 10)
        self.create_subscription(NavSatFix, 'gps/fix', lambda m: readings.gnss(
            pairs.add_position(stamp_seconds(m.header.stamp), *navsat_values(m))), 10)
        self.create_subscription(TwistWithCovarianceStamped, 'gps/vel', lambda m: readings.gnss(
            pairs.add_velocity(stamp_seconds(m.header.stamp), gps_velocity_ned(m))), 10)
        self.create_subscription(FluidPressure, 'baro', lambda m: self._act_on(readings.baro(
            stamp_seconds(m.header.stamp), float(m.fluid_pressure))), 10)
        self.create_subscription(MagneticField, 'mag', lambda m: self._act_on(readings.mag(
            stamp_seconds(m.header.stamp), magnetic_field_frd(m))), 10)

    def on_clock(self, msg) -> None:
        """The latest /clock, against which odometry (or an IMU sample) is stale."""
        self.clock = stamp_seconds(msg.clock)
        if self.gate is not None:
            self.gate.clock = self.clock

    def on_imu(self, msg) -> None:
        """An IMU sample of the sensors observation (the action waits for the barometer
        and magnetometer samples of its stamp: :class:`..sensed.SensedReadings`)."""
        rates, force = imu_sample(msg)
        o = msg.orientation
        attitude = attitude_enu_flu_to_ned_frd((o.w, o.x, o.y, o.z))
        if not (np.all(np.isfinite(rates)) and np.all(np.isfinite(force))
                and np.all(np.isfinite(attitude))):
            self.get_logger().error('non-finite IMU sample ignored', throttle_duration_sec=2.0)
            return
        self._act_on(self.readings.imu(stamp_seconds(msg.header.stamp), rates, force,
                                       attitude))

    def _act_on(self, sample) -> None:
        """One action for the IMU ``sample`` the readings say is ready (None: none)."""
        if sample is None or self.clock - sample[0] > self.max_age:
            return
        if self.target is None:
            self.target = self.readings.fix[0:3].copy()
        if math.isnan(self.heading):
            self.heading = euler_from_quaternion(*sample[3])[2]
        self.readings.observe(sample, self.target, self.heading, self.observation)
        sec, nanosec = divmod(int(round(sample[0] * 1e9)), 10**9)
        self._act(Time(sec=sec, nanosec=nanosec))

    def on_odom(self, msg) -> None:
        """One action per odometry message the gate accepts."""
        stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
        refusal = self.gate.refusal(msg.header.frame_id, msg.child_frame_id, stamp)
        if refusal is not None:
            self.get_logger().warn(f'odometry not flown on: {refusal}', throttle_duration_sec=2.0)
            return
        velocity, rates, attitude, position = odometry_state(msg)
        x = self.state
        x[labels.VELOCITY], x[labels.RATES] = velocity, rates
        x[labels.ATTITUDE], x[labels.POSITION_NED] = attitude, position
        if not np.all(np.isfinite(x)):
            self.get_logger().error('non-finite odometry ignored', throttle_duration_sec=2.0)
            return
        if self.target is None:
            self.target = x[labels.POSITION_NED].copy()
        if math.isnan(self.heading):
            self.heading = euler_from_quaternion(*x[labels.ATTITUDE])[2]
        observe(x, self.target, self.still, self.heading, self.observation)
        self._act(msg.header.stamp)

    def _act(self, stamp) -> None:
        """The policy's sticks for :attr:`observation`, published stamped ``stamp``."""
        # float32, as the environments give it (the policy trained on those numbers)
        sticks = self.policy.sticks(self.policy.act(self.observation.astype(np.float32)))
        if not np.all(np.isfinite(sticks)):      # finite weights and inputs make none; kept
            self.get_logger().error('non-finite sticks not published', throttle_duration_sec=2.0)
            return
        self.flown += 1
        self.pub.publish(fill_sticks(StickCommand(), sticks, stamp))

    def on_status(self) -> None:
        """Once a wall second: count odom's publishers; one line: distance from the target."""
        if self.gate is not None:
            self.gate.publishers = self.count_publishers(self.odom_topic)
        if self.flown:
            error = float(np.linalg.norm(self.observation[0:3]))
            self.get_logger().info(f'{self.flown} actions; {error:.2f} m from the target')


def main(args=None):
    """Entry point of ``ros2 run heli_control policy``."""
    return spin(PolicyFlight, args)
