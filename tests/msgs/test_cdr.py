"""The pre-serialized messages of heli_msgs_py.cdr equal rclpy's serialization of the same
messages filled by the fill functions, byte for byte but the alignment padding (rclpy
leaves its buffer's old bytes there; here they are zeros), and rclpy reads them back as
the same messages, for any values and frame names."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_msgs_py.cdr import (
    ActuatorsBytes,
    AirDataBytes,
    ClockBytes,
    ImuBytes,
    MagneticBytes,
    MarkerBytes,
    OdometryBytes,
    PressureBytes,
    RangeBytes,
)
from heli_msgs_py.frames import attitude_ned_frd_to_enu_flu
from heli_msgs_py.messages import fill_air_data, fill_imu, fill_odometry
from heli_msgs_py.sensors import fill_actuators, fill_magnetic, fill_pressure, fill_range
from heli_msgs_py.transforms import fill_pose_transform

finite = st.floats(-1e6, 1e6, allow_nan=False)
vectors = st.tuples(finite, finite, finite)
#: Unit quaternions (w, x, y, z) from any nonzero 4-vector.
quaternions = st.tuples(finite, finite, finite, finite).filter(
    lambda q: np.linalg.norm(q) > 1e-3).map(lambda q: tuple(np.asarray(q) / np.linalg.norm(q)))
#: Frame names of every length modulo the CDR alignments (and empty, and not ASCII).
frames = st.text(st.sampled_from('abcdefghijklmnopqrstuvwxyz_/0123456789é'), max_size=23)
stamps = st.tuples(st.integers(-2**31, 2**31 - 1), st.integers(0, 999_999_999))
covariance = st.lists(finite, min_size=9, max_size=9)


def _same(mine: bytes, template, msg) -> None:
    """``mine`` is rclpy's serialization of ``msg`` but the padding of ``template``."""
    from rclpy.serialization import deserialize_message, serialize_message
    theirs = serialize_message(msg)
    assert len(mine) == len(theirs)
    assert all(mine[k] == 0 for k in template.padding)
    assert [b for k, b in enumerate(mine) if k not in template.padding] == \
        [b for k, b in enumerate(theirs) if k not in template.padding]
    # read back as rclpy reads its own bytes (float32 fields come back rounded)
    assert deserialize_message(mine, type(msg)) == deserialize_message(theirs, type(msg))


def _time(sec, nanosec):
    from builtin_interfaces.msg import Time
    return Time(sec=sec, nanosec=nanosec)


@settings(max_examples=200, deadline=None)
@given(stamps)
def test_clock(stamp):
    from rclpy.serialization import serialize_message
    from rosgraph_msgs.msg import Clock
    assert ClockBytes().write(*stamp) == serialize_message(Clock(clock=_time(*stamp)))


@settings(max_examples=300, deadline=None)
@given(stamps, frames, frames, vectors, quaternions, vectors, vectors)
def test_odometry_and_its_transform(stamp, frame, child, position, attitude, velocity, rates):
    from geometry_msgs.msg import TransformStamped
    from nav_msgs.msg import Odometry
    from tf2_msgs.msg import TFMessage
    writer = OdometryBytes(frame, child)
    odometry = fill_odometry(Odometry(), position, attitude, velocity, rates, _time(*stamp),
                             frame, child)
    _same(writer.write(*stamp, position, attitude, velocity, rates), writer.odometry, odometry)
    o = odometry.pose.pose.orientation     # against the frames' own conversion
    np.testing.assert_allclose([o.w, o.x, o.y, o.z], attitude_ned_frd_to_enu_flu(attitude),
                               rtol=0, atol=1e-12)
    transform = TFMessage(transforms=[fill_pose_transform(TransformStamped(), odometry)])
    _same(writer.transform(*stamp), writer.tf, transform)


@settings(max_examples=300, deadline=None)
@given(stamps, frames, quaternions, vectors, vectors,
       st.none() | st.tuples(covariance, covariance, covariance))
def test_imu(stamp, frame, attitude, rates, accel, covariances):
    from sensor_msgs.msg import Imu
    writer = ImuBytes(frame)
    _same(writer.write(*stamp, attitude, rates, accel, covariances), writer.imu,
          fill_imu(Imu(), attitude, rates, accel, _time(*stamp), frame, covariances))


class _Air:
    """The fields of heli_dynamics.air.AirData that the fills read."""

    def __init__(self, values):
        self.wind, self.turbulence = values[0:3], values[3:6]
        self.turbulence_rates, self.air_velocity = values[6:9], values[9:12]
        self.airspeed, self.density, self.pressure, self.temperature, self.height = values[12:]


@settings(max_examples=200, deadline=None)
@given(stamps, frames, frames, st.lists(finite, min_size=17, max_size=17), st.booleans())
def test_air_data(stamp, frame, child, values, vortex_ring):
    from heli_msgs.msg import AirData
    writer, data = AirDataBytes(frame, child), _Air(values)
    _same(writer.write(*stamp, data, vortex_ring), writer.air_data,
          fill_air_data(AirData(), data, vortex_ring, _time(*stamp), frame, child))


@settings(max_examples=200, deadline=None)
@given(stamps, frames, finite, st.none() | finite, vectors)
def test_pressure_and_magnetic_field(stamp, frame, pressure, variance, field):
    from sensor_msgs.msg import FluidPressure, MagneticField
    writer = PressureBytes(frame)
    _same(writer.write(*stamp, pressure, variance), writer.pressure,
          fill_pressure(FluidPressure(), pressure, variance, _time(*stamp), frame))
    writer = MagneticBytes(frame)
    _same(writer.write(*stamp, field, variance), writer.magnetic,
          fill_magnetic(MagneticField(), field, variance, _time(*stamp), frame))


@settings(max_examples=200, deadline=None)
@given(stamps, frames, st.floats(-1e30, 1e30) | st.sampled_from([np.inf, -np.inf]),
       st.sampled_from(['ultrasound', 'infrared']), st.none() | st.floats(0.0, 1e30))
def test_range(stamp, frame, distance, kind, variance):
    from sensor_msgs.msg import Range

    from heli_dynamics.sensors.rangefinder import RangeSpec
    spec = RangeSpec(kind=kind)
    writer = RangeBytes(frame, Range)
    _same(writer.write(*stamp, distance, spec, variance), writer.range,
          fill_range(Range(), distance, spec, variance, _time(*stamp), frame))


@settings(max_examples=200, deadline=None)
@given(stamps, st.lists(finite, min_size=4, max_size=4), st.lists(finite, min_size=4,
                                                                  max_size=4), st.booleans())
def test_actuators(stamp, commands, positions, servos):
    from heli_dynamics.labels import INPUTS
    from heli_msgs.msg import Actuators
    writer = ActuatorsBytes(INPUTS)
    _same(writer.write(*stamp, commands, positions, servos), writer.actuators,
          fill_actuators(Actuators(), INPUTS, commands, positions, servos, _time(*stamp)))


@settings(max_examples=200, deadline=None)
@given(stamps, frames, frames, st.integers(-2**31, 2**31 - 1), st.integers(0, 11),
       st.integers(0, 3), vectors, quaternions, vectors,
       st.tuples(*[st.floats(0.0, 1.0, width=32)] * 4), st.booleans())
def test_marker(stamp, frame, ns, marker_id, kind, action, position, attitude, scale, color,
                locked):
    from visualization_msgs.msg import Marker
    writer = MarkerBytes(frame, ns, marker_id, kind, action, scale, color, locked)
    w, x, y, z = attitude
    marker = Marker(ns=ns, id=marker_id, type=kind, action=action, frame_locked=locked)
    marker.header.stamp, marker.header.frame_id = _time(*stamp), frame
    p, q = marker.pose.position, marker.pose.orientation
    p.x, p.y, p.z = position
    q.x, q.y, q.z, q.w = x, y, z, w
    marker.scale.x, marker.scale.y, marker.scale.z = scale
    c = marker.color
    c.r, c.g, c.b, c.a = color
    _same(writer.write(*stamp, position, (x, y, z, w)), writer.marker, marker)
