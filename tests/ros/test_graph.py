"""The suite in the ROS graph, across processes: /tf and /tf_static as tf2 publishes them
(with Jazzy's TFMessage type hash), robot_description and the rotor marker to late
subscribers, three namespaced vehicles in lockstep on one clock, and a recorded bag's
Jazzy metadata."""
import io
import math

import pytest
from ros_helpers import collect, sim, step

from conftest import executable, spin_until


def _latched_qos():
    """The QoS of tf2's static listener (tf2_ros qos.hpp)."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(depth=100, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                      reliability=ReliabilityPolicy.RELIABLE)


def _stamp(msg):
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


def test_tf_gives_the_pose_and_late_subscribers_get_the_static_frames(spawn, ros_node):
    from nav_msgs.msg import Odometry
    from std_msgs.msg import String
    from tf2_msgs.msg import TFMessage
    from visualization_msgs.msg import Marker

    from heli_flight_test.bag_types import typestore
    tf = collect(ros_node, TFMessage, '/tf', 1000)
    odom = collect(ros_node, Odometry, '/odom', 1000)
    markers = collect(ros_node, Marker, '/rotor_disc', 100)
    sim(spawn, lockstep=True)
    step(ros_node, 200)
    assert spin_until(ros_node, lambda: len(odom) >= 50 and len(tf) >= 50, 10.0)
    # a lookup of odom -> base_link at a stamp gives the odometry's pose at that stamp
    by_stamp = {_stamp(m): m for m in odom}
    matched = 0
    for message in tf:
        (t,) = message.transforms
        assert (t.header.frame_id, t.child_frame_id) == ('odom', 'base_link')
        pose = by_stamp[_stamp(t)].pose.pose
        assert (t.transform.translation.x, t.transform.translation.y,
                t.transform.translation.z) == (pose.position.x, pose.position.y, pose.position.z)
        assert t.transform.rotation == pose.orientation
        matched += 1
    assert matched >= 50
    # the type hash is Jazzy's (the stand-in tf2_msgs of compat/ has its definition)
    info = ros_node.get_publishers_info_by_topic('/tf')[0]
    assert str(info.topic_type_hash) == typestore().hash_rihs01('tf2_msgs/msg/TFMessage')
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    assert info.qos_profile.reliability == ReliabilityPolicy.RELIABLE   # tf2's /tf QoS (the
    assert info.qos_profile.durability == DurabilityPolicy.VOLATILE     # graph hides depth)
    # late subscribers (after the sim has run) still get the latched topics
    static = collect(ros_node, TFMessage, '/tf_static', _latched_qos())
    description = collect(ros_node, String, '/robot_description', _latched_qos())
    assert spin_until(ros_node, lambda: static and description, 10.0)
    frames = {t.child_frame_id: t for t in static[0].transforms}
    assert set(frames) == {'imu_link', 'gps_link', 'baro_link', 'mag_link', 'altimeter_link',
                           'main_rotor_hub', 'tail_rotor_hub'}
    assert all(t.header.frame_id == 'base_link' for t in frames.values())
    import yourdfpy
    robot = yourdfpy.URDF.load(io.StringIO(description[0].data), load_meshes=False)
    for child, t in frames.items():
        matrix = robot.get_transform(child, 'base_link')
        assert tuple(matrix[:3, 3]) == pytest.approx(
            (t.transform.translation.x, t.transform.translation.y, t.transform.translation.z),
            abs=1e-12)
    assert markers and markers[-1].header.frame_id == 'main_rotor_hub'
    q = markers[-1].pose.orientation
    assert math.isclose(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w, 1.0, rel_tol=1e-12)


def test_three_vehicles_fly_in_lockstep_with_their_own_tf_trees_and_one_clock(spawn, ros_node):
    from nav_msgs.msg import Odometry
    from ros_helpers import TRUTH, call, client
    from rosgraph_msgs.msg import Clock
    from tf2_msgs.msg import TFMessage

    from heli_msgs.srv import Step
    from heli_ros.suite import plan
    params = str(executable('heli_dynamics', 'sim').parents[2] / 'share' / 'heli_dynamics'
                 / 'config' / 'sim.yaml')
    specs = [s for s in plan(vehicles=3) if s.executable in ('sim', 'linearizer')
             or (s.executable == 'hover_hold' and s.namespace == '/heli2')]
    for spec in specs:
        extra = ['-p', 'lockstep:=true'] + [a for k, v in TRUTH.items()
                                            for a in ('-p', f'{k}:={str(v).lower()}')]
        args = spec.arguments(params) + (extra if spec.executable == 'sim' else [])
        spawn(executable(spec.package, spec.executable), *args)
    tf = collect(ros_node, TFMessage, '/tf', 1000)
    clocks = collect(ros_node, Clock, '/clock', 1000)
    odoms = {k: collect(ros_node, Odometry, f'/heli{k}/odom', 1000) for k in (1, 2, 3)}
    steppers = {k: client(ros_node, Step, f'/heli{k}/sim/step') for k in (1, 2, 3)}
    for _ in range(5):          # lockstep across all: every vehicle steps the same 40 steps
        for k in (1, 2, 3):
            assert call(ros_node, steppers[k], Step.Request(steps=40)).success
    assert spin_until(ros_node, lambda: all(len(o) >= 50 for o in odoms.values()), 10.0)
    spin_until(ros_node, lambda: False, 0.5)
    last = {k: _stamp(o[-1]) for k, o in odoms.items()}
    assert len(set(last.values())) == 1 and last[1] == 10**9   # 200 steps: 1 s each
    assert {o[-1].header.frame_id for o in odoms.values()} == {'heli1/odom', 'heli2/odom',
                                                               'heli3/odom'}
    children = {(t.header.frame_id, t.child_frame_id) for m in tf for t in m.transforms}
    assert children == {(f'heli{k}/odom', f'heli{k}/base_link') for k in (1, 2, 3)}
    publishers = ros_node.get_publishers_info_by_topic('/clock')
    assert [p.node_namespace for p in publishers] == ['/heli1']   # one clock owner
    assert clocks and max(c.clock.sec * 10**9 + c.clock.nanosec for c in clocks) == 10**9
    # the one linearizer serves every vehicle: heli2's controller designs from it through
    # its remapped linearize and flies heli2 (stepped on its own from here)
    from heli_msgs.msg import StickCommand
    commands = collect(ros_node, StickCommand, '/heli2/cmd_sticks', 100)
    for _ in range(60):
        assert call(ros_node, steppers[2], Step.Request(steps=4)).success
        if spin_until(ros_node, lambda: commands, 0.5):
            break
    assert commands, 'hover_hold in /heli2 never commanded'


def test_a_recorded_bag_has_jazzys_metadata(spawn, ros_node, tmp_path):
    import yaml
    from mcap.reader import make_reader
    sim(spawn, lockstep=True)
    bag = tmp_path / 'bag'
    heli = executable('heli_tools', 'heli')
    recorder = spawn(heli, 'record', '--out', bag, '/odom', '/tf', '/tf_static', '/clock')
    assert spin_until(ros_node, lambda: any(
        i.node_name == 'recorder' for i in ros_node.get_subscriptions_info_by_topic('/tf')), 20)
    spin_until(ros_node, lambda: False, 1.0)
    step(ros_node, 100)
    spin_until(ros_node, lambda: False, 1.0)
    code, out = recorder.stop()
    assert code == 0, out
    info = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert info['version'] == 9 and info['ros_distro'] == 'jazzy'
    topics = {t['topic_metadata']['name']: t for t in info['topics_with_message_count']}
    assert set(topics) == {'/odom', '/tf', '/tf_static', '/clock'}
    for entry in topics.values():
        meta = entry['topic_metadata']
        assert meta['type_description_hash'].startswith('RIHS01_')
        profiles = meta['offered_qos_profiles']       # v9: a list of maps of strings
        assert isinstance(profiles, list) and profiles
        assert profiles[0]['reliability'] in ('reliable', 'best_effort')
        assert set(profiles[0]['deadline']) == {'sec', 'nsec'}
    assert topics['/tf_static']['topic_metadata']['offered_qos_profiles'][0]['durability'] == \
        'transient_local'
    (mcap_file,) = bag.glob('*.mcap')
    with mcap_file.open('rb') as stream:
        reader = make_reader(stream)
        assert reader.get_header().profile == 'ros2'
        summary = reader.get_summary()
        for channel in summary.channels.values():
            meta = topics[channel.topic]['topic_metadata']
            assert channel.metadata['topic_type_hash'] == meta['type_description_hash']
            assert yaml.safe_load(channel.metadata['offered_qos_profiles']) == \
                meta['offered_qos_profiles']
        records = {m.name: m.metadata for m in reader.iter_metadata()}
    embedded = yaml.safe_load(records['rosbag2']['serialized_metadata'])
    assert embedded['ros_distro'] == 'jazzy' and embedded['version'] == 9
    from heli_flight_test.flight_log import read_flight
    assert len(read_flight(bag).time) >= 20   # and the suite's own reader still reads it


def test_rates_real_time_factor_and_noise_change_at_run_time(spawn, ros_node):
    from nav_msgs.msg import Odometry
    from rcl_interfaces.srv import DescribeParameters
    from ros_helpers import call, client, set_sim_parameters
    odom = collect(ros_node, Odometry, '/odom', 1000)
    sim(spawn, lockstep=True)
    step(ros_node, 200)
    assert spin_until(ros_node, lambda: len([m for m in odom if _stamp(m) > 0]) >= 50, 10.0)
    results = set_sim_parameters(ros_node, odom_rate=100.0, real_time_factor=5.0)
    assert all(r.successful for r in results), results
    for name, value in (('odom_rate', 0.0), ('odom_rate', 1e6), ('imu_rate', 50.0),
                        ('real_time_factor', -1.0)):
        result = set_sim_parameters(ros_node, **{name: value})[0]
        assert not result.successful and result.reason, name
    odom.clear()
    step(ros_node, 200)      # 1 s at the new 100 Hz
    assert spin_until(ros_node, lambda: len(odom) >= 100, 10.0)
    spin_until(ros_node, lambda: False, 0.3)
    assert len(odom) == 100
    # the noise switches at run time: the IMU then reports the truth's covariance
    from sensor_msgs.msg import Imu
    imu = collect(ros_node, Imu, '/imu/data', 100)
    assert set_sim_parameters(ros_node, sensor_noise=True)[0].successful
    step(ros_node, 4)
    assert spin_until(ros_node, lambda: imu, 10.0)
    assert imu[-1].angular_velocity_covariance[0] > 1e-6
    assert set_sim_parameters(ros_node, sensor_noise=False)[0].successful
    imu.clear()
    step(ros_node, 4)
    assert spin_until(ros_node, lambda: imu, 10.0)
    assert imu[-1].angular_velocity_covariance[0] == 1e-9
    describe = client(ros_node, DescribeParameters, '/sim/describe_parameters')
    reply = call(ros_node, describe, DescribeParameters.Request(names=['odom_rate', 'imu_rate']))
    odom_rate, imu_rate = reply.descriptors
    assert not odom_rate.read_only and imu_rate.read_only   # the IMU's noise needs its rate
    assert (odom_rate.floating_point_range[0].from_value,
            odom_rate.floating_point_range[0].to_value) == (1.0, 5000.0)
