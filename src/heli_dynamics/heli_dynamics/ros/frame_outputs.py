"""The sim node's place in the TF tree: ``/tf`` (odom -> base_link at the odometry rate),
``/tf_static`` (the fixed frames of :mod:`heli_dynamics.robot_model`, once, transient
local), ``robot_description`` (the URDF, transient local, as robot_state_publisher
offers it) and ``rotor_disc`` (visualization_msgs/Marker: the main rotor's tip-path plane,
tilted by the flapping a1s, b1s)."""
from __future__ import annotations

from geometry_msgs.msg import TransformStamped
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker

from heli_msgs_py.cdr import MarkerBytes
from heli_msgs_py.transforms import fill_fixed_transform

from .. import labels
from ..robot_model import DISC_THICKNESS, fixed_frames, tip_path_plane, urdf

#: tf2's QoS (tf2_ros qos.hpp): /tf depth 100, reliable, volatile; /tf_static and
#: robot_description depth 1, reliable, transient local.
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
#: History of the sim's streaming publishers (odom, imu/data, /clock, air_data, the
#: sensors), reliable: 100 ms of /clock at a real-time factor of 10. A reliable writer
#: drops what a slow reader (a recorder catching up after a bag flush) has not taken when
#: its history is full; with depth 10 a soak at RTF 10 lost 2-3 % of the bag.
STREAM_DEPTH = 100
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: The rotor disc's colour (r, g, b, a): grey, translucent.
DISC_COLOR = (0.2, 0.2, 0.2, 0.4)


class FrameOutputs:
    """Publishers and reused messages of the TF tree and the robot model for one vehicle."""

    def __init__(self, node, sim, prefix: str, stamp):
        self.sim = sim
        params = sim.model.params
        self.tf_pub = node.create_publisher(TFMessage, '/tf', TF_QOS)
        static = node.create_publisher(TFMessage, '/tf_static', LATCHED_QOS)
        static.publish(TFMessage(transforms=[fill_fixed_transform(TransformStamped(), f, stamp)
                                             for f in fixed_frames(params, prefix)]))
        self._static = static       # kept: a transient-local publisher must stay alive
        description = node.create_publisher(String, 'robot_description', LATCHED_QOS)
        description.publish(String(data=urdf(params, prefix)))
        self._description = description
        self.marker_pub = node.create_publisher(Marker, 'rotor_disc', 10)
        self._marker = MarkerBytes(prefix + 'main_rotor_hub', 'main_rotor', 0, Marker.CYLINDER,
                                   Marker.ADD, (2.0 * params.R_mr, 2.0 * params.R_mr,
                                                DISC_THICKNESS), DISC_COLOR, True)

    def publish_pose(self, transform: bytes) -> None:
        """odom -> base_link on /tf: the serialized TFMessage of the odometry just written
        (:meth:`heli_msgs_py.cdr.OdometryBytes.transform`)."""
        self.tf_pub.publish(transform)

    def publish_marker(self, sec: int, nanosec: int) -> None:
        """The tip-path plane disc now (serialized, :class:`heli_msgs_py.cdr.MarkerBytes`)."""
        a1s, b1s = self.sim.state[labels.FLAPPING]
        self.marker_pub.publish(self._marker.write(sec, nanosec, (0.0, 0.0, 0.0),
                                                   tip_path_plane(float(a1s), float(b1s))))
