"""``linearizer`` node: serves ``trim`` (heli_msgs/srv/Trim) for any flight condition.

The ``linearize`` service arrives with the linearization issue; this node serves
only what the model can answer today.
"""
from __future__ import annotations

import rclpy
from rcl_interfaces.msg import ParameterDescriptor
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

from heli_dynamics import labels
from heli_msgs.srv import Trim
from heli_msgs_py.condition import condition_fields

from .service import TrimServer


class LinearizerNode(Node):
    """Thin ROS shell over :class:`TrimServer`."""

    def __init__(self):
        super().__init__('linearizer')
        default_set = self.declare_parameter(
            'default_parameter_set', 'gavrilets',
            ParameterDescriptor(description='parameter set used when a request names none: '
                                'paper, gavrilets or a YAML path', read_only=True)).value
        self.server = TrimServer(default_set)
        self.create_service(Trim, 'trim', self.on_trim)
        self.get_logger().info(f'serving trim (default parameter set {default_set})')

    def on_trim(self, request, response):
        """Fill a Trim response; malformed or unreachable requests give success=false."""
        try:
            fields = condition_fields(request.condition)
        except ValueError as err:
            response.success, response.message = False, f'malformed request: {err}'
            return response
        result = self.server.trim(fields, request.condition.parameter_set)
        response.success, response.message = bool(result.success), result.message
        response.state_names, response.input_names = list(labels.STATES), list(labels.INPUTS)
        if len(result.state):
            response.x_trim = [float(v) for v in result.state[:len(labels.STATES)]]
            response.u_trim = [float(v) for v in result.inputs]
        response.residual_names = list(result.residuals)
        response.residuals = [float(v) for v in result.residuals.values()]
        response.quantity_names = list(result.quantities)
        response.quantities = [float(v) for v in result.quantities.values()]
        return response


def main(args=None):
    """Run the node until Ctrl-C or a shutdown request."""
    rclpy.init(args=args)
    node = LinearizerNode()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
