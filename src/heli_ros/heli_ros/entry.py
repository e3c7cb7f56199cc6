"""The entry point every node of the suite shares: init, build, spin, clean shutdown.

SIGINT and SIGTERM are handled here, in Python, not by rclpy's own handler: the signal
only asks the spin loop to stop, and the loop then tears down in order in the main
thread (executor, nodes, which close what they hold, then the context). rclpy's handler
shuts the context down from its own thread while callbacks may still run, and the
recorder crashed in about one stop in ten that way (SIGSEGV in the teardown).
"""
from __future__ import annotations

import signal
import sys

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.signals import SignalHandlerOptions

RCLError = _rclpy.RCLError

#: Longest wait [s] of one spin, so a stop request is seen within it.
SPIN_PERIOD = 0.1


def first_line(err: BaseException) -> str:
    """The first non-empty line of an exception's message."""
    lines = [line.strip() for line in str(err).splitlines() if line.strip()]
    return lines[0] if lines else type(err).__name__


def start_error(err: BaseException) -> str:
    """One line for a node that cannot start: its SystemExit reason, or the parameter
    rclpy refused with rclpy's reason."""
    if isinstance(err, ParameterException):
        return f'cannot start: {first_line(err)}'
    return first_line(err)


def spin(make_node, args=None, executor_class=SingleThreadedExecutor, **executor_options) -> int:
    """Build a node (or a tuple of nodes) with ``make_node()`` and spin until Ctrl-C,
    SIGTERM or shutdown; returns the exit code.

    A node that cannot start raises SystemExit with its reason, or rclpy refuses a
    parameter value (type, range): one line on stderr naming it, exit code 2; so do
    malformed ROS arguments.
    Ctrl-C (SIGINT) and SIGTERM give exit code 0. A node that ends its own run sets
    ``exit_code`` and shuts the context down.
    """
    stop = []
    previous = {sig: signal.signal(sig, lambda number, _frame: stop.append(number))
                for sig in (signal.SIGINT, signal.SIGTERM)}

    def restore():
        for sig, handler in previous.items():
            signal.signal(sig, handler)

    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except RCLError as err:            # malformed --ros-args
        restore()
        print(f'cannot start: {first_line(err)}', file=sys.stderr, flush=True)
        return 2
    try:
        made = make_node()
    except (SystemExit, ParameterException) as err:
        rclpy.try_shutdown()
        restore()
        print(start_error(err), file=sys.stderr, flush=True)
        return 2
    nodes = made if isinstance(made, tuple) else (made,)
    executor = executor_class(**executor_options)
    for node in nodes:
        executor.add_node(node)
    try:
        while not stop and rclpy.ok():
            executor.spin_once(timeout_sec=SPIN_PERIOD)
    except ExternalShutdownException:
        pass
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
        restore()
    return max(getattr(node, 'exit_code', 0) for node in nodes)
