"""The sim's highest-rate messages serialized without rclpy's conversion: the bytes rclpy
would publish for /clock, odom, /tf (one odom -> base_link transform) and imu/data,
written into a template per topic (no rclpy here).

The encoding is plain CDR, little endian (encapsulation 00 01 00 00), as
``rclpy.serialization.serialize_message`` gives with Jazzy's rmw: integers and doubles
aligned to their size from the start of the payload, a string as its uint32 length with
the characters and the NUL. Each message here is a header (stamp, frame ids), then only
doubles: the template holds the strings, and one ``pack_into`` writes the stamp and one
the doubles. The alignment padding is zeros here; rclpy leaves whatever was in its
buffer there (the bytes differ run to run), and CDR gives padding no meaning.
tests/msgs/test_cdr.py checks every type against rclpy's serialization of the message
the fill functions of :mod:`.messages` and :mod:`.transforms` make from the same
values: every byte but the padding equal, and rclpy reading back the same message.
"""
from __future__ import annotations

import struct

from .messages import TRUTH_COVARIANCE_6, imu_values, odometry_values

#: The CDR encapsulation of a little-endian payload.
ENCAPSULATION = b'\x00\x01\x00\x00'
_STAMP = struct.Struct('<iI')


def _string(text: str) -> bytes:
    """A CDR string: uint32 length with the NUL, the UTF-8 characters and the NUL."""
    data = text.encode() + b'\x00'
    return struct.pack('<I', len(data)) + data


def _padded(payload: bytes, size: int) -> bytes:
    """``payload`` padded with zeros to the next multiple of ``size``."""
    return payload + b'\x00' * (-len(payload) % size)


class Template:
    """One message of fixed strings: ``prefix`` (the payload up to the stamp), the stamp,
    then ``strings`` (payload bytes up to the doubles, unpadded) and ``doubles`` of them."""

    def __init__(self, prefix: bytes, strings: bytes, doubles: int):
        self.stamp_at = len(ENCAPSULATION) + len(prefix)
        unpadded = prefix + b'\x00' * _STAMP.size + strings
        head = _padded(unpadded, 8)
        self.doubles_at = len(ENCAPSULATION) + len(head)
        #: Byte positions of the padding before the doubles (and between strings).
        self.padding = set(range(len(ENCAPSULATION) + len(unpadded), self.doubles_at))
        self._doubles = struct.Struct(f'<{doubles}d')
        self._buffer = bytearray(ENCAPSULATION + head + b'\x00' * self._doubles.size)

    def write(self, sec: int, nanosec: int, doubles) -> bytes:
        """The message's bytes at stamp (``sec``, ``nanosec``) with these doubles."""
        _STAMP.pack_into(self._buffer, self.stamp_at, sec, nanosec)
        self._doubles.pack_into(self._buffer, self.doubles_at, *doubles)
        return bytes(self._buffer)


def _header_template(frame_id: str, *more: str, doubles: int, prefix: bytes = b'') -> Template:
    strings, gaps = _string(frame_id), []
    for text in more:
        start = len(ENCAPSULATION) + len(prefix) + _STAMP.size + len(strings)
        strings = _padded(strings, 4)
        gaps.append(range(start, len(ENCAPSULATION) + len(prefix) + _STAMP.size + len(strings)))
        strings += _string(text)
    template = Template(prefix, strings, doubles)
    template.padding.update(*gaps)
    return template


class ClockBytes:
    """rosgraph_msgs/Clock."""

    def write(self, sec: int, nanosec: int) -> bytes:
        """The message at (``sec``, ``nanosec``)."""
        return ENCAPSULATION + _STAMP.pack(sec, nanosec)


class OdometryBytes:
    """nav_msgs/Odometry of :func:`.messages.fill_odometry` (truth covariances), and the
    tf2_msgs/TFMessage of its one transform (:func:`.transforms.fill_pose_transform`)."""

    def __init__(self, frame_id: str, child_frame_id: str):
        self.odometry = _header_template(frame_id, child_frame_id, doubles=85)
        # TFMessage: a sequence of one TransformStamped (header, child frame, 7 doubles)
        self.tf = _header_template(frame_id, child_frame_id, doubles=7,
                                   prefix=struct.pack('<I', 1))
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


class ImuBytes:
    """sensor_msgs/Imu of :func:`.messages.fill_imu`."""

    def __init__(self, frame_id: str):
        self.imu = _header_template(frame_id, doubles=37)

    def write(self, sec: int, nanosec: int, attitude, rates_frd, specific_force_frd,
              covariances) -> bytes:
        """The IMU message at the stamp; ``covariances`` as :func:`.messages.fill_imu`."""
        q, w, a, (c_q, c_w, c_a) = imu_values(attitude, rates_frd, specific_force_frd,
                                              covariances)
        return self.imu.write(sec, nanosec, q + tuple(c_q) + w + tuple(c_w) + a + tuple(c_a))
