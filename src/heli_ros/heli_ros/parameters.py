"""Parameter declaration helpers: descriptors with a description, range and read-only flag."""
from __future__ import annotations

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor


def descriptor(text: str, read_only: bool = False, float_range=None,
               integer_range=None) -> ParameterDescriptor:
    """A ParameterDescriptor with ``text``; ``float_range``/``integer_range`` are
    (low, high) pairs, shown by ``ros2 param describe`` and enforced by rclpy."""
    options = {}
    if float_range is not None:
        low, high = float_range
        options['floating_point_range'] = [FloatingPointRange(
            from_value=float(low), to_value=float(high), step=0.0)]
    if integer_range is not None:
        low, high = integer_range
        options['integer_range'] = [IntegerRange(from_value=int(low), to_value=int(high), step=1)]
    return ParameterDescriptor(description=text, read_only=read_only, **options)


def declare(node, name: str, value, text: str, **options):
    """Declare parameter ``name`` of ``node`` with its default ``value`` and a
    :func:`descriptor`; returns its value (the override when one is given)."""
    return node.declare_parameter(name, value, descriptor(text, **options)).value
