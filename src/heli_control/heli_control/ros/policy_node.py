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
filter's estimate) flies on the estimator's odometry: ``odom_topic:=odom/estimate``. A
policy file that cannot be read, has the wrong shapes or non-finite weights, or flies on
the sensors observation (this node reads odometry), stops the node at start with the
reason (exit 2). Odometry the gate refuses (another rate than the policy's control
rate among its reasons) or that is not finite gets no command (the sim's command time-out then
holds its trim); a non-finite stick is never published.
"""
from __future__ import annotations

import math
import os

import numpy as np
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg

from heli_dynamics import labels
from heli_dynamics.physics.rigid_body import euler_from_quaternion
from heli_msgs.msg import StickCommand
from heli_msgs_py.frames import enu_to_ned
from heli_msgs_py.messages import fill_sticks, odometry_state
from heli_ros.entry import spin
from heli_ros.parameters import declare, declare_topic

from ..mlp import MlpPolicy
from ..observation import OBSERVATION_SIZE, observe
from ..odom_gate import MAX_AGE_RANGE, ODOM_TOPIC_TEXT, OdomGate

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
        if self.policy.observation not in ('truth', 'estimate'):
            raise SystemExit(f'policy: this node flies policies of the truth or the estimate '
                             f'observation (odometry), not {self.policy.observation}')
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
        odom_rate = self.policy.control_rate
        self.odom_topic = declare_topic(self, 'odom_topic', 'odom', ODOM_TOPIC_TEXT)
        self.gate = OdomGate(fixed('odom_frame', 'odom', 'frame of odom'),
                             fixed('base_frame', 'base_link', 'child frame of odom'),
                             1.0 / odom_rate,
                             fixed('odom_max_age', 0.5, 'oldest odom flown on, behind /clock '
                                   '[s of sim time]', float_range=MAX_AGE_RANGE))
        self.state = np.zeros(len(labels.QUATERNION_STATES))
        self.observation = np.zeros(OBSERVATION_SIZE)
        self.still = np.zeros(3)
        # compile (or load) the observation now, not at the first odometry
        observe(self.state, self.still, self.still, 0.0, self.observation)
        self.flown = 0
        self.pub = self.create_publisher(StickCommand, 'cmd_sticks', 10)
        self.create_subscription(Odometry, self.odom_topic, self.on_odom, 10)
        self.create_subscription(ClockMsg, '/clock', self.on_clock, 10)
        self.create_timer(1.0, self.on_status, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(f'flying {path or installed_policy()} at {odom_rate:g} Hz '
                               f'({self.policy.provenance[:200]})')

    def on_clock(self, msg) -> None:
        """The latest /clock, against which odometry is stale."""
        self.gate.clock = msg.clock.sec + msg.clock.nanosec * 1e-9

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
        # float32, as the environments give it (the policy trained on those numbers)
        sticks = self.policy.sticks(self.policy.act(self.observation.astype(np.float32)))
        if not np.all(np.isfinite(sticks)):      # finite weights and inputs make none; kept
            self.get_logger().error('non-finite sticks not published', throttle_duration_sec=2.0)
            return
        self.flown += 1
        self.pub.publish(fill_sticks(StickCommand(), sticks, msg.header.stamp))

    def on_status(self) -> None:
        """Once a wall second: count odom's publishers; one line: distance from the target."""
        self.gate.publishers = self.count_publishers(self.odom_topic)
        if self.flown:
            error = float(np.linalg.norm(self.observation[0:3]))
            self.get_logger().info(f'{self.flown} actions; {error:.2f} m from the target')


def main(args=None):
    """Entry point of ``ros2 run heli_control policy``."""
    return spin(PolicyFlight, args)
