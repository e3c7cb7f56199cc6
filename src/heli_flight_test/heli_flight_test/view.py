"""What the live view serves, without ROS: which topics, at what rate, with which schema,
on a Foxglove WebSocket server (foxglove-sdk).

The server speaks Foxglove's WebSocket protocol (``foxglove-sdk`` negotiates it as the
subprotocol ``foxglove.sdk.v1``, the successor of ``foxglove.websocket.v1`` with the same
messages). Each served topic is a channel whose messages are the serialized CDR bytes a
ROS 2 subscription receives, with the ``ros2msg`` schema of its type (the text rosbag2
stores in MCAP), so that Foxglove decodes them as it decodes a bag. The server's time is
the sim's (``/clock``). A slow client costs nothing upstream: the SDK keeps at most
``BACKLOG`` messages per client and drops the oldest. The SDK listens on this machine only,
behind :class:`~.view_gate.Gate`, which bounds what each client can make the view hold.
"""
from __future__ import annotations

import math
import time
from collections import deque
from typing import TYPE_CHECKING, cast

from .bag_types import typestore
from .view_gate import Gate

if TYPE_CHECKING:
    from foxglove import ServerListener

#: Topics of the suite the view serves by default; a relative name matches in any
#: namespace (``/heli2/odom`` for ``odom``), so vehicles added later appear.
SUITE_TOPICS = ('odom', 'odom/estimate', 'imu/data', 'air_data', 'cmd_sticks', 'actuators',
                'gps/fix', 'gps/vel', 'baro', 'mag', 'altimeter', 'rotor_disc', 'modal_report',
                'robot_description', '/tf', '/tf_static', '/diagnostics', '/clock')
#: Which clients connect: the SDK negotiates only this subprotocol (docs/view.md).
SUBPROTOCOL = 'foxglove.sdk.v1'
SUBPROTOCOL_NOTE = (f'it speaks the subprotocol {SUBPROTOCOL} only: a client that offers '
                    'only foxglove.websocket.v1 (Lichtblick up to 1.21, the archived '
                    'Foxglove Studio, @foxglove/ws-protocol by default) is refused with HTTP '
                    '400; the Foxglove app connects')
#: Default port and host (localhost: the view is not on the network unless told).
PORT, HOST = 8765, '127.0.0.1'
#: Most channels served (a graph flooded with topics cannot make the view grow without end).
MAX_CHANNELS = 256
#: Messages kept per client before the oldest is dropped (the SDK's default).
BACKLOG = 1024
#: Shortest interval [s] between two sendings of a latched topic's message for clients
#: that subscribed (each sending reaches every subscriber of it).
LATCH_PERIOD = 1.0
#: Highest rate cap [Hz] (a cap above the fastest topic is no cap).
MAX_RATE = 1000.0
#: The track of an odometry topic: a point every TRACK_STEP s of its stamps, the last
#: TRACK_POINTS of them (200 s), sent at most every TRACK_PERIOD s of wall time.
TRACK_STEP, TRACK_POINTS, TRACK_PERIOD = 0.2, 1000, 0.5
ODOMETRY, PATH = 'nav_msgs/msg/Odometry', 'nav_msgs/msg/Path'


def wanted(topic: str, names=SUITE_TOPICS) -> bool:
    """Whether ``topic`` (a fully qualified name) is one of ``names``: an absolute name
    exactly, a relative one at the end of the topic in any namespace."""
    for name in names:
        if name.startswith('/'):
            if topic == name:
                return True
        elif topic == '/' + name or topic.endswith('/' + name):
            return True
    return False


def parse_rate_caps(items) -> dict:
    """``{topic: Hz}`` from ``TOPIC=HZ`` items; ValueError naming a bad one."""
    caps = {}
    for item in items:
        topic, sep, rate = str(item).partition('=')
        try:
            hz = float(rate)
        except ValueError:
            hz = math.nan
        if not sep or not topic.strip() or not (0.0 < hz <= MAX_RATE):
            raise ValueError(f'a rate cap is TOPIC=HZ with 0 < HZ <= {MAX_RATE:g}, got '
                             f'{str(item)[:60]!r}')
        caps[topic.strip()] = hz
    return caps


class RateCaps:
    """Per-topic rate caps: a message passes when at least 1/cap s (wall time) has gone
    since the last one that passed. A cap named by a relative topic applies in every
    namespace, as :func:`wanted`."""

    def __init__(self, caps: dict):
        self.caps = dict(caps)
        self.last: dict[str, float] = {}

    def period(self, topic: str) -> float:
        """The least time [s] between two messages of ``topic`` (0: no cap)."""
        for name, hz in self.caps.items():
            if wanted(topic, (name,)):
                return 1.0 / hz
        return 0.0

    def allow(self, topic: str, now: float) -> bool:
        """Whether a message of ``topic`` at wall time ``now`` [s] passes."""
        period = self.period(topic)
        if period and now - self.last.get(topic, -math.inf) < period:
            return False
        self.last[topic] = now
        return True


class Track:
    """The flown track of one odometry topic, as a nav_msgs/Path in the odometry's frame
    (Foxglove's 3D panel draws it as a line): fed the odometry's CDR, it answers the
    Path's CDR when a point was added and TRACK_PERIOD has gone since the last."""

    def __init__(self):
        self.poses: deque = deque(maxlen=TRACK_POINTS)
        self.last_stamp = -math.inf
        self.sent = -math.inf
        self.header = None

    def add(self, data: bytes, now: float) -> bytes | None:
        """The Path to send after the odometry message ``data`` at wall time ``now`` [s],
        or None; None for a message that cannot be decoded."""
        store = typestore()
        try:
            odom = store.deserialize_cdr(bytes(data), ODOMETRY)
        except Exception:  # noqa: BLE001 - rosbags raises its own types for bad CDR
            return None
        stamp = odom.header.stamp.sec + odom.header.stamp.nanosec * 1e-9
        if stamp < self.last_stamp:          # the sim was reset back in time: start again
            self.poses.clear()
        if stamp - self.last_stamp < TRACK_STEP and stamp >= self.last_stamp:
            return None
        self.last_stamp = stamp
        self.header = odom.header
        pose_stamped = store.types['geometry_msgs/msg/PoseStamped']
        self.poses.append(pose_stamped(header=odom.header, pose=odom.pose.pose))
        if now - self.sent < TRACK_PERIOD:
            return None
        self.sent = now
        path = store.types[PATH](header=self.header, poses=list(self.poses))
        return bytes(store.serialize_cdr(path, PATH))


def schema_text(msgtype: str) -> str:
    """The ``ros2msg`` schema of ``pkg/msg/Type``: its definition and those it uses."""
    return typestore().generate_msgdef(msgtype, ros_version=2)[0]


def _listener(server: 'ViewServer'):
    """The server's listener (foxglove.ServerListener: every callback the SDK may call is
    there, the ones the view does not use do nothing), which latches: a client that
    subscribes to a latched topic (the URDF, /tf_static: published once) gets its last
    message. The SDK sends a channel's message to every subscriber of it (foxglove-sdk
    0.30 has no send to one client), so the message is sent again at most once every
    LATCH_PERIOD s, however many clients subscribe: 2000 subscriptions in 0.17 s had sent
    another client 1195 copies of the URDF."""
    from foxglove import ServerListener

    class Latching(ServerListener):
        def on_subscribe(self, client, channel) -> None:
            server.resend(channel.topic)

    return Latching()


class ViewServer:
    """A Foxglove WebSocket server of ROS 2 topics: ``advertise`` a topic, ``publish`` its
    serialized messages, ``withdraw`` it, ``time`` the server's clock."""

    def __init__(self, host: str = HOST, port: int = PORT, name: str = 'heli view'):
        import foxglove
        self._foxglove = foxglove
        self.channels: dict = {}
        self.latched: dict = {}     # topic -> (its last message, stamp), for latched topics
        self.resent: dict = {}      # topic -> monotonic time it was last sent again
        self.pending: set = set()   # latched topics subscribed to since, to send again
        self.server = foxglove.start_server(
            name=name, host='127.0.0.1', port=0, capabilities=[foxglove.Capability.Time],
            supported_encodings=['cdr'], message_backlog_size=BACKLOG,
            server_listener=cast('ServerListener', _listener(self)))
        try:
            self.gate = Gate(host, port, self.server.port)
        except BaseException:
            self.server.stop()
            raise

    @property
    def port(self) -> int:
        """The port the clients connect to (the one asked for, or the one given for 0)."""
        return self.gate.port

    def advertise(self, topic: str, msgtype: str, latched: bool = False) -> bool:
        """Serve ``topic`` of type ``msgtype`` (``latched``: its last message goes to every
        client that subscribes later); False when that would pass MAX_CHANNELS or the type
        store does not know the type."""
        if topic in self.channels:
            return True
        if len(self.channels) >= MAX_CHANNELS or msgtype not in typestore().types:
            return False
        schema = self._foxglove.Schema(name=msgtype, encoding='ros2msg',
                                       data=schema_text(msgtype).encode())
        self.channels[topic] = self._foxglove.Channel(topic, schema=schema,
                                                      message_encoding='cdr')
        if latched:
            self.latched[topic] = None
        return True

    def withdraw(self, topic: str) -> None:
        """Stop serving ``topic`` (clients see it unadvertised)."""
        channel = self.channels.pop(topic, None)
        self.latched.pop(topic, None)
        self.pending.discard(topic)
        if channel is not None:
            channel.close()

    def publish(self, topic: str, data: bytes, stamp_ns: int) -> None:
        """Send one serialized message of ``topic`` to the clients subscribed to it."""
        channel = self.channels.get(topic)
        if channel is not None:
            if topic in self.latched:
                self.latched[topic] = (bytes(data), stamp_ns)
            channel.log(bytes(data), log_time=max(int(stamp_ns), 0))

    def resend(self, topic: str) -> None:
        """Send a latched topic's last message again for a client that subscribed: now,
        or, within LATCH_PERIOD of the last time, once at :meth:`flush_latched`."""
        if self.latched.get(topic) is None:
            return
        if time.monotonic() - self.resent.get(topic, -math.inf) < LATCH_PERIOD:
            self.pending.add(topic)
            return
        self.resent[topic] = time.monotonic()
        self.publish(topic, *self.latched[topic])

    def flush_latched(self) -> None:
        """Send the latched topics subscribed to since their last sending (call it about
        every LATCH_PERIOD s)."""
        for topic in list(self.pending):
            self.pending.discard(topic)
            self.resend(topic)      # pending again when still within LATCH_PERIOD

    def time(self, stamp_ns: int) -> None:
        """Set the clients' clock [ns] (sim time)."""
        self.server.broadcast_time(max(int(stamp_ns), 0))

    def stop(self) -> None:
        """Close every channel and the server."""
        for topic in list(self.channels):
            self.withdraw(topic)
        self.gate.stop()
        self.server.stop()
