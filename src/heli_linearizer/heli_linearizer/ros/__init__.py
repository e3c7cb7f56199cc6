"""The ROS 2 nodes of the linearizer (rclpy): trim/linearize services and the modal report."""
