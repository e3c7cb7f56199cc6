"""heli_msgs_py."""
