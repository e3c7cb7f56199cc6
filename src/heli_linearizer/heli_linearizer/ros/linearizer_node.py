"""``linearizer`` node: serves ``trim`` (heli_msgs/srv/Trim) and ``linearize``
(heli_msgs/srv/Linearize) for any flight condition and parameter set.

Concurrent callers are served by a multi-threaded executor; repeated and identical
concurrent requests are computed once (:class:`TrimServer`). Every request is bounded:
a condition outside the envelope is refused at once, a trim has a time budget, a
parameter set is read within size limits and only from the installed sets or the
folders of parameter ``parameter_dirs``. Both services follow the suite's policy
(:func:`heli_ros.services.serve`: a deep queue, every request answered); a malformed or
unreachable request gets success=false and a message that says why; no request can stop
the node.
"""
from __future__ import annotations

from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from heli_dynamics import labels
from heli_msgs.srv import Linearize, Trim
from heli_msgs_py.condition import condition_fields
from heli_msgs_py.linear import fill_linear_model
from heli_ros.entry import spin
from heli_ros.parameters import declare
from heli_ros.services import serve

from ..service import TrimServer

#: Threads serving requests (cheap ones are answered while an expensive one runs).
THREADS = 4


def parameter_dirs(node) -> list:
    """The read-only parameter ``parameter_dirs`` of ``node``: folders whose YAML parameter
    sets a request may name (the installed sets are always allowed)."""
    value = declare(node, 'parameter_dirs', Parameter.Type.STRING_ARRAY,
                    'folders whose YAML parameter sets requests may name (besides the '
                    'installed sets)', read_only=True)
    return list(value or [])


def _fill_residuals(response, result) -> None:
    response.residual_names = list(result.residuals)
    response.residuals = [float(v) for v in result.residuals.values()]


class LinearizerNode(Node):
    """Thin ROS shell over :class:`TrimServer`."""

    def __init__(self):
        super().__init__('linearizer')
        default_set = declare(self, 'default_parameter_set', 'gavrilets',
                              'parameter set used when a request names none: paper, gavrilets '
                              'or a YAML path', read_only=True)
        self.server = TrimServer(default_set, parameter_dirs(self))
        group = ReentrantCallbackGroup()
        serve(self, Trim, 'trim', self.on_trim, group)
        serve(self, Linearize, 'linearize', self.on_linearize, group)
        self.get_logger().info(f'serving trim and linearize (default parameter set {default_set})')

    def on_trim(self, request, response):
        """Fill a Trim response; malformed or unreachable requests give success=false."""
        try:
            fields = condition_fields(request.condition)
            result = self.server.trim(fields, request.condition.parameter_set)
        except (ValueError, TypeError, ArithmeticError) as err:
            response.success, response.message = False, f'malformed request: {err}'
            return response
        response.success, response.message = bool(result.success), result.message
        response.state_names, response.input_names = list(labels.STATES), list(labels.INPUTS)
        if len(result.state):
            response.x_trim = [float(v) for v in result.state[:len(labels.STATES)]]
            response.u_trim = [float(v) for v in result.inputs]
        _fill_residuals(response, result)
        response.quantity_names = list(result.quantities)
        response.quantities = [float(v) for v in result.quantities.values()]
        return response

    def on_linearize(self, request, response):
        """Fill a Linearize response: A, B, names, units, trim and residuals."""
        try:
            fields = condition_fields(request.condition)
            trim, lin = self.server.linearize(fields, request.condition.parameter_set, request.form)
        except (ValueError, TypeError, ArithmeticError) as err:
            response.success, response.message = False, f'malformed request: {err}'
            return response
        response.success, response.message = lin is not None, trim.message
        _fill_residuals(response, trim)
        response.model.condition = request.condition
        response.model.header.frame_id = 'base_link'
        if lin is not None:
            fill_linear_model(response.model, lin)
        return response


def main(args=None):
    """Run the node until Ctrl-C or a shutdown request."""
    return spin(LinearizerNode, args, MultiThreadedExecutor, num_threads=THREADS)
