"""Where the sim node's time goes per simulated second: the node itself, run in this
process on the real middleware (a private domain, no subscribers), in lockstep, its
:meth:`advance` called flat out for :data:`SIM_SECONDS`, with a clock around its compiled
runs, its output step and each publisher.

``sim_profile_ms`` splits one simulated second of the node's defaults (every sensor,
noise, servos, /tf) in moderate turbulence into ``compiled_runs`` (Simulator.run: the
vehicle's compiled steps between events), ``outputs`` (the sensor models and the filling
or serializing of every message due), ``publish`` (rclpy's publish, per topic) and
``loop`` (the rest of advance: the event arithmetic and the time-out check). Without the
executor and the subscribers of a running suite, the total is a floor of what the node
costs; ``sim_profile_rtf`` is 1000 ms over it.
"""
from __future__ import annotations

import time
from collections import defaultdict

from ..executables import private_domain

#: Simulated seconds profiled (after one of warm-up).
SIM_SECONDS = 20.0
#: The node's parameters: its defaults in moderate turbulence, stepped by this process.
PARAMETERS = ('lockstep:=true', 'turbulence:=moderate', 'turbulence_seed:=1')


def _timed(function, totals: dict, key: str):
    """``function`` with its wall time added to ``totals[key]`` [s] at each call."""
    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return function(*args, **kwargs)
        finally:
            totals[key] += time.perf_counter() - start
    return timed


def run() -> dict:
    """``sim_profile_ms`` (ms of wall time per simulated second, by part, and publish by
    topic) and ``sim_profile_rtf``."""
    import rclpy
    from rclpy.context import Context

    from heli_dynamics.ros.sim_node import SimNode
    args = ['--ros-args'] + [item for value in PARAMETERS for item in ('-p', value)]
    with private_domain():
        context = Context()
        rclpy.init(context=context, args=args)
        try:
            node = SimNode(context=context)
            steps = int(round(SIM_SECONDS / node.sim.dt))
            node.advance(int(round(1.0 / node.sim.dt)))
            totals: dict = defaultdict(float)
            publishes: dict = defaultdict(float)
            for publisher in node.publishers:
                publisher.publish = _timed(publisher.publish, publishes, publisher.topic_name)
            node.sim.run = _timed(node.sim.run, totals, 'compiled_runs')
            node._publish = _timed(node._publish, totals, 'output_step')
            start = time.perf_counter()
            node.advance(steps)
            total = time.perf_counter() - start
            node.destroy_node()
        finally:
            rclpy.shutdown(context=context)
    per_second = 1e3 / SIM_SECONDS          # [s over the run] -> [ms per simulated second]
    published = sum(publishes.values())
    profile = {'total': total * per_second,
               'compiled_runs': totals['compiled_runs'] * per_second,
               'outputs': (totals['output_step'] - published) * per_second,
               'publish': published * per_second,
               'loop': (total - totals['compiled_runs'] - totals['output_step']) * per_second,
               'publish_by_topic': {topic: seconds * per_second for topic, seconds
                                    in sorted(publishes.items(), key=lambda kv: -kv[1])}}
    return {'sim_profile_ms': profile, 'sim_profile_rtf': 1e3 / profile['total']}
