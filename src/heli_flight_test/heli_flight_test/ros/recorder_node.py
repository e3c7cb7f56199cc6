"""``recorder`` node: records topics into a rosbag2 bag (MCAP, metadata v9), like
``ros2 bag record`` on a machine without it.

Each topic is subscribed once a publisher of it shows up in the graph, with the
publishers' type, type hash and QoS (transient-local when they all are, so a latched
``modal_report`` is recorded; best-effort when any is). Messages are stored as
received (serialized CDR), stamped at arrival with sim time, unless ``wall_time``: the
later of the node's clock and the last recorded ``/clock`` message (so the bag's time
does not hang on rclpy's own /clock subscription, which once stayed silent for a whole
recording). Messages that arrive before the first ``/clock`` are kept and stamped with
it. See :mod:`.bag_writer` for memory and crash loss.

What the bag cannot hold is said at once and in the summary: a publisher of another
type on a recorded topic (its messages are counted as dropped), gaps in a steady topic
(:mod:`..gaps`; also in the bag's ``custom_data`` as ``heli.gaps``, JSON), and a write
that fails (a full disk): the recording stops with exit code 1 and the summary names the
bag, says it is incomplete and how ``heli reindex`` makes it whole.
"""
from __future__ import annotations

import importlib
import json
import math
import threading
import time
from functools import partial

import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock as ClockMessage

from ..bag_types import DEFAULT_TOPICS, DEFAULT_WAIT, bag_qos, typestore
from ..bag_writer import FLUSH_PERIOD, BagWriter
from ..clock import RecordedTime
from ..gaps import TopicGaps

#: The type of /clock whose messages give the recorder its sim time.
CLOCK_TYPE = 'rosgraph_msgs/msg/Clock'
#: Messages kept while waiting for the first /clock, at most.
EARLY_LIMIT = 10000
#: Subscription queue depth: large, so bursts (RTF >> 1) are not dropped.
DEPTH = 1000
#: Wall time [s] between two looks for publishers of another type on recorded topics.
TYPE_CHECK_PERIOD = 1.0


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


class DropCounter:
    """Counts the messages of types the bag does not record, on a node of a context of its
    own spun in a thread: one DDS participant cannot subscribe to two types of a topic."""

    def __init__(self):
        self.counts: dict[tuple, int] = {}
        self.context = Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node('recorder_drop_counter', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self._spin, name='drop_counter', daemon=True)
        self.thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.1)
            except ExternalShutdownException:
                return

    def count(self, topic: str, msgtype: str, qos) -> None:
        """Count the messages of ``msgtype`` on ``topic`` from now on."""
        self.counts[topic, msgtype] = 0

        def counted(_data):
            self.counts[topic, msgtype] += 1
        self.node.create_subscription(message_class(msgtype), topic, counted, qos, raw=True)

    def close(self) -> None:
        """Stop counting."""
        rclpy.try_shutdown(context=self.context)
        self.thread.join(timeout=2.0)
        self.executor.shutdown()
        self.node.destroy_node()


class Recorder(Node):
    """Records ``topics`` into the new bag directory ``out`` for ``duration`` s (None: until
    stopped); on the end of the duration it shuts the context down.

    ``duration`` must be positive and finite. When none of the topics has a publisher
    within ``wait`` s of wall time, the recorder stops with exit code 1 and removes the
    empty bag; it leaves nothing behind when it cannot start (a bad topic name, an
    existing directory). Stopped by a signal, it always closes a complete bag.
    """

    def __init__(self, out, topics=DEFAULT_TOPICS, duration=None, flush_period=FLUSH_PERIOD,
                 wall_time=False, wait=DEFAULT_WAIT, **node_options):
        if duration is not None and not (math.isfinite(duration) and duration > 0.0):
            raise ValueError(f'duration must be a positive number of seconds, got {duration}')
        if not (math.isfinite(wait) and wait > 0.0):
            raise ValueError(f'wait must be a positive number of seconds, got {wait}')
        super().__init__('recorder', parameter_overrides=[
            Parameter('use_sim_time', value=not wall_time)], **node_options)
        self.out = out
        self.duration = duration
        self.wait = wait
        self.exit_code = 0
        self.gave_up = False      # no publisher within the wait: the bag is removed
        self.pending = [self.resolve_topic_name(t) for t in topics]   # before any file
        self.writer = BagWriter(out, typestore(), flush_period)
        self.skipped = {}
        self.types: dict[str, str] = {}          # topic -> the type recorded
        self.dropped: dict[tuple, int | None] = {}   # (topic, other type) -> dropped, if counted
        self.counter: DropCounter | None = None
        self.gaps: dict[str, TopicGaps] = {}
        self.failure: str | None = None         # why writing stopped (a full disk)
        self.recorded = RecordedTime()
        self._sim_clock = None if wall_time else self.resolve_topic_name('/clock')
        self._clock_ns = 0        # the last recorded /clock [ns]
        self._early = []
        self._closed = False
        self._started = time.monotonic()
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.1, self.discover, clock=steady)
        self.create_timer(flush_period, self.flush, clock=steady)
        self.create_timer(TYPE_CHECK_PERIOD, self.check_types, clock=steady)
        self.discover()
        self.get_logger().info(f'recording {", ".join(self.pending)} into {out}')

    def discover(self) -> None:
        """Subscribe to every pending topic that now has a publisher; give up when none
        has come within the wait."""
        if (not self.writer.counts and self.pending and not self._closed
                and time.monotonic() - self._started > self.wait):
            self.get_logger().error(f'none of {", ".join(self.pending)} has a publisher after '
                                    f'{self.wait:g} s: nothing recorded, {self.out} removed')
            self.exit_code, self.gave_up = 1, True
            self.context.try_shutdown()
            return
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
            self.types[topic] = msgtype
            self.gaps[topic] = TopicGaps()
            self.create_subscription(message_class(msgtype), topic,
                                     partial(self.on_message, topic), subscription_qos(infos),
                                     raw=True)
            self.get_logger().info(f'recording {topic} ({msgtype})')

    def check_types(self) -> None:
        """Say at once when a recorded topic gains a publisher of another type, and count
        its messages as dropped (a bag topic has one type)."""
        for topic, recorded in self.types.items():
            for info in self.get_publishers_info_by_topic(topic):
                other = info.topic_type
                if other == recorded or (topic, other) in self.dropped:
                    continue
                self.dropped[topic, other] = None
                self.get_logger().error(
                    f'{topic}: a publisher of {other} appeared; only {recorded} is recorded, so '
                    'its messages are dropped (counted in the summary)')
                if other in typestore().types:
                    self.counter = self.counter or DropCounter()
                    self.counter.count(topic, other, subscription_qos([info]))

    def flush(self) -> None:
        """The periodic flush; a failed write stops the recording."""
        if self.failure is None and not self._closed:
            try:
                self.writer.flush()
            except OSError as err:
                self._fail(err)

    def _fail(self, err: OSError) -> None:
        """Writing failed (a full disk): say so with the bag's name and stop."""
        self.failure = err.strerror or str(err)
        self.exit_code = 1
        self.get_logger().error(f'cannot write {self.out}: {self.failure}; the bag is incomplete: '
                                f'free space, then heli reindex {self.out}')
        self.context.try_shutdown()

    def on_message(self, topic: str, data: bytes) -> None:
        """Write one serialized message at the current (sim) time."""
        if self._closed or self.failure is not None:
            return
        if topic == self._sim_clock and self.types[topic] == CLOCK_TYPE:
            self._take_clock(data)
        stamp = max(self.get_clock().now().nanoseconds, self._clock_ns)
        if stamp == 0:
            if len(self._early) < EARLY_LIMIT:
                self._early.append((topic, data))
            return
        try:
            for early_topic, early_data in self._early:
                self.writer.write(early_topic, stamp, early_data)
            self._early.clear()
            self.writer.write(topic, stamp, data)
        except OSError as err:
            self._fail(err)
            return
        gap = self.gaps[topic].add(stamp * 1e-9)
        if gap is not None:
            self.get_logger().warning(f'{topic}: nothing for {gap[1] - gap[0]:.3f} s (from '
                                      f't={gap[0]:.3f} s): a gap in the bag',
                                      throttle_duration_sec=5.0)
        jump = self.recorded.advance(stamp)
        if jump is not None:
            self.get_logger().warning(f'the clock jumped by {jump:.4g} s: not counted in the '
                                      'recorded time', throttle_duration_sec=5.0)
        if self.duration is not None and self.recorded.seconds >= self.duration:
            self.get_logger().info(f'{self.recorded.seconds:.3f} s recorded')
            self.context.try_shutdown()

    def _take_clock(self, data: bytes) -> None:
        """Keep the latest time of a recorded /clock message (malformed ones are only
        recorded)."""
        try:
            sent = deserialize_message(data, ClockMessage).clock
        except Exception:  # noqa: BLE001 - rclpy raises its own types for bad CDR
            return
        self._clock_ns = max(self._clock_ns, sent.sec * 1_000_000_000 + sent.nanosec)

    def close(self) -> str:
        """Close the bag (once) and return a one-line summary."""
        if self._closed:
            return ''
        self._closed = True
        if self.gave_up:
            self.writer.discard()
            return f'nothing recorded; {self.out} removed'
        if self.counter is not None:
            self.counter.close()
            self.dropped.update(self.counter.counts)
        gapped = {t: g for t, g in self.gaps.items() if g.count}
        if gapped:
            self.writer.set_custom_data('heli.gaps', json.dumps(
                {t: g.gaps for t, g in gapped.items()}))
        if self.dropped:
            self.writer.set_custom_data('heli.dropped', json.dumps(
                {f'{t} {m}': n for (t, m), n in self.dropped.items()}))
        if self.failure is None:
            try:
                self.writer.close()
            except OSError as err:
                self.failure, self.exit_code = err.strerror or str(err), 1
        counts = ', '.join(f'{t} {n}' for t, n in self.writer.counts.items())
        missing = self.pending + list(self.skipped)
        parts = [f'wrote {self.writer.message_count} messages over {self.recorded.seconds:.3f} s '
                 f'to {self.out} ({counts})']
        if missing:
            parts.append(f'not recorded: {", ".join(missing)}')
        if self.dropped:
            parts.append('dropped (another type on a recorded topic): ' + ', '.join(
                f'{t} {"?" if n is None else n} of {m}' for (t, m), n in self.dropped.items()))
        if gapped:
            parts.append('gaps: ' + ', '.join(f'{t} {g.count} ({g.seconds:.2f} s)'
                                              for t, g in gapped.items()))
        if self.recorded.jumps:
            parts.append(f'{self.recorded.jumps} clock jumps left out of the time')
        if self._early:
            parts.append(f'{len(self._early)} messages not written: no /clock came to stamp '
                         'them')
        if self.failure is not None:
            parts.append(f'INCOMPLETE: {self.failure}; free space, then heli reindex {self.out}')
        return '; '.join(parts)

    def destroy_node(self):
        """Close the bag (no callback runs any more: the executor has stopped), then the node."""
        summary = self.close()
        if summary:
            print(summary, flush=True)
        return super().destroy_node()

