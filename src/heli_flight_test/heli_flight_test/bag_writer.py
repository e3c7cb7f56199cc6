"""A rosbag2 writer (MCAP storage, metadata version 9) that bounds memory and crash loss.

``rosbags`` keeps the open MCAP chunk in memory and writes it once it passes 1 MiB.
:class:`BagWriter` also closes the chunk every ``flush_period`` seconds and flushes the
file to the operating system, so:

* memory holds at most one chunk (<= 1 MiB plus one message) and one index record
  (about 100 bytes) per written chunk;
* a process killed without warning (SIGKILL) loses at most the messages of the last
  ``flush_period`` seconds; what was flushed is in the kernel and survives the process
  (not a power cut: that would need fsync). :func:`heli_flight_test.reindex.reindex`
  makes such a file a complete bag again.

The bag is what Jazzy's recorder writes (realism-reference section 6): ``ros_distro`` is
the environment's ``ROS_DISTRO`` (rosbags writes ``rosbags``), and each MCAP channel's
metadata holds ``topic_type_hash`` next to ``offered_qos_profiles`` (rosbags writes only
the QoS). Both go through two hooks on the rosbags MCAP storage of the pinned version
(:func:`_jazzy_storage`).

A clean :meth:`close` writes the MCAP summary and ``metadata.yaml``. While the writer
is open it holds an exclusive lock (``flock``) on its MCAP file, which
:func:`being_written` tests: a recovery tool must not touch a bag that is being recorded.
The kernel drops the lock when the process dies, however it dies.
"""
from __future__ import annotations

import fcntl
import os
import shutil
import time
from io import BytesIO
from pathlib import Path
from typing import Any

import yaml
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.storage_mcap import Channel, write_channel, write_string

#: Default longest time [s] between chunk flushes: the most a SIGKILL can lose.
FLUSH_PERIOD = 0.25


class BagWriter:
    """Writes serialized (CDR) messages into a new bag directory ``path``."""

    def __init__(self, path, typestore, flush_period: float = FLUSH_PERIOD, clock=time.monotonic):
        self.path = Path(path)
        self.typestore = typestore
        self.flush_period = flush_period
        self._clock = clock
        self._writer = Writer(self.path, version=9, storage_plugin=StoragePlugin.MCAP)
        self._writer.open()
        self.ros_distro = ros_distro()
        _jazzy_storage(self._writer.storage, self.ros_distro)
        self._lock = _lock(next(self.path.glob('*.mcap')))
        self._connections: dict = {}
        self._pending = 0
        self._last_flush = clock()
        self.counts: dict[str, int] = {}

    def add_topic(self, topic: str, msgtype: str, offered_qos, type_hash: str | None = None) -> None:
        """Register ``topic`` of ``msgtype`` (e.g. ``nav_msgs/msg/Odometry``) with its
        publishers' QoS profiles; ``type_hash`` (RIHS01) defaults to the type store's."""
        msgdef, _ = self.typestore.generate_msgdef(msgtype, ros_version=2)
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, msgdef=msgdef, rihs01=type_hash or self.typestore.hash_rihs01(msgtype),
            offered_qos_profiles=list(offered_qos))
        self.counts[topic] = 0

    def write(self, topic: str, stamp_ns: int, data: bytes) -> None:
        """Append one serialized message with log time ``stamp_ns`` [ns]."""
        self._writer.write(self._connections[topic], int(stamp_ns), data)
        self.counts[topic] += 1
        self._pending += 1
        if self._clock() - self._last_flush >= self.flush_period:
            self.flush()

    def flush(self) -> None:
        """Close the open chunk and hand every written byte to the operating system."""
        storage: Any = self._writer.storage   # rosbags' MCAP writer: its chunk is internal
        if self._pending and storage.chunk.bio.tell():
            storage.close_chunk()
        storage.bio.flush()
        self._pending = 0
        self._last_flush = self._clock()

    def set_custom_data(self, key: str, value: str) -> None:
        """A ``custom_data`` entry of metadata.yaml (written on close)."""
        self._writer.set_custom_data(key, value)

    def close(self) -> None:
        """Write the summary and metadata.yaml; the bag is complete afterwards."""
        self._writer.close()
        meta_path = self.path / 'metadata.yaml'
        meta = yaml.safe_load(meta_path.read_text())
        meta['rosbag2_bagfile_information']['ros_distro'] = self.ros_distro
        temporary = meta_path.with_suffix('.yaml.tmp')
        temporary.write_text(yaml.safe_dump(meta, sort_keys=False))
        temporary.replace(meta_path)
        os.close(self._lock)

    def discard(self) -> None:
        """Close and delete the bag directory: for a recording that never started."""
        self.close()
        shutil.rmtree(self.path, ignore_errors=True)

    @property
    def message_count(self) -> int:
        """Messages written so far."""
        return sum(self.counts.values())


def _lock(mcap: Path) -> int:
    """A descriptor of ``mcap`` holding its exclusive lock."""
    fd = os.open(mcap, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    return fd


def being_written(mcap: Path) -> bool:
    """True while a :class:`BagWriter` (of any process) holds ``mcap`` open."""
    fd = os.open(mcap, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    finally:
        os.close(fd)
    return False


def ros_distro() -> str:
    """The ROS distribution the bag is written under: ``ROS_DISTRO``, as rosbag2 takes it
    (empty when unset, which ``ros2 bag info`` shows as unknown)."""
    return os.environ.get('ROS_DISTRO', '')


def _jazzy_storage(storage: Any, distro: str) -> None:
    """Make rosbags' MCAP ``storage`` write what Jazzy's rosbag2_storage_mcap writes: the
    channel metadata {offered_qos_profiles, topic_type_hash}, and ``ros_distro`` in the
    ``rosbag2`` metadata record."""
    def add_connection(connection, offered_qos_profiles: str) -> None:
        metadata = BytesIO()
        for key, value in (('offered_qos_profiles', offered_qos_profiles),
                           ('topic_type_hash', connection.digest)):
            write_string(metadata, key)
            write_string(metadata, value)
        channel = Channel(connection.id, connection.msgtype, connection.topic,
                          connection.ext.serialization_format, metadata.getvalue())
        storage.channels.append(channel)
        storage.channel_stats[connection.id] = 0
        write_channel(storage.chunk.bio, channel, storage.schemas)

    close = storage.close

    def close_with_distro(version: int, metadata: str) -> None:
        fields = yaml.safe_load(metadata)
        fields['ros_distro'] = distro
        close(version, yaml.safe_dump(fields, sort_keys=False).strip())

    storage.add_connection = add_connection
    storage.close = close_with_distro
