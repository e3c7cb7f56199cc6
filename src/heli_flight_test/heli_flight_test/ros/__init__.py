"""The ROS 2 nodes of the flight tests (rclpy): the bag recorder and the manoeuvre flyer."""
