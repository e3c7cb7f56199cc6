"""Python side of the heli_msgs interfaces: numpy conversions and flight-condition fields.

Pure functions over message objects and numpy arrays; never imports rclpy
(the same split ROS 2 makes between sensor_msgs and sensor_msgs_py).
"""
