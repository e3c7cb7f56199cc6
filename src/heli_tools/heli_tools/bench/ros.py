"""ROS benchmarks with the real middleware: sim real-time factor, step jitter, service round trips.

Starts the suite's executables as separate processes in a private ROS domain
(localhost discovery), measures from a client node in this process, stops them.
"""
from __future__ import annotations

import contextlib
import math
import statistics
import time

import numpy as np

from .. import soak
from ..executables import private_domain, start_node, stop_node
from . import sim_profile, view

#: Wall seconds of each real-time-factor measurement.
RTF_SECONDS = 5.0
#: Round trips timed per service (distinct conditions, so no cache hit).
ROUND_TRIPS = 200
#: The recorder's throughput: sim seconds of the soak's mix at this real-time factor.
RECORDER_SIM_SECONDS, RECORDER_RTF = 30.0, 10.0


def _spin_for(executor, seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        executor.spin_once(timeout_sec=0.01)


#: The sim in moderate turbulence and a 5 m/s wind, hovering at its default 5 m over the
#: ground: the ground effect is evaluated at every step at any height over the ground (at
#: 5 m it adds 0.14 % of thrust); lower, the open-loop hover lands within seconds.
TURBULENT = ('turbulence:=moderate', 'turbulence_seed:=1', 'wind_speed:=5.0',
             'initial_altitude:=5.0')


def _sim_figures(node, executor, rtf: float, *extra: str, settle: float = 0.0,
                 on_settled=time.monotonic) -> dict:
    """Real-time factor, odometry jitter and start-up of the sim with parameters ``extra``
    (measured from ``settle`` wall seconds after its first odometry; ``on_settled()`` is
    called then and its value returned as ``settled_at``).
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
        _spin_for(executor, settle)
        settled_at = on_settled()
        arrivals.clear()
        _spin_for(executor, RTF_SECONDS)
    finally:
        stop_node(proc)
        node.destroy_subscription(sub)
    if len(arrivals) < 3:
        return {'rtf': float('nan'), 'jitter_ms': float('nan'), 'messages': len(arrivals),
                'startup_s': startup, 'settled_at': settled_at}
    wall, sim = np.array(arrivals).T
    intervals = np.diff(wall)
    return {'rtf': float((sim[-1] - sim[0]) / (wall[-1] - wall[0])),
            'jitter_ms': float(1e3 * np.std(intervals)), 'messages': len(arrivals),
            'startup_s': startup, 'settled_at': settled_at}


#: The sim as it was before the sensor models: exact sensors, no servos, and the sensor
#: and actuator topics at 1 Hz (they cannot be switched off), for rtf_max and
#: rtf_max_turbulence to stay comparable with the earlier figures.
BEFORE_SENSORS = ('sensor_noise:=false', 'servo_dynamics:=false', 'gps_rate:=1.0',
                  'baro_rate:=1.0', 'mag_rate:=1.0', 'altimeter_rate:=1.0',
                  'actuators_rate:=1.0')
#: rtf_max_sensors (issue 27's definition): the node's defaults (every sensor, noise,
#: servos, /tf) in moderate turbulence.
SENSORS_TURBULENT = ('turbulence:=moderate', 'turbulence_seed:=1')
#: Odometry periods timed in the lockstep cycle (5 s of sim time).
LOCKSTEP_CYCLES = 250
#: Physics steps per odometry period (200 Hz physics, 50 Hz odometry).
STEPS_PER_ODOM = 4


def lockstep_cycles(node, executor, cycles: int = LOCKSTEP_CYCLES,
                    steps: int = STEPS_PER_ODOM, sim_params=()) -> list:
    """Wall times [ms] of ``cycles`` lockstep control cycles of sim (parameters
    ``sim_params`` over the node's defaults: sensors, noise and servos on), linearizer and
    hover_hold: ~/step of one odometry period (``steps`` physics steps), the odometry
    reaching hover_hold, its cmd_sticks for that odometry reaching this node. NaN for a
    cycle that did not complete."""
    from nav_msgs.msg import Odometry

    from heli_msgs.msg import StickCommand
    from heli_msgs.srv import Step
    commands = []
    sub = node.create_subscription(StickCommand, 'cmd_sticks',
                                   lambda m: commands.append(m.header.stamp), 10)
    odom = node.create_subscription(Odometry, 'odom', lambda m: None, 10)
    procs = [start_node('heli_dynamics', 'sim', 'lockstep:=true', 'command_timeout:=100.0',
                        *sim_params),
             start_node('heli_linearizer', 'linearizer'), start_node('heli_control', 'hover_hold')]
    stepper = node.create_client(Step, 'sim/step')
    samples = []

    def cycle(timeout: float) -> float:
        start = time.perf_counter()
        future = stepper.call_async(Step.Request(steps=steps))
        deadline = time.monotonic() + timeout
        while not future.done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.001)
        if not future.done():
            return float('nan')
        stamp = future.result().stamp
        while stamp not in commands[-3:] and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.001)
        return 1e3 * (time.perf_counter() - start) if stamp in commands[-3:] else float('nan')

    try:
        deadline = time.monotonic() + 60.0
        while not stepper.service_is_ready() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        # until hover_hold has designed its gains and answers
        while time.monotonic() < deadline and math.isnan(cycle(0.5)):
            pass
        for _ in range(cycles):
            samples.append(cycle(5.0))
    finally:
        for proc in reversed(procs):
            stop_node(proc)
        node.destroy_subscription(sub)
        node.destroy_subscription(odom)
        node.destroy_client(stepper)
    return samples


def _lockstep_cycle(node, executor) -> dict:
    """p50 and p99 [ms] of LOCKSTEP_CYCLES lockstep cycles (:func:`lockstep_cycles`), and
    how many were missed."""
    samples = lockstep_cycles(node, executor)
    good = sorted(v for v in samples if not math.isnan(v))
    if not good:
        return {'p50_ms': float('nan'), 'p99_ms': float('nan'), 'missed': len(samples)}
    return {'p50_ms': statistics.median(good),
            'p99_ms': good[min(len(good) - 1, int(0.99 * len(good)))],
            'missed': len(samples) - len(good)}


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


@contextlib.contextmanager
def bench_node():
    """(node, executor) of a measuring node in a private ROS domain, shut down after."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    with private_domain():
        context = Context()
        rclpy.init(context=context)
        node = rclpy.create_node('heli_bench', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        try:
            yield node, executor
        finally:
            executor.shutdown()
            node.destroy_node()
            rclpy.shutdown(context=context)


def run() -> dict:
    """``rtf_max`` (and ``rtf_max_turbulence``: in moderate turbulence, in ground effect),
    both configured as before the sensors (:data:`BEFORE_SENSORS`), ``rtf_max_sensors``
    (the node's defaults: every sensor at its rate, noise and servos on, in moderate
    turbulence), the same without the view, with it idle and with it serving a client that
    reads slowly (``rtf_max_sensors_no_view``, ``_view_idle``, ``_view_slow_client``:
    :mod:`.view`),
    ``lockstep_cycle_ms`` (:func:`_lockstep_cycle`),
    ``sim_profile_ms`` and ``sim_profile_rtf`` (:mod:`.sim_profile`), ``rtf_at_1``,
    ``step_jitter_ms``, ``sim_startup_s`` (process start to the
    first odometry, second start: warm compile cache), ``linearize_p50_ms``/``p99`` and the
    same for ``trim``, each round trip at a new airspeed (no cache hit), and
    ``recorder_fraction_rtf10``: the smallest fraction of a topic that ``heli record``
    kept of what a second subscriber received, over 30 s of sim time of the soak's mix at
    10 times real time (:data:`RECORDER_RTF`; the test run soaks at a factor any machine
    keeps up with)."""
    from heli_msgs.srv import Linearize, Trim

    def airspeed_request(cls):
        def make(k):
            request = cls.Request()
            request.condition.kind = request.condition.AIRSPEED
            request.condition.airspeed = 0.01 * (k + 1)
            return request
        return make

    with bench_node() as (node, executor):
        fast = _sim_figures(node, executor, 0.0, *BEFORE_SENSORS)
        turbulent = _sim_figures(node, executor, 0.0, *BEFORE_SENSORS, *TURBULENT)
        sensors = _sim_figures(node, executor, 0.0, *SENSORS_TURBULENT)
        viewed = view.run(lambda: _sim_figures(node, executor, 0.0, *SENSORS_TURBULENT)['rtf'])
        real = _sim_figures(node, executor, 1.0)
        lockstep = _lockstep_cycle(node, executor)
        server = start_node('heli_linearizer', 'linearizer')
        try:
            lin = _round_trips(node, executor, Linearize, 'linearize', airspeed_request(Linearize))
            trim = _round_trips(node, executor, Trim, 'trim', airspeed_request(Trim))
        finally:
            stop_node(server)
    recorder = soak.run(sim_seconds=RECORDER_SIM_SECONDS, real_time_factor=RECORDER_RTF, seed=3)
    return {**sim_profile.run(),'rtf_max': fast['rtf'], 'rtf_max_turbulence': turbulent['rtf'],
            'rtf_max_sensors': sensors['rtf'], **viewed, 'lockstep_cycle_ms': lockstep['p50_ms'],
            'lockstep_cycle_p99_ms': lockstep['p99_ms'], 'lockstep_missed': lockstep['missed'],
            'rtf_at_1': real['rtf'], 'step_jitter_ms': real['jitter_ms'],
            'sim_startup_s': real['startup_s'],
            'linearize_p50_ms': lin['p50_ms'], 'linearize_p99_ms': lin['p99_ms'],
            'trim_p50_ms': trim['p50_ms'], 'trim_p99_ms': trim['p99_ms'],
            'service_failures': lin['failures'] + trim['failures'],
            'recorder_fraction_rtf10': min(recorder['recorded_fraction'].values())}
