"""ROS benchmarks with the real middleware: sim real-time factor, step jitter, service round trips.

Starts the suite's executables as separate processes in a private ROS domain
(localhost discovery), measures from a client node in this process, stops them.
"""
from __future__ import annotations

import statistics
import time

import numpy as np

from ..executables import private_domain, start_node, stop_node

#: Wall seconds of each real-time-factor measurement.
RTF_SECONDS = 5.0
#: Round trips timed per service (distinct conditions, so no cache hit).
ROUND_TRIPS = 200


def _spin_for(executor, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)


#: The sim in moderate turbulence and a 5 m/s wind, hovering at its default 5 m over the
#: ground: the ground effect is evaluated at every step at any height over the ground (at
#: 5 m it adds 0.14 % of thrust); lower, the open-loop hover lands within seconds.
TURBULENT = ('turbulence:=moderate', 'turbulence_seed:=1', 'wind_speed:=5.0',
             'initial_altitude:=5.0')


def _sim_figures(node, executor, rtf: float, *extra: str) -> dict:
    """Real-time factor, odometry jitter and start-up of the sim with parameters ``extra``.
    The measuring subscription is best effort with a depth of 1: the first and last stamps
    give the factor, and this process does not take a core from the sim by decoding all
    of its ~5000 odometry messages per second in Python (the sim still publishes them,
    reliably, to the middleware)."""
    from nav_msgs.msg import Odometry
    from rclpy.qos import QoSProfile, qos_profile_sensor_data
    arrivals = []
    qos = QoSProfile(depth=1, reliability=qos_profile_sensor_data.reliability)
    sub = node.create_subscription(
        Odometry, 'odom', lambda m: arrivals.append(
            (time.monotonic(), m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec)), qos)
    started = time.monotonic()
    proc = start_node('heli_dynamics', 'sim', f'real_time_factor:={rtf}', *extra)
    try:
        deadline = time.monotonic() + 30.0
        while not arrivals and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        startup = arrivals[0][0] - started if arrivals else float('nan')
        arrivals.clear()
        _spin_for(executor, RTF_SECONDS)
    finally:
        stop_node(proc)
        node.destroy_subscription(sub)
    if len(arrivals) < 3:
        return {'rtf': float('nan'), 'jitter_ms': float('nan'), 'messages': len(arrivals),
                'startup_s': startup}
    wall, sim = np.array(arrivals).T
    intervals = np.diff(wall)
    return {'rtf': float((sim[-1] - sim[0]) / (wall[-1] - wall[0])),
            'jitter_ms': float(1e3 * np.std(intervals)), 'messages': len(arrivals),
            'startup_s': startup}


def _round_trips(node, executor, srv_type, name, make_request) -> dict:
    client = node.create_client(srv_type, name)
    deadline = time.monotonic() + 30.0
    while not client.service_is_ready() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    samples, failures = [], 0
    for k in range(ROUND_TRIPS):
        start = time.perf_counter()
        future = client.call_async(make_request(k))
        while not future.done():
            executor.spin_once(timeout_sec=0.001)
        samples.append(1e3 * (time.perf_counter() - start))
        failures += not future.result().success
    node.destroy_client(client)
    samples.sort()
    return {'p50_ms': statistics.median(samples),
            'p99_ms': samples[min(len(samples) - 1, int(0.99 * len(samples)))],
            'failures': failures}


def run() -> dict:
    """``rtf_max`` (and ``rtf_max_turbulence``: in moderate turbulence, in ground effect),
    ``rtf_at_1``, ``step_jitter_ms``, ``sim_startup_s`` (process start to the
    first odometry, second start: warm compile cache), ``linearize_p50_ms``/``p99`` and the
    same for ``trim``, each round trip at a new airspeed (no cache hit)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from heli_msgs.srv import Linearize, Trim

    def airspeed_request(cls):
        def make(k):
            request = cls.Request()
            request.condition.kind = request.condition.AIRSPEED
            request.condition.airspeed = 0.01 * (k + 1)
            return request
        return make

    with private_domain():
        context = Context()
        rclpy.init(context=context)
        node = rclpy.create_node('heli_bench', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        try:
            fast = _sim_figures(node, executor, 0.0)
            turbulent = _sim_figures(node, executor, 0.0, *TURBULENT)
            real = _sim_figures(node, executor, 1.0)
            server = start_node('heli_linearizer', 'linearizer')
            try:
                lin = _round_trips(node, executor, Linearize, 'linearize', airspeed_request(Linearize))
                trim = _round_trips(node, executor, Trim, 'trim', airspeed_request(Trim))
            finally:
                stop_node(server)
        finally:
            executor.shutdown()
            node.destroy_node()
            rclpy.shutdown(context=context)
    return {'rtf_max': fast['rtf'], 'rtf_max_turbulence': turbulent['rtf'],
            'rtf_at_1': real['rtf'], 'step_jitter_ms': real['jitter_ms'],
            'sim_startup_s': real['startup_s'],
            'linearize_p50_ms': lin['p50_ms'], 'linearize_p99_ms': lin['p99_ms'],
            'trim_p50_ms': trim['p50_ms'], 'trim_p99_ms': trim['p99_ms'],
            'service_failures': lin['failures'] + trim['failures']}
