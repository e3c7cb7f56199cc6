"""The estimator node (rclpy): a shell over :mod:`heli_navigation.estimator`."""
