"""Vehicle pose and fixed frames -> geometry_msgs/TransformStamped (no rclpy): the
odom -> base_link transform of REP 105 from the odometry (already in ENU/FLU), and the
fixed frames of the robot model."""
from __future__ import annotations


def fill_pose_transform(transform, odometry):
    """The transform of an Odometry filled by :func:`.messages.fill_odometry`: its
    ``child_frame_id`` (base_link) in its ``frame_id`` (odom), at its stamp and pose."""
    transform.header.stamp = odometry.header.stamp
    transform.header.frame_id = odometry.header.frame_id
    transform.child_frame_id = odometry.child_frame_id
    p, t = odometry.pose.pose.position, transform.transform.translation
    t.x, t.y, t.z = p.x, p.y, p.z
    transform.transform.rotation = odometry.pose.pose.orientation
    return transform


def fill_fixed_transform(transform, frame, stamp):
    """A fixed frame of :func:`heli_dynamics.robot_model.fixed_frames` (parent, child,
    translation [m], rotation) as a transform."""
    transform.header.stamp, transform.header.frame_id = stamp, frame.parent
    transform.child_frame_id = frame.child
    t = transform.transform.translation
    t.x, t.y, t.z = (float(v) for v in frame.xyz)
    r = transform.transform.rotation
    r.x, r.y, r.z, r.w = frame.quaternion()
    return transform
