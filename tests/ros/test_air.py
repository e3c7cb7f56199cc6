"""The air on ROS, across processes: air_data, ~/gust, run-time wind and turbulence settings,
/diagnostics in the vortex ring state, and a turbulent flight validated with its air data."""
import json
import math

import pytest
from ros_helpers import call, client, collect, deliver, set_sim_parameters, sim, step

from conftest import executable, spin_until


def _air(ros_node):
    from heli_msgs.msg import AirData
    return collect(ros_node, AirData, '/air_data')


def test_air_data_follows_the_wind_setting_and_refuses_bad_values(spawn, ros_node):
    air = _air(ros_node)
    sim(spawn, lockstep=True, wind_speed=4.0, wind_from_deg=90.0)
    step(ros_node, 20)
    assert spin_until(ros_node, lambda: air, 10.0)
    last = air[-1]
    # from the east: the air moves west, ENU x negative (tolerance: float formatting of 4 m/s)
    assert (last.wind.x, last.wind.y, last.wind.z) == pytest.approx((-4.0, 0.0, 0.0), abs=1e-9)
    assert last.airspeed == pytest.approx(4.0, abs=0.05)    # hovering, trimmed in that wind
    assert last.density == pytest.approx(1.2244, abs=1e-3)   # ISA at 5 m
    assert last.static_pressure == pytest.approx(101265.0, abs=5.0)
    assert last.height_above_ground == pytest.approx(5.0, abs=0.05)
    assert not last.vortex_ring_state and last.header.frame_id == 'odom'
    results = set_sim_parameters(ros_node, wind_speed=-1.0, turbulence='hurricane',
                                 turbulence_seed=-5)
    assert [r.successful for r in results] == [False, False, False]
    assert all(r.reason for r in results)
    assert all(r.successful for r in set_sim_parameters(ros_node, wind_speed=8.0))
    air.clear()
    step(ros_node, 20)
    assert spin_until(ros_node, lambda: air, 10.0)
    assert math.hypot(air[-1].wind.x, air[-1].wind.y) == pytest.approx(8.0, abs=1e-9)


def test_gust_service_moves_the_air_and_refuses_bad_requests(spawn, ros_node):
    from heli_msgs.srv import Gust
    air = _air(ros_node)
    sim(spawn, lockstep=True)
    gust = client(ros_node, Gust, '/sim/gust')
    for bad in (dict(amplitude=[math.nan, 0.0, 0.0], length=[10.0, 10.0, 10.0]),
                dict(amplitude=[1.0, 0.0, 0.0], length=[0.0, 10.0, 10.0]),
                dict(amplitude=[100.0, 0.0, 0.0], length=[10.0, 10.0, 10.0]),
                dict(amplitude=[1.0, 0.0, 0.0], length=[10.0, 10.0, 10.0], hold=-1.0)):
        answer = call(ros_node, gust, Gust.Request(**bad))
        assert not answer.success and 'gust refused' in answer.message
    answer = call(ros_node, gust, Gust.Request(amplitude=[0.0, 0.0, 2.0],
                                               length=[5.0, 5.0, 5.0], hold=math.inf))
    assert answer.success
    step(ros_node, 2000)     # 10 s at >= 1 m/s: the 5 m ramp is over, the gust stays
    assert spin_until(ros_node, lambda: air and air[-1].header.stamp.sec >= 10, 20.0)
    # 2 m/s upwards in FLU at the start (level, heading north): ENU z +2
    assert air[-1].turbulence.z == pytest.approx(2.0, abs=0.05)


def test_same_turbulence_seed_same_flight_across_processes(spawn, ros_node):
    from nav_msgs.msg import Odometry
    finals = []
    for _ in range(2):
        odom = collect(ros_node, Odometry, '/odom')
        proc = sim(spawn, lockstep=True, turbulence='moderate', turbulence_seed=5)
        step(ros_node, 400)
        assert spin_until(ros_node, lambda: odom and odom[-1].header.stamp.sec >= 2, 10.0)
        pose = odom[-1].pose.pose
        finals.append((pose.position.x, pose.position.y, pose.position.z, pose.orientation.w))
        proc.stop()
    assert finals[0] == finals[1]        # bit-identical: the same seed, the same air
    assert finals[0][:3] != (0.0, 0.0, 5.0)


def test_diagnostics_say_vortex_ring_state(spawn, ros_node):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus

    from heli_msgs.srv import Reset
    diagnostics = collect(ros_node, DiagnosticArray, '/diagnostics')
    sim(spawn, lockstep=True)
    reset = client(ros_node, Reset, '/sim/reset')
    request = Reset.Request(altitude=50.0)
    request.condition.kind = request.condition.BODY_VELOCITY
    request.condition.w = 3.0            # 0.65 v_h descent
    answer = call(ros_node, reset, request)
    assert answer.success and 'vortex ring state' in answer.message
    step(ros_node, 20)

    def warned():
        return any(s.level == DiagnosticStatus.WARN and 'vortex ring state' in s.message
                   for a in diagnostics for s in a.status if s.name.startswith('sim'))
    assert spin_until(ros_node, warned, 10.0)


def test_turbulent_flight_validates_with_its_air_data(spawn, ros_node, tmp_path):
    # lockstep, so the flight is the same on any machine (a free-running sim applies a
    # command when it arrives, which on a loaded machine was 0.3 s of sim time after its
    # stamp): light turbulence (sigma_w 0.77 m/s) in a 3 m/s wind, reset to trim there,
    # 2 s of trim, a 0.5 deg longitudinal doublet of 2 x 0.5 s, 3 s of trim, recorded by
    # `heli record` and validated
    import subprocess

    from test_flight_test import _heli, _wait_recording

    from heli_msgs.msg import StickCommand
    from heli_msgs.srv import Reset
    sim(spawn, lockstep=True, command_timeout=100.0, turbulence='light', turbulence_seed=3,
        wind_speed=3.0)
    spawn(executable('heli_linearizer', 'modal_report'))
    reset = call(ros_node, client(ros_node, Reset, '/sim/reset'), Reset.Request(altitude=5.0))
    assert reset.success and len(reset.u_trim) == 4, reset.message
    pub = ros_node.create_publisher(StickCommand, '/cmd_sticks', 10)
    bag = tmp_path / 'turbulent'
    recorder = spawn(*_heli('record', '--out', bag))
    _wait_recording(ros_node, ('/odom', '/air_data', '/cmd_sticks', '/clock'))
    amplitude = math.radians(0.5)
    now = step(ros_node, 1).stamp
    # the sticks held from 0, 2, 2.5 and 3 s: trim, +, -, trim (steps of 5 ms)
    for deviation, steps in ((0.0, 400), (amplitude, 100), (-amplitude, 100), (0.0, 600)):
        cmd = StickCommand(collective=reset.u_trim[0], pedal=reset.u_trim[1],
                           lateral=reset.u_trim[2], longitudinal=reset.u_trim[3] + deviation)
        cmd.header.stamp = now
        deliver(ros_node, pub, cmd)   # the command reaches the sim first
        now = step(ros_node, steps).stamp
    spin_until(ros_node, lambda: False, 1.0)
    recorder.stop()
    done = subprocess.run(_heli('validate', bag, '--json'), capture_output=True, text=True,
                          timeout=60)
    report = json.loads(done.stdout)
    print('turbulent:', report['summary_nrmse'], report['lowest_correlation'])
    assert report['disturbance_input'] and 'wind' in report['condition']
    assert done.returncode == 0 and report['passed']
