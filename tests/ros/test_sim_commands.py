"""The sim's command paths across processes: command time-out (hold_trim, hold_last), joy,
pause, and the parameters that take effect at run time.

Expected values come from the ROS-free Simulator run in this process with the inputs the
sim should hold: lockstep is deterministic and both run the same compiled model, so the
IMU's specific force must agree to rounding (1e-9 m/s^2).
"""
import math

import numpy as np
import pytest
from ros_helpers import call, client, collect, deliver, set_sim_parameters, sim, step

from conftest import spin_until

pytestmark = pytest.mark.ros

DT = 0.005               # the sim's default physics step [s]
ATOL = 1e-9              # [m/s^2] same code, same inputs: equal up to rounding


def _reference(inputs_at):
    """Specific force FLU [m/s^2] after each step of an in-process sim at hover, 5 m (the
    node's start), holding ``inputs_at(step, time)`` before each step; key = step count."""
    from heli_dynamics.condition import FlightCondition
    from heli_dynamics.model import XCellModel
    from heli_dynamics.params import load_params
    from heli_dynamics.simulator import Simulator
    from heli_msgs_py.frames import frd_to_flu
    ref = Simulator(XCellModel(load_params('gavrilets')), DT)
    ref.reset(FlightCondition.hover(), 5.0)
    trim = ref.trim_inputs.copy()
    out = {}
    for k in range(1, 61):
        ref.set_inputs(inputs_at(k, ref.time, trim))
        ref.step()
        out[k] = frd_to_flu(ref.specific_force())
    return out, trim


def _imu_at(node, imu, steps):
    """The IMU message stamped at ``steps`` physics steps."""
    def found():
        return [m for m in imu if round((m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec)
                                        / DT) == steps]
    assert spin_until(node, found, 10.0), f'no imu/data at step {steps}'
    a = found()[-1].linear_acceleration
    return np.array([a.x, a.y, a.z])


def _started(spawn, node, **params):
    """A lockstep sim stepped once, with a publisher matched to its cmd_sticks."""
    from sensor_msgs.msg import Imu

    from heli_msgs.msg import StickCommand
    imu = collect(node, Imu, 'imu/data', 100)
    pub = node.create_publisher(StickCommand, 'cmd_sticks', 10)
    process = sim(spawn, lockstep=True, **params)
    step(node, 1)
    assert spin_until(node, lambda: pub.get_subscription_count() > 0, 10.0)
    return process, imu, pub


def _send(node, pub, sticks):
    from heli_msgs.msg import StickCommand
    from heli_msgs_py.messages import fill_sticks
    deliver(node, pub, fill_sticks(StickCommand(), sticks))


@pytest.mark.parametrize('policy', ['hold_trim', 'hold_last'])
def test_command_timeout_policy(spawn, ros_node, policy):
    timeout = 0.1
    process, imu, pub = _started(spawn, ros_node, command_timeout=timeout, on_timeout=policy)
    commanded_at = DT                    # the command arrives after the first step

    def inputs(k, now, trim):
        command = trim + np.array([0.02, 0.0, 0.0, 0.0])
        if k == 1:
            return trim
        if policy == 'hold_trim' and now - commanded_at > timeout:
            return trim
        return command

    expected, trim = _reference(inputs)
    _send(ros_node, pub, inputs(2, commanded_at, trim))
    step(ros_node, 9)                    # 10 steps, 0.05 s: within the time-out
    np.testing.assert_allclose(_imu_at(ros_node, imu, 10), expected[10], atol=ATOL)
    step(ros_node, 50)                   # 60 steps, 0.3 s: 0.2 s past it
    got = _imu_at(ros_node, imu, 60)
    np.testing.assert_allclose(got, expected[60], atol=ATOL)
    # and the policy is visible: trim thrust back (hold_trim) or the climb kept (hold_last)
    climbing = got[2] > 9.9
    assert climbing == (policy == 'hold_last'), got
    assert process.proc.poll() is None


def test_run_time_settings_take_effect_or_are_refused(spawn, ros_node):
    process, imu, pub = _started(spawn, ros_node, command_timeout=100.0)
    refused = set_sim_parameters(ros_node, on_timeout='garbage')[0]
    assert not refused.successful and 'hold_trim, hold_last' in refused.reason
    for name, value, says in (('joy_axes', [100, 0, 3, 4], '[-1, 64]'),
                              ('joy_scales', [math.nan, -1.0, -1.0, -1.0], 'finite'),
                              ('command_timeout', math.nan, 'command_timeout'),
                              ('physics_rate', 400.0, 'read-only')):
        result = set_sim_parameters(ros_node, **{name: value})[0]
        assert not result.successful and says in result.reason, (name, result.reason)
    accepted = set_sim_parameters(ros_node, command_timeout=0.1, on_timeout='hold_trim')
    assert all(r.successful for r in accepted), accepted

    expected, trim = _reference(lambda k, now, trim: trim if k == 1 or now - DT > 0.1
                                else trim + np.array([0.02, 0.0, 0.0, 0.0]))
    _send(ros_node, pub, trim + np.array([0.02, 0.0, 0.0, 0.0]))
    step(ros_node, 59)                   # the new time-out acted: back to the trim sticks
    np.testing.assert_allclose(_imu_at(ros_node, imu, 60), expected[60], atol=ATOL)
    assert process.proc.poll() is None


def test_joy_axes_map_to_sticks_about_the_trim(spawn, ros_node):
    from sensor_msgs.msg import Imu, Joy

    from heli_dynamics.model import XCellModel
    from heli_dynamics.params import load_params
    imu = collect(ros_node, Imu, 'imu/data', 100)
    joy = ros_node.create_publisher(Joy, 'joy', 10)
    # collective on axis 2 at +0.5 of its limit per unit, lateral on axis 0, the others off
    sim(spawn, lockstep=True, command_timeout=100.0, joy_axes='[2, -1, 0, -1]',
        joy_scales='[0.5, 1.0, -0.25, 1.0]')
    step(ros_node, 1)
    assert spin_until(ros_node, lambda: joy.get_subscription_count() > 0, 10.0)
    limits = np.array(XCellModel(load_params('gavrilets')).input_limits)
    axes = [0.4, 0.9, 0.2]               # axis 1 is mapped to nothing: ignored

    def inputs(k, now, trim):
        moved = trim + np.array([0.5 * 0.2, 0.0, -0.25 * 0.4, 0.0]) * limits
        return trim if k == 1 else moved

    expected, _ = _reference(inputs)
    deliver(ros_node, joy, Joy(axes=axes))
    step(ros_node, 9)
    np.testing.assert_allclose(_imu_at(ros_node, imu, 10), expected[10], atol=ATOL)


def test_pause_stops_the_clock_and_resumes_without_a_jump(spawn, ros_node):
    from rosgraph_msgs.msg import Clock
    from std_srvs.srv import SetBool
    clock = collect(ros_node, Clock, '/clock', 100)
    sim(spawn)
    pause = client(ros_node, SetBool, '/sim/pause')

    def now():
        stamp = clock[-1].clock
        return stamp.sec + 1e-9 * stamp.nanosec

    assert spin_until(ros_node, lambda: clock and now() > 0.5, 20.0)
    assert call(ros_node, pause, SetBool.Request(data=True)).message == 'paused'
    spin_until(ros_node, lambda: False, 0.3)        # messages in flight arrive
    paused_at = now()
    spin_until(ros_node, lambda: False, 1.0)
    assert now() == paused_at                       # nothing stepped while paused
    assert call(ros_node, pause, SetBool.Request(data=False)).message == 'running'
    spin_until(ros_node, lambda: False, 1.0)
    # 1 s of wall time at real-time factor 1 (0.3 s for scheduling on 2 cores); without
    # the resync it would jump by the 1.3 s spent paused as well
    assert now() - paused_at == pytest.approx(1.0, abs=0.3)


def test_a_hard_landing_after_a_lift_off_is_said_as_one(spawn, ros_node):
    """The flight-mode events were logged from one call site at two severities (info for a
    lift-off, error for a stop); rclpy refuses that (ValueError), and a hard landing after
    a lift-off was reported as "integration error: Logger severity cannot be changed"."""
    from heli_dynamics.model import XCellModel
    from heli_dynamics.params import load_params
    collective = XCellModel(load_params('gavrilets')).input_limits[0]   # +- [rad]
    process, _, pub = _started(spawn, ros_node, initial_altitude=0.0, command_timeout=100.0)
    _send(ros_node, pub, np.array([collective, 0.136, 0.0, 0.0]))   # full up, trim pedal
    step(ros_node, 400)                                      # 2 s up
    _send(ros_node, pub, np.array([-collective, 0.136, 0.0, 0.0]))
    from heli_msgs.srv import Step
    for _ in range(3):                                       # and down, hard: the sim stops
        call(ros_node, ros_node._step_client, Step.Request(steps=400))
    assert spin_until(ros_node, lambda: 'hard landing' in process.output, 10.0), \
        process.output[-2000:]
    assert 'lifted off' in process.output and 'integration error' not in process.output
