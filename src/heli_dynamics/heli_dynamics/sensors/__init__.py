"""Sensor models of the X-Cell 60's avionics (ROS-free): IMU, GNSS, barometer,
magnetometer and downward rangefinder, each seeded and reproducible.

Every model takes the simulator's truth in the model's axes (NED earth, FRD body, SI)
and returns a measurement in the same axes; the sim node converts to ROS frames at the
edge. :class:`.suite.SensorSuite` holds one of each with their seeds.
"""
