"""The ROS 2 node of the simulator (rclpy); everything it runs is in the parent package."""
