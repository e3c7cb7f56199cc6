"""The entry point every node of the suite shares: init, build, spin, clean shutdown.

SIGINT and SIGTERM are handled here, in Python, not by rclpy's own handler: the signal
only asks the spin loop to stop, and the loop then tears down in order in the main
thread (executor, nodes, which close what they hold, then the context). rclpy's handler
shuts the context down from its own thread while callbacks may still run, and the
recorder crashed in about one stop in ten that way (SIGSEGV in the teardown).
"""
from __future__ import annotations

import signal

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.signals import SignalHandlerOptions

#: Longest wait [s] of one spin, so a stop request is seen within it.
SPIN_PERIOD = 0.1


def spin(make_node, args=None, executor_class=SingleThreadedExecutor, **executor_options) -> int:
    """Build a node (or a tuple of nodes) with ``make_node()`` and spin until Ctrl-C,
    SIGTERM or shutdown; returns the exit code.

    A node that cannot start raises SystemExit with its reason: printed, exit code 2.
    Ctrl-C (SIGINT) and SIGTERM give exit code 0. A node that ends its own run sets
    ``exit_code`` and shuts the context down.
    """
    stop = []
    previous = {sig: signal.signal(sig, lambda number, _frame: stop.append(number))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        made = make_node()
    except SystemExit as err:
        print(err, flush=True)
        rclpy.try_shutdown()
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
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    return max(getattr(node, 'exit_code', 0) for node in nodes)
