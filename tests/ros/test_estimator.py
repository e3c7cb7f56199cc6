"""The estimator node (issue 40) on the real sim's sensor topics, with hover_hold flying on
its ``odom/estimate``: the lockstep sim (sensor noise, servos, light turbulence), the
estimator and hover_hold as separate processes; the test steps the sim one odometry period
at a time (ros_helpers.Loop) and the controller answers each estimate, stamped as the
sim's odom.

Bounds, each with its reason:
* the estimate against the truth (odom at the same stamps): horizontal within 2.5 m at
  every stamp and 1.5 m RMS: the GNSS fixes' own error (0.7 m per axis of drift with a 60-s
  correlation time, docs/sensors.md) passes through the filter, and the ROS-free test
  (tests/navigation) measured 0.7-1.3 m RMS; vertical within 1.0 m (the barometer's
  drift, its reference taken at the alignment); velocity within 0.3 m/s (twice the ROS-free
  test's bound);
* the hold on the truth, flown on the estimate: within 3 m of the start at every stamp
  after the first 5 s: the estimate's error (above) plus the hold's own on the truth in
  light turbulence (0.2 m, tests/ros/test_hover_hold.py);
* the covariance the message carries: positive; the position's 1-sigma at least the RMS
  error per axis (not overconfident: the fixes' drift, which the filter cannot see, is in
  it) and at most twice the GNSS position sigma (0.73 m per horizontal axis: fused for
  seconds, the fixes can only have narrowed it).
"""
import math

import numpy as np
import pytest
from ros_helpers import Loop, collect, set_sim_parameters, sim, step

from conftest import executable, spin_until

pytestmark = pytest.mark.ros


def _stamp(msg) -> float:
    return msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9


def _diagnostic(ros_node, box, timeout=10.0):
    """The estimator's next DiagnosticStatus as a dict of its values plus 'message',
    'level'."""
    box.clear()

    def found():
        return any(s.name.startswith('estimator') for m in box for s in m.status)
    assert spin_until(ros_node, found, timeout), 'no diagnostics from the estimator'
    status = next(s for m in box for s in m.status if s.name.startswith('estimator'))
    values = {kv.key: kv.value for kv in status.values}
    return {**values, 'message': status.message, 'level': status.level[0]}


def test_hover_hold_flies_on_the_estimate_through_an_outage_and_holds_trim_without_it(
        linearizer, spawn, ros_node):
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry

    from heli_msgs.msg import Actuators
    sim(spawn, lockstep=True, command_timeout=0.5, sensor_noise=True, servo_dynamics=True,
        turbulence='light', turbulence_seed=3, sensor_seed=3)
    actuators = collect(ros_node, Actuators, '/actuators', qos=100)
    estimates = collect(ros_node, Odometry, '/odom/estimate', qos=100)
    diagnostics = collect(ros_node, DiagnosticArray, '/diagnostics', qos=50)
    estimator = spawn(executable('heli_navigation', 'estimator'))
    spawn(executable('heli_control', 'hover_hold'), '--ros-args', '-p',
          'odom_topic:=odom/estimate')
    loop = Loop(ros_node)
    truth = {}
    ros_node.create_subscription(Odometry, '/odom',
                                 lambda m: truth.__setitem__(round(_stamp(m), 3), m), 100)
    loop.wait_for_controller()
    assert spin_until(ros_node, lambda: actuators, 5.0)
    trim = list(actuators[0].command)
    held = loop.fly(25.0)

    stamps = {round(_stamp(m), 3): m for m in estimates}
    rows = []
    for t, o in truth.items():
        e = stamps.get(t)
        if e is not None and t >= held[0, 0] + 5.0:
            p, q = o.pose.pose.position, e.pose.pose.position
            v, w = o.twist.twist.linear, e.twist.twist.linear
            rows.append((math.hypot(q.x - p.x, q.y - p.y), abs(q.z - p.z),
                         math.dist((v.x, v.y, v.z), (w.x, w.y, w.z))))
    err = np.array(rows)
    assert len(err) > 800, len(err)
    horizontal_rms = float(np.sqrt(np.mean(err[:, 0] ** 2)))
    print(f'estimate - truth: horizontal RMS {horizontal_rms:.3f} m, max {err[:, 0].max():.3f}; '
          f'vertical max {err[:, 1].max():.3f} m; velocity max {err[:, 2].max():.3f} m/s')
    assert horizontal_rms <= 1.5 and err[:, 0].max() <= 2.5
    assert err[:, 1].max() <= 1.0 and err[:, 2].max() <= 0.3
    t = held[:, 0] - held[0, 0]
    off = np.hypot(np.hypot(held[:, 1], held[:, 2]), held[:, 3] - 5.0)[t >= 5.0]
    print(f'hold on the truth: largest {off.max():.3f} m from the start')
    assert off.max() <= 3.0
    last = estimates[-1]
    pose = np.array(last.pose.covariance).reshape(6, 6)
    assert np.all(np.linalg.eigvalsh(pose) > 0.0)
    sigma = math.sqrt(pose[0, 0])
    assert horizontal_rms / math.sqrt(2.0) <= sigma <= 2.0 * 0.728, sigma
    assert last.header.frame_id == 'odom' and last.child_frame_id == 'base_link'
    status = _diagnostic(ros_node, diagnostics)
    assert status['status'] == 'aided' and status['level'] == 0, status

    # a 6-s GNSS outage: dead reckoning, then no horizontal solution past 5 s; and back
    assert set_sim_parameters(ros_node, gps_dropout=True)[0].successful
    loop.fly(6.0)
    status = _diagnostic(ros_node, diagnostics)
    assert status['status'] == 'no horizontal solution' and status['level'] == 2, status
    assert set_sim_parameters(ros_node, gps_dropout=False)[0].successful
    loop.fly(3.0)
    status = _diagnostic(ros_node, diagnostics)
    assert status['status'] == 'aided', status

    # the filter stopped: hover_hold gets nothing and says nothing; the sim's command
    # time-out (0.5 s) returns it to its trim sticks
    estimator.stop()
    for _ in range(50):
        step(ros_node, 4)
    assert spin_until(ros_node, lambda: list(actuators[-1].command) == trim, 5.0), \
        (list(actuators[-1].command), trim)


def test_a_bag_records_the_estimate_and_a_sim_started_again_restarts_the_filter(
        spawn, ros_node, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry
    from rosbags.highlevel import AnyReader

    from heli_flight_test.bag_types import typestore
    first = sim(spawn, lockstep=True, sensor_noise=True)
    estimates = collect(ros_node, Odometry, '/odom/estimate', qos=100)
    diagnostics = collect(ros_node, DiagnosticArray, '/diagnostics', qos=50)
    spawn(executable('heli_navigation', 'estimator'))
    assert spin_until(ros_node, lambda: ros_node.count_publishers('/odom/estimate'), 30.0)
    # heli record's default topics hold odom/estimate beside odom (issue 40)
    recorder = spawn(executable('heli_tools', 'heli'), 'record', '--out', str(tmp_path / 'bag'))

    def recording():
        return all(any(i.node_name == 'recorder' for i in
                       ros_node.get_subscriptions_info_by_topic(topic))
                   for topic in ('/odom', '/odom/estimate'))
    assert spin_until(ros_node, recording, 60.0), 'the recorder did not subscribe'
    spin_until(ros_node, lambda: False, 1.0)
    for _ in range(300):          # until the estimator has matched the sim's topics and flown 3 s
        step(ros_node, 20)
        if spin_until(ros_node, lambda: estimates and _stamp(estimates[-1]) >= 3.0, 0.2):
            break
    assert estimates and _stamp(estimates[-1]) >= 3.0
    spin_until(ros_node, lambda: False, 1.0)
    code, out = recorder.stop()
    assert code == 0, out
    with AnyReader([tmp_path / 'bag'], default_typestore=typestore()) as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
    assert counts.get('/odom/estimate', 0) >= 100 and counts.get('/odom', 0) >= 100, counts

    first.stop()
    ros_node._step_client = None
    sim(spawn, lockstep=True, sensor_noise=True)
    for _ in range(50):          # until the estimator has matched the new sim's topics
        step(ros_node, 20)
        if spin_until(ros_node, lambda: _stamp(estimates[-1]) < 2.9, 0.2):
            break
    assert _stamp(estimates[-1]) < 2.9, _stamp(estimates[-1])
    status = _diagnostic(ros_node, diagnostics)
    assert status['restarts'] == '1', status
