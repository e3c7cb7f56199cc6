"""``modal_report`` node: the eigen-analysis of the sim's trim on ``modal_report``.

Publishes heli_msgs/ModalReport on ``modal_report`` with transient-local durability,
so a late subscriber still gets the last report, and a one-line-per-mode summary on
``/diagnostics`` (diagnostic_msgs/DiagnosticArray, repeated at 1 Hz). The first report is for the
condition in its parameters (the same names as the sim's: ``parameter_set``,
``initial_condition``, ``initial_u`` ...); a heli_msgs/FlightCondition on
``modal_report/request`` asks for another.
"""
from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from heli_msgs.msg import FlightCondition as FlightConditionMsg
from heli_msgs.msg import ModalReport, Mode
from heli_msgs_py.condition import condition_fields, fill_condition
from heli_msgs_py.linear import fill_linear_model, fill_mode, mode_summary
from heli_ros.entry import spin
from heli_ros.parameters import declare as declare_parameter

from ..linearize import FORMS
from ..modes import modes_of
from ..service import TrimServer
from .linearizer_node import parameter_dirs

#: QoS of modal_report: the last report stays available to late subscribers.
REPORT_QOS = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                        reliability=ReliabilityPolicy.RELIABLE)


class ModalReportNode(Node):
    """Computes and publishes modal reports (thin shell over the linearizer library)."""

    def __init__(self):
        super().__init__('modal_report')

        def declare(name, value, text):
            return declare_parameter(self, name, value, text, read_only=True)

        self.parameter_set = declare('parameter_set', 'gavrilets', 'paper, gavrilets or a YAML path')
        kind = declare('initial_condition', 'hover', 'hover, body_velocity or airspeed')
        values = {'u': declare('initial_u', 0.0, 'body_velocity: u [m/s]'),
                  'v': declare('initial_v', 0.0, 'body_velocity: v [m/s]'),
                  'w': declare('initial_w', 0.0, 'body_velocity: w [m/s]'),
                  'airspeed': declare('initial_airspeed', 0.0, 'airspeed: speed [m/s]'),
                  'flight_path_angle': math.radians(declare('initial_climb_deg', 0.0,
                                                            'airspeed: flight-path angle [deg]'))}
        self.form = declare('form', 'full', f'form of the model: {", ".join(FORMS)}')
        self.server = TrimServer(self.parameter_set, parameter_dirs(self))
        self.report_pub = self.create_publisher(ModalReport, 'modal_report', REPORT_QOS)
        self.diag_pub = self.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.create_subscription(FlightConditionMsg, 'modal_report/request', self.on_request, 10)
        self.diagnostics = DiagnosticArray()
        self.create_timer(1.0, self.on_diagnostics_timer)
        try:
            first = fill_condition(FlightConditionMsg(), kind, **values)
        except ValueError as err:
            raise SystemExit(f'modal_report: {err}') from err
        self.publish_report(first)

    def on_request(self, msg) -> None:
        """A new condition: publish its report (bad requests are logged, not fatal)."""
        self.publish_report(msg)

    def publish_report(self, condition) -> bool:
        """Trim, linearize, analyse and publish; False (with a log) when that is impossible."""
        try:
            fields = condition_fields(condition)
            trim, lin = self.server.linearize(fields, condition.parameter_set, self.form)
        except (ValueError, TypeError, ArithmeticError) as err:
            self.get_logger().error(f'modal report not published: malformed condition: {err}')
            return False
        if lin is None:
            self.get_logger().error(f'modal report not published: {trim.message}')
            return False
        params = self.server.model(condition.parameter_set).params
        modes = modes_of(lin, params)
        report = ModalReport()
        report.header.stamp = self.get_clock().now().to_msg()
        report.header.frame_id = 'base_link'
        fill_linear_model(report.model, lin)
        report.model.condition = condition
        report.modes = [fill_mode(Mode(), m) for m in modes]
        self.report_pub.publish(report)
        self.publish_diagnostics(trim.message, modes)
        self.get_logger().info(f'modal report: {trim.message}; ' +
                               '; '.join(mode_summary(m) for m in modes))
        return True

    def on_diagnostics_timer(self) -> None:
        """Diagnostics are periodic (1 Hz), as diagnostic aggregators expect."""
        self.diagnostics.header.stamp = self.get_clock().now().to_msg()
        self.diag_pub.publish(self.diagnostics)

    def publish_diagnostics(self, message: str, modes) -> None:
        """One DiagnosticStatus line per mode (WARN for an unstable one), now and every second."""
        array = DiagnosticArray()
        array.header.stamp = self.get_clock().now().to_msg()
        self.diagnostics = array
        for mode in modes:
            unstable = mode.eigenvalue.real > 1e-9
            array.status.append(DiagnosticStatus(
                level=DiagnosticStatus.WARN if unstable else DiagnosticStatus.OK,
                name=f'modal_report: {mode.name}', message=mode_summary(mode),
                hardware_id='xcell60', values=[KeyValue(key='trim', value=message)]))
        self.diag_pub.publish(array)


def main(args=None):
    """Run the node until Ctrl-C or a shutdown request."""
    return spin(ModalReportNode, args)
