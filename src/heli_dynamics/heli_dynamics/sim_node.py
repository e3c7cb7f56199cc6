"""``sim`` node: flies the X-Cell 60 and publishes odom, imu/data and /clock in sim time.

A thin ROS shell over :class:`heli_dynamics.simulator.Simulator`. Topics and services
(relative names, so a namespace moves them):

* publishes ``odom`` (nav_msgs/Odometry), ``imu/data`` (sensor_msgs/Imu, REP 145),
  ``/clock`` (rosgraph_msgs/Clock);
* subscribes ``cmd_sticks`` (heli_msgs/StickCommand) and ``joy`` (sensor_msgs/Joy);
* serves ``~/reset`` (heli_msgs/Reset), ``~/step`` (heli_msgs/Step, lockstep mode) and
  ``~/pause`` (std_srvs/SetBool).

Parameters are declared with descriptions and ranges (``ros2 param describe``); a YAML
file such as ``config/sim.yaml`` sets them with ``--ros-args --params-file``.
"""
from __future__ import annotations

import math
import time

from builtin_interfaces.msg import Time
from nav_msgs.msg import Odometry
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, Joy
from std_srvs.srv import SetBool

from heli_msgs.msg import StickCommand
from heli_msgs.srv import Reset, Step
from heli_msgs_py.condition import condition_fields
from heli_msgs_py.messages import fill_imu, fill_odometry, sticks_from_joy, sticks_from_msg

from . import simulator
from .condition import FlightCondition
from .model import XCellModel
from .params import ParameterError, load_params
from .rigid_body import euler_from_quaternion
from .ros_main import spin

#: Longest wall time one timer callback integrates before it lets other callbacks run [s].
BATCH_WALL_TIME = 0.02
#: Lag behind real time [s of sim time] after which the sim stops trying to catch up.
MAX_LAG = 0.25
#: Throttle of repeated warnings about bad commands [s of wall time].
WARN_PERIOD = 2.0


def _float_range(low, high):
    return [FloatingPointRange(from_value=float(low), to_value=float(high), step=0.0)]


def stamp_of(seconds: float) -> Time:
    """builtin_interfaces/Time of a sim time [s]."""
    sec = int(math.floor(seconds))
    return Time(sec=sec, nanosec=min(int(round((seconds - sec) * 1e9)), 999_999_999))


class SimNode(Node):
    """Publishes the simulated vehicle and takes stick commands."""

    def __init__(self):
        super().__init__('sim')
        self._declare_parameters()
        gp = self.get_parameter
        try:
            model = XCellModel(load_params(gp('parameter_set').value))
        except ParameterError as err:
            raise SystemExit(f'sim: {err}') from err
        self.sim = simulator.Simulator(model, 1.0 / gp('physics_rate').value)
        trim = self.sim.reset(self._initial_condition(), gp('initial_altitude').value)
        if not trim.success:
            raise SystemExit(f'sim: cannot start: {trim.message}')
        self.rtf = gp('real_time_factor').value
        self.lockstep = gp('lockstep').value
        self.paused = False
        self.frames = {name: gp(f'{name}_frame').value for name in ('odom', 'base', 'imu')}
        self.every = {name: max(1, round(gp('physics_rate').value / gp(f'{name}_rate').value))
                      for name in ('odom', 'imu', 'clock')}
        self.timeout = gp('command_timeout').value
        self.on_timeout = gp('on_timeout').value
        self.last_command = self.sim.inputs.copy()
        self.last_command_time = self.sim.time
        self.timed_out = False
        self._warned = {}
        self._wall_start, self._sim_start = time.monotonic(), self.sim.time
        self._status_wall = time.monotonic()
        self._status_sim = self.sim.time

        self.odom_pub = self.create_publisher(Odometry, 'odom', 10)
        self.imu_pub = self.create_publisher(Imu, 'imu/data', 10)
        self.clock_pub = self.create_publisher(Clock, '/clock', 10)
        self.create_subscription(StickCommand, 'cmd_sticks', self.on_sticks, 10)
        self.create_subscription(Joy, 'joy', self.on_joy, 10)
        self.create_service(Reset, '~/reset', self.on_reset)
        self.create_service(Step, '~/step', self.on_step)
        self.create_service(SetBool, '~/pause', self.on_pause)
        self.create_timer(0.005, self.on_timer)
        self.create_timer(1.0, self.on_status)
        self._publish()
        mode = 'lockstep' if self.lockstep else (
            'as fast as possible' if self.rtf == 0 else f'real-time factor {self.rtf:g}')
        self.get_logger().info(f'{trim.message}; physics step {self.sim.dt * 1e3:g} ms, {mode}')

    def _declare_parameters(self) -> None:
        def declare(name, value, text, **kw):
            self.declare_parameter(name, value, ParameterDescriptor(description=text, **kw))

        declare('parameter_set', 'gavrilets', 'paper, gavrilets or the path of a YAML parameter file',
                read_only=True)
        declare('initial_condition', 'hover', 'hover, body_velocity or airspeed', read_only=True)
        declare('initial_u', 0.0, 'body_velocity: u [m/s]', read_only=True)
        declare('initial_v', 0.0, 'body_velocity: v [m/s]', read_only=True)
        declare('initial_w', 0.0, 'body_velocity: w [m/s]', read_only=True)
        declare('initial_airspeed', 0.0, 'airspeed: speed [m/s]', read_only=True,
                floating_point_range=_float_range(0.0, 60.0))
        declare('initial_climb_deg', 0.0, 'airspeed: flight-path angle [deg]', read_only=True,
                floating_point_range=_float_range(-45.0, 45.0))
        declare('initial_altitude', 5.0, 'start altitude above the ground [m]; 0 = at rest on it',
                read_only=True, floating_point_range=_float_range(0.0, 1000.0))
        declare('physics_rate', 200.0, 'integration rate [Hz] (RK4, fixed step)', read_only=True,
                floating_point_range=_float_range(50.0, 5000.0))
        declare('odom_rate', 50.0, 'odom publish rate [Hz of sim time]', read_only=True,
                floating_point_range=_float_range(1.0, 5000.0))
        declare('imu_rate', 100.0, 'imu/data publish rate [Hz of sim time]', read_only=True,
                floating_point_range=_float_range(1.0, 5000.0))
        declare('clock_rate', 100.0, '/clock publish rate [Hz of sim time]', read_only=True,
                floating_point_range=_float_range(1.0, 5000.0))
        declare('real_time_factor', 1.0, 'sim seconds per wall second; 0 = as fast as possible',
                read_only=True, floating_point_range=_float_range(0.0, 1000.0))
        declare('lockstep', False, 'advance only on ~/step calls (deterministic tests)',
                read_only=True)
        declare('command_timeout', 0.5, 'sim seconds without cmd_sticks/joy before on_timeout acts',
                floating_point_range=_float_range(0.0, 3600.0))
        declare('on_timeout', 'hold_trim', 'hold_trim (return to the trim sticks) or hold_last')
        declare('odom_frame', 'odom', 'frame_id of odom (ENU world, REP 105)', read_only=True)
        declare('base_frame', 'base_link', 'child_frame_id of odom (FLU body at the CG)',
                read_only=True)
        declare('imu_frame', 'imu_link', 'frame_id of imu/data (FLU, at the CG)', read_only=True)
        self.declare_parameter('joy_axes', [1, 0, 3, 4], ParameterDescriptor(
            description='Joy axis index for collective, pedal, lateral, longitudinal (-1: none)',
            integer_range=[IntegerRange(from_value=-1, to_value=64, step=1)]))
        self.declare_parameter('joy_scales', [1.0, -1.0, -1.0, -1.0], ParameterDescriptor(
            description='fraction of each control limit per unit Joy axis (sign sets direction)'))

    def _initial_condition(self) -> FlightCondition:
        gp = self.get_parameter
        kind = gp('initial_condition').value
        if kind == 'hover':
            return FlightCondition.hover()
        if kind == 'body_velocity':
            return FlightCondition.body_velocity(gp('initial_u').value, gp('initial_v').value,
                                                 gp('initial_w').value)
        if kind == 'airspeed':
            return FlightCondition.steady(gp('initial_airspeed').value,
                                          math.radians(gp('initial_climb_deg').value))
        raise SystemExit(f'sim: initial_condition must be hover, body_velocity or airspeed, '
                         f'got {kind!r}')

    # commands -----------------------------------------------------------------------------
    def _warn(self, key: str, text: str) -> None:
        now = time.monotonic()
        if now - self._warned.get(key, -math.inf) >= WARN_PERIOD:
            self._warned[key] = now
            self.get_logger().warning(text)

    def _accept(self, sticks) -> None:
        clipped, names = self.sim.model.clip_inputs(sticks)
        if names:
            self._warn('clip', f'stick command beyond the control limits, clamped: {", ".join(names)}')
        self.last_command = clipped
        self.last_command_time = self.sim.time
        self.timed_out = False
        self.sim.set_inputs(clipped)

    def on_sticks(self, msg) -> None:
        """cmd_sticks: validate (finite), clamp to the limits, hold from the next step."""
        try:
            self._accept(sticks_from_msg(msg))
        except (ValueError, TypeError) as err:
            self._warn('nan', f'rejected stick command, keeping the last valid one: {err}')

    def on_joy(self, msg) -> None:
        """joy: map axes to sticks about the trim (parameters joy_axes, joy_scales)."""
        try:
            sticks = sticks_from_joy(msg.axes, self.get_parameter('joy_axes').value,
                                     self.get_parameter('joy_scales').value,
                                     self.sim.trim_inputs, self.sim.model.input_limits)
            self._accept(sticks)
        except (ValueError, TypeError) as err:
            self._warn('joy', f'rejected joy message, keeping the last valid command: {err}')

    def _apply_timeout(self) -> None:
        if self.timed_out or self.timeout <= 0.0:
            return
        if self.sim.time - self.last_command_time > self.timeout:
            self.timed_out = True
            if self.get_parameter('on_timeout').value == 'hold_last':
                return
            self.sim.set_inputs(self.sim.trim_inputs)

    # integration --------------------------------------------------------------------------
    def advance(self, steps: int) -> None:
        """Integrate ``steps`` steps, publishing at the configured rates."""
        for _ in range(steps):
            if self.sim.status.mode == simulator.STOPPED:
                return
            self._apply_timeout()
            before = self.sim.status.mode
            self.sim.step()
            if self.sim.status.mode != before:
                log = (self.get_logger().error if self.sim.status.mode == simulator.STOPPED
                       else self.get_logger().info)
                log(f't={self.sim.time:.3f} s: {self.sim.status.message}')
            self._publish()

    def _publish(self) -> None:
        k = self.sim.steps
        due = {name for name, every in self.every.items() if k % every == 0}
        if not due:
            return
        stamp = stamp_of(self.sim.time)
        if 'clock' in due:
            self.clock_pub.publish(Clock(clock=stamp))
        if 'odom' in due:
            self.odom_pub.publish(fill_odometry(Odometry(), self.sim.state, stamp,
                                                self.frames['odom'], self.frames['base']))
        if 'imu' in due:
            self.imu_pub.publish(fill_imu(Imu(), self.sim.state, self.sim.specific_force(), stamp,
                                          self.frames['imu']))

    def on_timer(self) -> None:
        """Free-running modes: follow the wall clock times the real-time factor, or run flat out."""
        if self.lockstep or self.paused or self.sim.status.mode == simulator.STOPPED:
            return
        try:
            if self.rtf == 0.0:
                deadline = time.monotonic() + BATCH_WALL_TIME
                while time.monotonic() < deadline and self.sim.status.mode != simulator.STOPPED:
                    self.advance(10)
                return
            target = self._sim_start + (time.monotonic() - self._wall_start) * self.rtf
            behind = target - self.sim.time
            if behind > MAX_LAG:
                self._warn('lag', f'{behind:.2f} s behind real time x {self.rtf:g}; catching up '
                                  'from now (lower real_time_factor or physics_rate)')
                self._resync()
                behind = 0.0
            self.advance(int(behind / self.sim.dt))
        except Exception as err:  # noqa: BLE001 - no callback exception may kill the node
            self.get_logger().error(f'integration error, stopped: {err!r}')
            self.sim.status = simulator.Status(simulator.STOPPED, f'integration error: {err!r}')

    def _resync(self) -> None:
        self._wall_start, self._sim_start = time.monotonic(), self.sim.time

    def on_status(self) -> None:
        """Once a wall second: sim time, achieved real-time factor, position, attitude, thrust."""
        wall = time.monotonic()
        achieved = (self.sim.time - self._status_sim) / max(wall - self._status_wall, 1e-9)
        self._status_wall, self._status_sim = wall, self.sim.time
        x = self.sim.state
        try:
            thrust = self.sim.main_rotor_thrust()
        except ArithmeticError:
            thrust = math.nan
        phi, theta, psi = (math.degrees(a) for a in euler_from_quaternion(*x[6:10]))
        self.get_logger().info(
            f't={self.sim.time:8.2f} s  rtf={achieved:6.2f}  ENU pos=({x[13]:7.2f}, {x[12]:7.2f}, '
            f'{-x[14]:7.2f}) m  roll/pitch/heading=({phi:6.2f}, {theta:6.2f}, {psi:7.2f}) deg  '
            f'T_MR={thrust:6.2f} N  {self.sim.status.mode}')

    # services -----------------------------------------------------------------------------
    def on_reset(self, request, response):
        """Trim at the requested condition and altitude; recovers from a stop."""
        try:
            fields = condition_fields(request.condition)
            if not math.isfinite(request.altitude):
                raise ValueError(f'altitude must be finite, got {request.altitude}')
            values = dict(fields)
            condition = FlightCondition(values.pop('kind'), **values)
            trim = self.sim.reset(condition, request.altitude)
        except (ValueError, TypeError, ArithmeticError) as err:
            response.success, response.message = False, f'malformed request: {err}'
            return response
        response.success, response.message = bool(trim.success), trim.message
        if trim.success:
            self.last_command = self.sim.inputs.copy()
            self.last_command_time = self.sim.time
            self.timed_out = False
            self._resync()
            self._publish()
        return response

    def on_step(self, request, response):
        """Lockstep: advance the requested number of steps, then answer with the sim time."""
        if not self.lockstep:
            response.success, response.message = False, 'not in lockstep mode (parameter lockstep)'
        elif self.sim.status.mode == simulator.STOPPED:
            response.success, response.message = False, self.sim.status.message
        else:
            try:
                self.advance(int(request.steps))
                response.success = self.sim.status.mode != simulator.STOPPED
                response.message = self.sim.status.message or 'ok'
            except Exception as err:  # noqa: BLE001 - answer instead of dying
                response.success, response.message = False, f'integration error: {err!r}'
        response.stamp = stamp_of(self.sim.time)
        return response

    def on_pause(self, request, response):
        """Pause (data=true) or resume (false) the free-running integration."""
        self.paused = bool(request.data)
        if not self.paused:
            self._resync()
        response.success, response.message = True, 'paused' if self.paused else 'running'
        return response


def main(args=None):
    """Run the node until Ctrl-C or a shutdown request."""
    return spin(SimNode, args)
