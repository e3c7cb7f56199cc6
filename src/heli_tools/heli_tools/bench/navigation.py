"""What the navigation filter costs (issue 40): per IMU sample in this process, a campaign
flight flown on it, and through ROS the sim's real-time factor with the estimator and
hover_hold flying on its ``odom/estimate``.

* ``filter_imu_sample_us``: the filter's time per IMU sample over a recorded 20-s hover
  (100 Hz IMU, 5 Hz GNSS, 50 Hz barometer and magnetometer: every correction included),
  the samples replayed into a new filter each repeat; the median of the repeats;
* ``filter_predict_us``: the IMU prediction alone (the same samples, no corrections);
* ``navigated_flight_s``: a 30-s hover of :func:`heli_control.navigated.fly_on_estimate`
  (200 Hz physics, the sensors, the filter, the hold), against ``campaign_flight_ms``'s
  compiled truth-flown loop;
* with ROS: ``rtf_at_1_estimate`` and ``rtf_at_4_estimate``: the sim's factor (its
  defaults: every sensor, noise, servos) asked for 1 and 4, with the estimator and
  hover_hold on the estimate flying it, measured once the controller flies; and
  ``estimator_cpu_at_1`` (``_at_4``), ``hover_hold_cpu_at_1`` (``_at_4``): the share of a
  core each process used meanwhile, and ``commands_per_s_at_1`` (``_at_4``): the
  controller's commands a wall second (50 times the factor when it answers every
  estimate: the loop is closed, not idle). As fast as possible the closed loop cannot keep up
  (at some 20 times real time the commands come late and the vehicle crashes), so no
  such figure is given.
"""
from __future__ import annotations

import statistics
import time

from heli_control.closed_loop import Flight
from heli_control.lqr import design
from heli_control.navigated import fly_on_estimate
from heli_dynamics.actuators import ServoSpec
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_linearizer.linearize import linear_model_at
from heli_navigation.feed import filter_for

#: Repeats of each measurement (the median is reported).
REPEATS = 5
#: Wall seconds the suite runs before the sim's factor is measured (the design and the
#: filter's alignment are done by then).
SETTLE = 8.0
#: Real-time factors the sim is asked for with the estimator and the controller on it.
FACTORS = (1.0, 4.0)


def _hover():
    model = XCellModel(load_params('gavrilets'))
    lin = linear_model_at(model, FlightCondition.hover(), 'with_servos', ServoSpec())
    return model, design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                         model.input_limits, 0.02)


def _recorded(model, gains) -> tuple:
    """The samples of a 20-s hover in light turbulence, as fed, and the flight's sensors."""
    samples, kept = [], {}

    def keep(k, due, feed):
        kept['sensors'] = feed.sensors
        samples.append(dict(due))
    flight = Flight(duration=20.0, altitude=10.0, physics_rate=200.0, sigma_w=0.5)
    fly_on_estimate(model, flight, gains, sensor_seed=1, on_estimate=False, faults=keep)
    return samples, kept['sensors']


def _feed(nav, s: dict, corrections: bool = True) -> None:
    """One physics step's samples into ``nav`` (as :class:`heli_navigation.feed.SensorFeed`)."""
    if corrections and s['fix'] is not None:
        nav.gnss(s['fix'])
    if 'gyro' in s:
        nav.imu(s['time'], s['gyro'], s['accel'])
    if corrections and 'baro' in s:
        nav.baro(s['time'], s['baro'])
    if corrections and 'mag' in s:
        nav.mag(s['time'], s['mag'])


def _replay(samples, sensors, corrections: bool) -> float:
    """Seconds per IMU sample of a new filter over ``samples`` once it has aligned (the
    samples before that are fed untimed); ``corrections`` False: the predictions alone."""
    nav = filter_for(sensors)
    rest = iter(samples)
    for s in rest:
        _feed(nav, s)
        if nav.aligned:
            break
    timed = list(rest)
    started = time.perf_counter()
    for s in timed:
        _feed(nav, s, corrections)
    return (time.perf_counter() - started) / sum('gyro' in s for s in timed)


def run(ros: bool = False, repeats: int = REPEATS) -> dict:
    """The figures of the module's docstring (the ROS ones with ``ros``), medians of
    ``repeats``."""
    model, gains = _hover()
    samples, sensors = _recorded(model, gains)
    whole = statistics.median(_replay(samples, sensors, True) for _ in range(repeats))
    predict = statistics.median(_replay(samples, sensors, False) for _ in range(repeats))
    flight = Flight(duration=30.0, altitude=10.0, physics_rate=200.0, sigma_w=0.5)
    flights = []
    for _ in range(repeats):
        started = time.perf_counter()
        fly_on_estimate(model, flight, gains)
        flights.append(time.perf_counter() - started)
    figures = {'filter_imu_sample_us': 1e6 * whole, 'filter_predict_us': 1e6 * predict,
               'navigated_flight_s': statistics.median(flights)}
    if ros:
        figures.update(_ros_figures())
    return figures


def _cpu_seconds(pid: int) -> float:
    """User and system CPU seconds of process ``pid`` so far (Linux /proc)."""
    import os
    fields = open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def _ros_figures() -> dict:
    from rclpy.qos import QoSProfile, qos_profile_sensor_data

    from heli_msgs.msg import StickCommand

    from ..executables import start_node, stop_node
    from .ros import _sim_figures, bench_node
    figures = {}
    for rtf in FACTORS:
        # a domain of its own each: the graph of the one before (its participants'
        # leases) must not count as a second odom/estimate publisher in hover_hold's gate
        with bench_node() as (node, executor):
            commands: list = []
            node.create_subscription(StickCommand, 'cmd_sticks', commands.append, QoSProfile(
                depth=10, reliability=qos_profile_sensor_data.reliability))
            suite = {'estimator': start_node('heli_navigation', 'estimator'),
                     'hover_hold': start_node('heli_control', 'hover_hold',
                                              'odom_topic:=odom/estimate'),
                     'linearizer': start_node('heli_linearizer', 'linearizer')}
            try:
                cpu = {}

                def measured():
                    cpu.update({name: _cpu_seconds(p.pid) for name, p in suite.items()})
                    commands.clear()
                    return time.monotonic()
                got = _sim_figures(node, executor, rtf, settle=SETTLE, on_settled=measured)
                wall = time.monotonic() - got['settled_at']
                used = {name: (_cpu_seconds(p.pid) - cpu[name]) / wall
                        for name, p in suite.items() if name != 'linearizer'}
                answered = len(commands) / wall
            finally:
                for proc in suite.values():
                    stop_node(proc)
        tag = f'{rtf:g}'
        figures[f'rtf_at_{tag}_estimate'] = got['rtf']
        figures[f'commands_per_s_at_{tag}'] = answered
        figures.update({f'{name}_cpu_at_{tag}': value for name, value in used.items()})
    return figures
