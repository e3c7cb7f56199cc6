"""The sim's streaming messages serialized without rclpy's conversion: the bytes rclpy
would publish for /clock, odom, /tf (one odom -> base_link transform), imu/data,
air_data, baro, mag, altimeter and actuators, written into a template per topic (no
rclpy here).

The encoding is plain CDR, little endian (encapsulation 00 01 00 00), as
``rclpy.serialization.serialize_message`` gives with Jazzy's rmw: each primitive aligned
to its size from the start of the payload, a string as its uint32 length with the NUL,
the characters and the NUL, a sequence as its uint32 length and its elements. Each
message here is a header (stamp, frame ids), fixed strings, then primitives: the template
holds the strings, one ``pack_into`` writes the stamp and one the rest. The alignment
padding is zeros here; rclpy leaves whatever was in its buffer there (the bytes differ
run to run), and CDR gives padding no meaning. tests/msgs/test_cdr.py checks every type
against rclpy's serialization of the message the fill functions of :mod:`.messages`,
:mod:`.sensors` and :mod:`.transforms` make from the same values: every byte but the
padding equal, and rclpy reading back the same message.
"""
from __future__ import annotations

import re
import struct

from .messages import (
    TRUTH_COVARIANCE_6,
    air_data_values,
    imu_values,
    odometry_values,
)
from .sensors import actuators_values, magnetic_values, pressure_values, range_values

#: The CDR encapsulation of a little-endian payload.
ENCAPSULATION = b'\x00\x01\x00\x00'
_STAMP = struct.Struct('<iI')


def _string(text: str) -> bytes:
    """A CDR string: uint32 length with the NUL, the UTF-8 characters and the NUL."""
    data = text.encode() + b'\x00'
    return struct.pack('<I', len(data)) + data


def _strings(*texts: str) -> tuple:
    return tuple(_string(text) for text in texts)


class Template:
    """One message: ``prefix`` (the payload before the header's stamp), the stamp, the
    fixed ``chunks`` (CDR strings and sequence lengths, each aligned to 4), the
    primitives ``tail`` (struct codes, e.g. ``'37d'``) that :meth:`write` fills and the
    fixed ``suffix`` (chunks as ``chunks``, after the tail)."""

    def __init__(self, prefix: bytes, chunks: tuple, tail: str, suffix: tuple = ()):
        payload = prefix + b'\x00' * _STAMP.size
        self.stamp_at = len(ENCAPSULATION) + len(prefix)
        #: Byte positions of the alignment padding.
        self.padding: set = set()
        for chunk in chunks:
            payload = self._align(payload, 4) + chunk
        layout = '<'
        tail_at = len(payload)
        for count, code in re.findall(r'(\d*)([a-zA-Z?])', tail):
            for _ in range(int(count or 1)):
                size = struct.calcsize(code)
                pad = -tail_at % size
                self.padding.update(range(len(ENCAPSULATION) + tail_at,
                                          len(ENCAPSULATION) + tail_at + pad))
                layout += 'x' * pad + code
                tail_at += pad + size
        self._tail = struct.Struct(layout)
        self.tail_at = len(ENCAPSULATION) + len(payload)
        payload += b'\x00' * self._tail.size
        for chunk in suffix:
            payload = self._align(payload, 4) + chunk
        self._buffer = bytearray(ENCAPSULATION + payload)

    def _align(self, payload: bytes, size: int) -> bytes:
        pad = -len(payload) % size
        self.padding.update(range(len(ENCAPSULATION) + len(payload),
                                  len(ENCAPSULATION) + len(payload) + pad))
        return payload + b'\x00' * pad

    def write(self, sec: int, nanosec: int, values) -> bytes:
        """The message's bytes at stamp (``sec``, ``nanosec``) with these tail values."""
        _STAMP.pack_into(self._buffer, self.stamp_at, sec, nanosec)
        self._tail.pack_into(self._buffer, self.tail_at, *values)
        return bytes(self._buffer)


class ClockBytes:
    """rosgraph_msgs/Clock."""

    def write(self, sec: int, nanosec: int) -> bytes:
        """The message at (``sec``, ``nanosec``)."""
        return ENCAPSULATION + _STAMP.pack(sec, nanosec)


class OdometryBytes:
    """nav_msgs/Odometry of :func:`.messages.fill_odometry` (truth covariances), and the
    tf2_msgs/TFMessage of its one transform (:func:`.transforms.fill_pose_transform`)."""

    def __init__(self, frame_id: str, child_frame_id: str):
        self.odometry = Template(b'', _strings(frame_id, child_frame_id), '85d')
        # TFMessage: a sequence of one TransformStamped (header, child frame, 7 doubles)
        self.tf = Template(struct.pack('<I', 1), _strings(frame_id, child_frame_id), '7d')
        self.pose: tuple = ()

    def write(self, sec: int, nanosec: int, position_ned, attitude, velocity_frd,
              rates_frd) -> bytes:
        """The odometry (and, for :meth:`transform`, its pose) at the stamp."""
        values = odometry_values(position_ned, attitude, velocity_frd, rates_frd)
        self.pose = values[:7]
        return self.odometry.write(sec, nanosec, self.pose + TRUTH_COVARIANCE_6 + values[7:]
                                   + TRUTH_COVARIANCE_6)

    def transform(self, sec: int, nanosec: int) -> bytes:
        """The /tf message of the pose last written."""
        return self.tf.write(sec, nanosec, self.pose)


class MarkerBytes:
    """visualization_msgs/Marker of one fixed shape (no points, colours, texture, text or
    mesh; a lifetime of 0: forever) at a moving pose: the frame, ``ns``, ``marker_id``,
    ``kind`` (the marker's type), ``action``, ``scale`` (x, y, z [m]), ``color`` (r, g, b,
    a) and ``frame_locked`` given once."""

    def __init__(self, frame_id: str, ns: str, marker_id: int, kind: int, action: int,
                 scale, color, frame_locked: bool):
        empty = struct.pack('<I', 0)           # an empty sequence
        nothing = _string('')
        texture = (_STAMP.pack(0, 0), nothing, nothing, empty)   # header, format, data
        mesh_file = (nothing, empty)                             # filename, data
        self.marker = Template(b'', _strings(frame_id, ns), '3i7d3d4fiI?',
                               (empty, empty, nothing) + texture + (empty, nothing, nothing)
                               + mesh_file + (b'\x00',))
        self._head = (int(marker_id), int(kind), int(action))
        self._tail = (*(float(v) for v in scale), *(float(v) for v in color), 0, 0,
                      bool(frame_locked))

    def write(self, sec: int, nanosec: int, position, orientation) -> bytes:
        """The marker at the stamp at ``position`` (x, y, z [m]) and ``orientation`` (a
        quaternion x, y, z, w) in its frame."""
        return self.marker.write(sec, nanosec, self._head + tuple(position)
                                 + tuple(orientation) + self._tail)


class ImuBytes:
    """sensor_msgs/Imu of :func:`.messages.fill_imu`."""

    def __init__(self, frame_id: str):
        self.imu = Template(b'', _strings(frame_id), '37d')

    def write(self, sec: int, nanosec: int, attitude, rates_frd, specific_force_frd,
              covariances) -> bytes:
        """The IMU message at the stamp; ``covariances`` as :func:`.messages.fill_imu`."""
        q, w, a, (c_q, c_w, c_a) = imu_values(attitude, rates_frd, specific_force_frd,
                                              covariances)
        return self.imu.write(sec, nanosec, q + tuple(c_q) + w + tuple(c_w) + a + tuple(c_a))


class AirDataBytes:
    """heli_msgs/AirData of :func:`.messages.fill_air_data`."""

    def __init__(self, frame_id: str, child_frame_id: str):
        self.air_data = Template(b'', _strings(frame_id, child_frame_id), '17d?')

    def write(self, sec: int, nanosec: int, data, vortex_ring: bool) -> bytes:
        """The air data at the stamp."""
        return self.air_data.write(sec, nanosec, air_data_values(data, vortex_ring))


class PressureBytes:
    """sensor_msgs/FluidPressure of :func:`.sensors.fill_pressure`."""

    def __init__(self, frame_id: str):
        self.pressure = Template(b'', _strings(frame_id), '2d')

    def write(self, sec: int, nanosec: int, pressure: float, variance) -> bytes:
        """The pressure [Pa] at the stamp."""
        return self.pressure.write(sec, nanosec, pressure_values(pressure, variance))


class MagneticBytes:
    """sensor_msgs/MagneticField of :func:`.sensors.fill_magnetic`."""

    def __init__(self, frame_id: str):
        self.magnetic = Template(b'', _strings(frame_id), '12d')

    def write(self, sec: int, nanosec: int, field_frd, variance) -> bytes:
        """The field [T] at the stamp."""
        return self.magnetic.write(sec, nanosec, magnetic_values(field_frd, variance))


class RangeBytes:
    """sensor_msgs/Range of :func:`.sensors.fill_range`; ``kind`` is the message class
    (its radiation constants)."""

    def __init__(self, frame_id: str, kind):
        self.kind = kind
        self.range = Template(b'', _strings(frame_id), 'B5f')

    def write(self, sec: int, nanosec: int, distance: float, spec, variance) -> bytes:
        """The range [m] at the stamp."""
        return self.range.write(sec, nanosec, range_values(self.kind, distance, spec, variance))


class ActuatorsBytes:
    """heli_msgs/Actuators of :func:`.sensors.fill_actuators` for these channel names."""

    def __init__(self, names):
        names = tuple(names)
        self.count = len(names)
        # header (stamp, empty frame_id), string[] names (its length, the names), then
        # float64[] command and position (each its length and doubles) and a bool
        self.actuators = Template(b'', (_string(''), struct.pack('<I', self.count))
                                  + _strings(*names), f'I{self.count}dI{self.count}d?')

    def write(self, sec: int, nanosec: int, commands, positions, servo_dynamics: bool) -> bytes:
        """The commands and positions [rad] at the stamp."""
        command, position, servos = actuators_values(commands, positions, servo_dynamics)
        return self.actuators.write(sec, nanosec, (self.count,) + command + (self.count,)
                                    + position + (servos,))
