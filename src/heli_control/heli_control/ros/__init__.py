"""The ROS 2 nodes of the controller stack (rclpy): hover_hold and pattern."""
