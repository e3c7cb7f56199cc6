"""Vehicle pose and fixed frames -> geometry_msgs/TransformStamped (no rclpy): the
odom -> base_link transform of REP 105 from the model's NED position and FRD attitude,
and the fixed frames of the robot model."""
from __future__ import annotations

from .frames import enu_flu_attitude
from .messages import _set_enu, _set_quaternion


def fill_pose_transform(transform, position_ned, attitude, stamp, parent: str, child: str):
    """``child`` (base_link, FLU at the CG) in ``parent`` (odom, ENU) from the position [m]
    NED and the attitude quaternion (w, x, y, z) FRD -> NED."""
    transform.header.stamp, transform.header.frame_id = stamp, parent
    transform.child_frame_id = child
    _set_enu(transform.transform.translation, position_ned)
    _set_quaternion(transform.transform.rotation, enu_flu_attitude(*attitude))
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
