"""``hover_hold`` node: an example controller stack built on the linearizer service.

At start it asks ``linearize`` for the full model at each forward speed of its schedule
(hover first), designs one LQR gain per speed (:mod:`.lqr`), and then, on every
``odom`` message, publishes ``cmd_sticks`` stamped with the odometry's time:

* ``setpoint`` (geometry_msgs/PoseStamped, ``odom`` frame, ENU): fly to that position
  and the heading of its orientation, and hold them;
* ``setpoint/velocity`` (geometry_msgs/TwistStamped): ``twist.linear.x`` [m/s] is a
  forward speed along the current heading, 0 up to the schedule's largest speed;
  0 stops and holds.

Until the first design it publishes nothing (the sim holds its own trim).
``hover_hold/redesign`` (std_srvs/Trigger) asks the linearizer again; when it cannot
answer, the controller keeps flying on its last gains and the reply says why.

The control node runs on a single-threaded executor: one control step per odometry,
about a millisecond after it arrives. The service calls, which may wait seconds for a
missing linearizer, belong to a second node (``hover_hold_design``) on a multi-threaded
executor in a thread of its own, so they never delay a control step.
"""
from __future__ import annotations

import math
import threading
import time

import numpy as np
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.clock import Clock, ClockType
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node

from geometry_msgs.msg import PoseStamped, TwistStamped
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.rigid_body import euler_from_quaternion
from heli_dynamics.ros_main import spin
from heli_msgs.msg import StickCommand
from heli_msgs.srv import Linearize
from heli_msgs_py.condition import fill_condition
from heli_msgs_py.frames import enu_to_ned, yaw_enu_from_heading
from heli_msgs_py.linear import matrices_of
from heli_msgs_py.messages import STICK_FIELDS, odometry_state
from nav_msgs.msg import Odometry
from std_srvs.srv import Trigger

from .controller import HoldController
from .lqr import design

#: Wall time [s] to wait for each linearize answer.
ANSWER_TIMEOUT = 5.0


class Designer(Node):
    """Asks ``linearize`` at each schedule speed and designs the gains of ``control``
    (blocking calls, on its own multi-threaded executor)."""

    def __init__(self, control: 'HoverHold'):
        super().__init__(f'{control.get_name()}_design')
        self.control = control
        calls = ReentrantCallbackGroup()
        self.client = self.create_client(Linearize, 'linearize', callback_group=calls)
        self.create_service(Trigger, f'{control.get_name()}/redesign', self.on_redesign,
                            callback_group=calls)
        self.start_timer = self.create_timer(1.0, self.on_start, callback_group=calls,
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.busy = threading.Lock()

    def _linearize(self, speed: float):
        """The design at one schedule speed, from a linearize answer."""
        c = self.control
        request = Linearize.Request(form='full')
        kind = 'hover' if speed == 0.0 else 'airspeed'
        fill_condition(request.condition, kind, parameter_set=c.parameter_set,
                       **({} if speed == 0.0 else {'airspeed': speed}))
        future = self.client.call_async(request)
        deadline = time.monotonic() + ANSWER_TIMEOUT
        while not future.done():
            if time.monotonic() > deadline:
                self.client.remove_pending_request(future)
                raise RuntimeError(f'no answer from linearize within {ANSWER_TIMEOUT:g} s')
            time.sleep(0.002)
        reply = future.result()
        if not reply.success:
            raise RuntimeError(f'linearize at {speed:g} m/s failed: {reply.message}')
        a, b = matrices_of(reply.model)
        return design(speed, a, b, reply.model.state_names, reply.model.x_trim,
                      reply.model.u_trim, c.limits, c.dt)

    def redesign(self) -> str:
        """Design every schedule point and hand them to the controller. RuntimeError says
        why not; the controller then keeps its gains."""
        if not self.client.service_is_ready():
            raise RuntimeError('the linearize service is not available')
        if not self.busy.acquire(blocking=False):
            raise RuntimeError('a design is already running')
        try:
            designs = [self._linearize(speed) for speed in self.control.speeds]
        finally:
            self.busy.release()
        slowest = max(float(np.abs(d.closed_loop).max()) for d in designs)
        if slowest >= 1.0:
            raise RuntimeError(f'a design is unstable (|z| = {slowest:.4f})')
        self.control.install(designs)
        speeds = ', '.join(f'{d.speed:g}' for d in designs)
        return (f'designed {len(designs)} gains at {speeds} m/s; slowest closed-loop pole '
                f'|z| = {slowest:.4f} ({math.log(slowest) / self.control.dt:.3f} 1/s)')

    def on_start(self) -> None:
        """Retry the first design once a second until it succeeds."""
        try:
            text = self.redesign()
        except RuntimeError as err:
            self.get_logger().warn(f'waiting for the linearizer: {err}', throttle_duration_sec=5.0)
            return
        self.start_timer.cancel()
        self.get_logger().info(text)

    def on_redesign(self, request, response):
        """Design again; keep the last gains when it fails."""
        try:
            response.message = self.redesign()
            response.success = True
        except RuntimeError as err:
            response.success = False
            response.message = (f'{err}; keeping the last gains' if self.control.controller
                                else str(err))
        return response


class HoverHold(Node):
    """Thin ROS shell over :class:`~.controller.HoldController`."""

    def __init__(self):
        super().__init__('hover_hold')

        def declare(name, value, text):
            return self.declare_parameter(name, value, ParameterDescriptor(
                description=text, read_only=True)).value
        self.speeds = [float(v) for v in declare(
            'schedule_speeds', [0.0, 2.5, 5.0, 7.5, 10.0, 12.5],
            'forward speeds [m/s] of the gain schedule (level flight)')]
        self.parameter_set = declare('parameter_set', 'gavrilets',
                                     'parameter set of the linear models and control limits')
        self.dt = 1.0 / declare('odom_rate', 50.0, 'rate [Hz] of odom: the control period')
        self.max_speed = declare('max_speed', 2.5, 'reference speed [m/s] towards a setpoint')
        self.max_accel = declare('max_accel', 1.0, 'reference acceleration [m/s^2]')
        self.limits = XCellModel(load_params(self.parameter_set)).input_limits
        self.controller = None
        self.pending = None          # a setpoint that came before the first design
        self.lock = threading.Lock()
        self.last_position = None
        self.pub = self.create_publisher(StickCommand, 'cmd_sticks', 10)
        self.create_subscription(Odometry, 'odom', self.on_odom, 10)
        self.create_subscription(PoseStamped, 'setpoint', self.on_setpoint, 10)
        self.create_subscription(TwistStamped, 'setpoint/velocity', self.on_velocity, 10)
        self.create_timer(1.0, self.on_status, clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.designer = Designer(self)
        self.design_executor = MultiThreadedExecutor(num_threads=2)
        self.design_executor.add_node(self.designer)
        self.design_thread = threading.Thread(target=self._spin_designer, daemon=True)
        self.design_thread.start()

    def _spin_designer(self) -> None:
        try:
            self.design_executor.spin()
        except Exception:  # noqa: BLE001 - the context shutting down ends the thread
            pass

    def install(self, designs) -> None:
        """Fly on ``designs`` from the next control step (called by the designer)."""
        with self.lock:
            if self.controller is None:
                self.controller = HoldController(designs, self.limits, self.dt,
                                                 self.max_speed, self.max_accel)
                if self.pending:
                    self.pending(self.controller)
            else:
                self.controller.designs = sorted(designs, key=lambda d: d.speed)

    def destroy_node(self):
        """Stop the designer's executor and node too."""
        self.design_executor.shutdown(timeout_sec=1.0)
        self.designer.destroy_node()
        return super().destroy_node()

    # control ------------------------------------------------------------------------------
    def on_odom(self, msg) -> None:
        """One control step per odometry message."""
        with self.lock:
            controller = self.controller
        velocity, rates, attitude, position = odometry_state(msg)
        self.last_position = position
        if controller is None:
            return
        states = np.concatenate([velocity, rates, euler_from_quaternion(*attitude)])
        if not np.all(np.isfinite(states)):
            self.get_logger().error('non-finite odometry ignored', throttle_duration_sec=2.0)
            return
        sticks = controller.update(states, position)
        cmd = StickCommand()
        cmd.header.stamp = msg.header.stamp
        for name, value in zip(STICK_FIELDS, sticks):
            setattr(cmd, name, float(value))
        self.pub.publish(cmd)

    def _apply(self, action) -> None:
        with self.lock:
            if self.controller is None:
                self.pending = action
            else:
                action(self.controller)

    def on_setpoint(self, msg) -> None:
        """Position and heading setpoint (ENU) -> NED target and heading."""
        p, q = msg.pose.position, msg.pose.orientation
        values = (p.x, p.y, p.z, q.w, q.x, q.y, q.z)
        if not all(math.isfinite(v) for v in values) or not any((q.w, q.x, q.y, q.z)):
            self.get_logger().warn(f'setpoint ignored: not finite or zero quaternion {values}')
            return
        yaw = euler_from_quaternion(q.w, q.x, q.y, q.z)[2]
        # the ENU yaw <-> NED heading relation is its own inverse
        target, heading = enu_to_ned((p.x, p.y, p.z)), yaw_enu_from_heading(yaw)
        self._apply(lambda c: c.set_position(target, heading))
        self.get_logger().info(f'setpoint ENU ({p.x:.2f}, {p.y:.2f}, {p.z:.2f}) m, '
                               f'heading {math.degrees(heading):.1f} deg')

    def on_velocity(self, msg) -> None:
        """Forward-speed setpoint."""
        speed = msg.twist.linear.x
        if not (math.isfinite(speed) and 0.0 <= speed <= max(self.speeds)):
            self.get_logger().warn(f'velocity setpoint ignored: forward speed must be within '
                                   f'0..{max(self.speeds):g} m/s, got {speed}')
            return
        self._apply(lambda c: c.set_speed(speed))
        self.get_logger().info(f'forward speed setpoint {speed:.2f} m/s')

    def on_status(self) -> None:
        """One line a second: mode and distance from the target."""
        with self.lock:
            controller = self.controller
        if controller is None or self.last_position is None:
            return
        mode = (f'speed {controller.speed_ref:.2f} -> {controller.speed_cmd:g} m/s'
                if controller.speed_cmd is not None else 'position hold')
        self.get_logger().info(f'{mode}; {controller.position_error(self.last_position):.2f} m '
                               'from the target')


def main(args=None):
    """Entry point of ``ros2 run heli_control hover_hold``."""
    return spin(HoverHold, args)
