"""Entry-point helper shared by the suite's nodes: init, build, spin, clean shutdown."""
from __future__ import annotations

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


def spin(make_node, args=None, executor_class=SingleThreadedExecutor, **executor_options) -> int:
    """Build a node (or a tuple of nodes) with ``make_node()`` and spin until Ctrl-C,
    SIGTERM or shutdown; returns the exit code.

    A node that cannot start raises SystemExit with its reason: printed, exit code 2.
    Ctrl-C (SIGINT) gives exit code 0 even when it interrupts a callback. A node that
    ends its own run sets ``exit_code`` and shuts the context down.
    """
    rclpy.init(args=args)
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
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:  # noqa: BLE001
        # a callback caught mid-publish by Ctrl-C (the context is already shut down) is a
        # clean stop; anything else while the context is alive is a real error
        if rclpy.ok():
            raise
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    return max(getattr(node, 'exit_code', 0) for node in nodes)
