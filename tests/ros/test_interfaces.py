"""heli_msgs interfaces import and cross real process boundaries (issue 2)."""
import math
import time

import pytest
from ros_helpers import settle

from conftest import PYTHON, executable, spin_until
from heli_tools.probes import probe

pytestmark = pytest.mark.ros

PUBLISHER = '''
import sys, time, rclpy
from heli_msgs.msg import StickCommand
rclpy.init()
node = rclpy.create_node("stick_publisher")
pub = node.create_publisher(StickCommand, "cmd_sticks", 10)
msg = StickCommand(collective=0.11, longitudinal=-0.02, lateral=0.03, pedal=0.25)
msg.header.frame_id = "base_link"
for _ in range(200):
    msg.header.stamp.sec += 1
    pub.publish(msg)
    time.sleep(0.05)
'''


def test_interfaces_import_with_their_fields():
    from heli_msgs.msg import FlightCondition, LinearModel, ModalReport, Mode, StickCommand
    from heli_msgs.srv import Linearize, Trim
    assert set(StickCommand.get_fields_and_field_types()) == {
        'header', 'collective', 'longitudinal', 'lateral', 'pedal'}
    assert (FlightCondition.HOVER, FlightCondition.BODY_VELOCITY, FlightCondition.AIRSPEED) == (0, 1, 2)
    assert 'a' in LinearModel.get_fields_and_field_types()
    assert ModalReport.get_fields_and_field_types()['modes'] == 'sequence<heli_msgs/Mode>'
    assert 'damping_ratio' in Mode.get_fields_and_field_types()
    assert 'condition' in Trim.Request.get_fields_and_field_types()
    assert 'model' in Linearize.Response.get_fields_and_field_types()


def test_stick_command_published_in_one_process_arrives_in_another(spawn, ros_node):
    from heli_msgs.msg import StickCommand
    received = []
    ros_node.create_subscription(StickCommand, 'cmd_sticks', received.append, 10)
    spawn(PYTHON, '-c', PUBLISHER)
    assert spin_until(ros_node, lambda: len(received) >= 3, timeout=20.0), 'no StickCommand arrived'
    msg = received[-1]
    assert (msg.collective, msg.longitudinal, msg.lateral, msg.pedal) == (0.11, -0.02, 0.03, 0.25)
    assert msg.header.frame_id == 'base_link'
    assert received[-1].header.stamp.sec > received[0].header.stamp.sec


def _call(node, client, request, timeout=10.0):
    future = client.call_async(request)
    assert spin_until(node, future.done, timeout), 'service did not answer'
    return future.result()


def test_trim_service_in_one_process_answers_a_client_in_another(spawn, ros_node):
    from heli_dynamics.condition import FlightCondition
    from heli_dynamics.model import XCellModel
    from heli_dynamics.params import load_params
    from heli_dynamics.trim import find_trim
    from heli_msgs.srv import Trim

    server = spawn(executable('heli_linearizer', 'linearizer'))
    client = ros_node.create_client(Trim, 'trim')
    deadline = time.monotonic() + 20.0
    while not client.wait_for_service(timeout_sec=0.5):
        assert time.monotonic() < deadline, 'trim service never appeared'
    settle(ros_node, client, probe(Trim))       # the answer path too (ros_helpers)

    request = Trim.Request()
    request.condition.kind = request.condition.BODY_VELOCITY
    request.condition.u = 10.0
    request.condition.parameter_set = 'paper'
    reply = _call(ros_node, client, request)
    assert reply.success, reply.message
    # the same trim computed in this process: identical code, so agreement to rounding
    local = find_trim(XCellModel(load_params('paper')), FlightCondition.body_velocity(10.0))
    assert list(reply.state_names)[:3] == ['u', 'v', 'w']
    assert reply.x_trim[0] == 10.0
    assert max(abs(a - b) for a, b in zip(reply.u_trim, local.inputs)) < 1e-12
    assert max(abs(r) for r in reply.residuals) < 1e-9
    quantities = dict(zip(reply.quantity_names, reply.quantities))
    assert math.isclose(quantities['T_MR'], local.quantities['T_MR'], rel_tol=1e-12)

    bad = Trim.Request()
    bad.condition.kind = 7
    reply = _call(ros_node, client, bad)
    assert not reply.success and 'kind' in reply.message

    nan = Trim.Request()
    nan.condition.kind = nan.condition.BODY_VELOCITY
    nan.condition.u = float('nan')
    reply = _call(ros_node, client, nan)
    assert not reply.success and 'u must be finite' in reply.message

    unknown = Trim.Request()
    unknown.condition.parameter_set = 'no_such_set'
    reply = _call(ros_node, client, unknown)
    # a remote caller is told the set is not available, not whether some path exists
    assert not reply.success and 'is not available (known sets: gavrilets, paper' in reply.message

    code, output = server.stop()
    assert code == 0, output
