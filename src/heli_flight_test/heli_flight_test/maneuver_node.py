"""``maneuver`` node: flies one scripted input (doublet, 3-2-1-1 or sweep) about trim.

It asks the linearizer's ``trim`` service for the trim sticks at the flight condition,
puts the sim back in that trim at ``altitude`` through ``sim/reset`` (unless ``altitude``
is None: then it flies from wherever the sim is), then publishes ``cmd_sticks`` on every ``/clock`` message (100 Hz of sim time from the
sim): trim plus the shape's deviation on one input, stamped with that clock time, so
the shape follows sim time at any real-time factor. Time zero is the first ``/clock``
after the trim (and, with a recorder, once the recorder has found its topics). After
``start + duration + hold`` seconds it stops, and with it the process.
"""
from __future__ import annotations

import time

from rclpy.clock import Clock as RclpyClock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from heli_dynamics import labels
from heli_msgs.msg import StickCommand
from heli_msgs.srv import Reset, Trim
from heli_msgs_py.messages import STICK_FIELDS

#: Wall time [s] to wait for the trim service, the recorder's topics and /clock.
WAIT = 15.0


class ManeuverNode(Node):
    """Publishes trim + ``maneuver`` on cmd_sticks; ``condition`` is a FlightCondition msg."""

    def __init__(self, maneuver, condition, hold: float = 3.0, recorder=None,
                 altitude: float | None = 5.0):
        super().__init__('maneuver')
        self.maneuver = maneuver
        self.hold = hold
        self.recorder = recorder
        self.exit_code = 0
        self.index = labels.INPUTS.index(maneuver.input_name)
        self.trim = None
        self.t0 = None
        self.published = 0
        self.pub = self.create_publisher(StickCommand, 'cmd_sticks', 10)
        self.create_subscription(Clock, '/clock', self.on_clock, 10)
        self.client = self.create_client(Trim, 'trim')
        self.request = Trim.Request(condition=condition)
        self.future = None
        self.reset = None
        if altitude is not None:
            self.reset = self.create_client(Reset, 'sim/reset')
            self.reset_request = Reset.Request(condition=condition, altitude=float(altitude))
        self.reset_future = None
        self.started = time.monotonic()
        self.create_timer(0.1, self.on_wait, clock=RclpyClock(clock_type=ClockType.STEADY_TIME))

    def _fail(self, text: str) -> None:
        self.get_logger().error(text)
        self.exit_code = 1
        self.context.try_shutdown()

    def on_wait(self) -> None:
        """Get the trim; give up with a reason when a part of the suite is missing."""
        waited = time.monotonic() - self.started
        others = [i.node_name for i in self.get_publishers_info_by_topic(self.pub.topic_name)
                  if i.node_name != self.get_name()]
        if others:
            return self._fail(f'{", ".join(others)} also publishes {self.pub.topic_name}: '
                              'fly manoeuvres open loop (scripts/run --open-loop)')
        if self.trim is None:
            if self.future is None and self.client.service_is_ready():
                self.future = self.client.call_async(self.request)
            elif self.future is not None and self.future.done():
                reply = self.future.result()
                if not reply.success:
                    return self._fail(f'trim failed: {reply.message}')
                self.trim = list(reply.u_trim)
                self.get_logger().info('trim sticks [rad]: ' + ', '.join(
                    f'{n} {v:.5f}' for n, v in zip(labels.INPUTS, self.trim)))
            elif waited > WAIT:
                return self._fail('no trim service: start the linearizer (scripts/run does)')
        elif self.reset is not None:
            if self.reset_future is None and self.reset.service_is_ready():
                self.reset_future = self.reset.call_async(self.reset_request)
            elif self.reset_future is not None and self.reset_future.done():
                reply = self.reset_future.result()
                if not reply.success:
                    return self._fail(f'sim reset failed: {reply.message}')
                self.get_logger().info(f'sim reset to trim: {reply.message}')
                self.reset = None
            elif waited > WAIT:
                return self._fail('no sim/reset service: start the sim (scripts/run does)')
        elif self.t0 is None and waited > WAIT:
            self._fail('no /clock: start the sim (scripts/run does)')

    def _ready(self) -> bool:
        if self.trim is None or self.reset is not None:
            return False
        if self.recorder is None or not self.recorder.pending:
            return True
        return time.monotonic() - self.started > WAIT / 3

    def on_clock(self, msg) -> None:
        """Publish the sticks for this sim time; end the run after the hold."""
        if not self._ready():
            return
        now = msg.clock.sec + msg.clock.nanosec * 1e-9
        if self.t0 is None:
            self.t0 = now
            self.get_logger().info(
                f'{self.maneuver.shape} on {self.maneuver.input_name} from t={self.maneuver.start} s '
                f'for {self.maneuver.duration} s, then {self.hold} s at trim')
        tau = now - self.t0
        sticks = list(self.trim)
        sticks[self.index] += self.maneuver.deviation(tau)
        cmd = StickCommand()
        cmd.header.stamp = msg.clock
        for name, value in zip(STICK_FIELDS, sticks):
            setattr(cmd, name, value)
        self.pub.publish(cmd)
        self.published += 1
        if tau >= self.maneuver.end + self.hold:
            self.get_logger().info(f'done: {self.published} commands over {tau:.2f} s of sim time')
            self.context.try_shutdown()
