"""Requests the suite's services answer without acting on them, to tell that a client's
answers will arrive.

A client's ``service_is_ready()`` turns true once its request path is matched; the server
may not have matched the answer path yet, and an answer sent before it has is lost (Fast
DDS waits 100 ms for it; docs/hardening.md). An answered probe proves both paths.
"""
from __future__ import annotations

import math


def probe(srv_type):
    """A request that the suite's server of ``srv_type`` answers without acting on it (a
    zero step, no parameters, an unknown flight-condition kind, a NaN gust), or None."""
    from rcl_interfaces.srv import GetParameters, SetParameters

    from heli_msgs.srv import Gust, Linearize, Reset, Step, Trim
    if srv_type is Step:
        return Step.Request(steps=0)
    if srv_type in (SetParameters, GetParameters):
        return srv_type.Request()
    if srv_type in (Reset, Trim, Linearize):
        request = srv_type.Request()
        request.condition.kind = 255
        return request
    if srv_type is Gust:
        return Gust.Request(amplitude=[math.nan] * 3, length=[1.0] * 3)
    return None
