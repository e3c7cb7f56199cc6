"""``recorder`` node: records topics into a rosbag2 bag (MCAP, metadata v9), like
``ros2 bag record`` on a machine without it.

Each topic is subscribed once a publisher of it shows up in the graph, with the
publishers' type, type hash and QoS (transient-local when they all are, so a latched
``modal_report`` is recorded; best-effort when any is). Messages are stored as
received (serialized CDR), stamped with the node's clock at arrival: sim time, taken
from ``/clock``, unless ``wall_time``. Messages that arrive before the first ``/clock``
are kept and stamped with it. See :mod:`.bag_writer` for memory and crash loss.
"""
from __future__ import annotations

import importlib
from functools import partial

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from ..bag_types import DEFAULT_TOPICS, bag_qos, typestore
from ..bag_writer import FLUSH_PERIOD, BagWriter

#: Messages kept while waiting for the first /clock, at most.
EARLY_LIMIT = 10000
#: Subscription queue depth: large, so bursts (RTF >> 1) are not dropped.
DEPTH = 1000


def message_class(msgtype: str):
    """The Python class of ``pkg/msg/Type``."""
    package, _, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)


def subscription_qos(infos) -> QoSProfile:
    """A QoS that matches every publisher in ``infos`` and keeps what they keep."""
    reliable = all(i.qos_profile.reliability == ReliabilityPolicy.RELIABLE for i in infos)
    latched = all(i.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for i in infos)
    return QoSProfile(depth=DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE if reliable
                      else ReliabilityPolicy.BEST_EFFORT,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                      else DurabilityPolicy.VOLATILE)


class Recorder(Node):
    """Records ``topics`` into the new bag directory ``out`` for ``duration`` s (None: until
    stopped); on the end of the duration it shuts the context down."""

    def __init__(self, out, topics=DEFAULT_TOPICS, duration=None, flush_period=FLUSH_PERIOD,
                 wall_time=False, **node_options):
        super().__init__('recorder', parameter_overrides=[
            Parameter('use_sim_time', value=not wall_time)], **node_options)
        self.out = out
        self.duration = duration
        self.writer = BagWriter(out, typestore(), flush_period)
        self.pending = [self.resolve_topic_name(t) for t in topics]
        self.skipped = {}
        self.first_stamp = None
        self._early = []
        self._closed = False
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.1, self.discover, clock=steady)
        self.create_timer(flush_period, self.writer.flush, clock=steady)
        self.discover()
        self.get_logger().info(f'recording {", ".join(self.pending)} into {out}')

    def discover(self) -> None:
        """Subscribe to every pending topic that now has a publisher."""
        for topic in list(self.pending):
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            self.pending.remove(topic)
            msgtype = infos[0].topic_type
            if msgtype not in typestore().types:
                self.skipped[topic] = f'type {msgtype} unknown to the bag type store'
                self.get_logger().error(f'not recording {topic}: {self.skipped[topic]}')
                continue
            self.writer.add_topic(topic, msgtype, [bag_qos(i.qos_profile) for i in infos],
                                  str(infos[0].topic_type_hash))
            self.create_subscription(message_class(msgtype), topic,
                                     partial(self.on_message, topic), subscription_qos(infos),
                                     raw=True)
            self.get_logger().info(f'recording {topic} ({msgtype})')

    def on_message(self, topic: str, data: bytes) -> None:
        """Write one serialized message at the current (sim) time."""
        if self._closed:
            return
        stamp = self.get_clock().now().nanoseconds
        if stamp == 0:
            if len(self._early) < EARLY_LIMIT:
                self._early.append((topic, data))
            return
        for early_topic, early_data in self._early:
            self.writer.write(early_topic, stamp, early_data)
        self._early.clear()
        self.writer.write(topic, stamp, data)
        if self.first_stamp is None:
            self.first_stamp = stamp
        if self.duration is not None and stamp - self.first_stamp >= self.duration * 1e9:
            self.get_logger().info(f'{self.duration} s recorded')
            self.context.try_shutdown()

    def close(self) -> str:
        """Close the bag (once) and return a one-line summary."""
        if self._closed:
            return ''
        self._closed = True
        self.writer.close()
        counts = ', '.join(f'{t} {n}' for t, n in self.writer.counts.items())
        missing = self.pending + list(self.skipped)
        text = (f'wrote {self.writer.message_count} messages to {self.out} ({counts})'
                + (f'; not recorded: {", ".join(missing)}' if missing else ''))
        return text

    def destroy_node(self):
        """Close the bag (no callback runs any more: the executor has stopped), then the node."""
        summary = self.close()
        if summary:
            print(summary, flush=True)
        return super().destroy_node()

