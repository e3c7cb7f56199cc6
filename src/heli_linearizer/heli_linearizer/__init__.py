"""Linear models of the X-Cell 60: linearization, modes, derivatives, sweeps, exports and the
trim/linearize cache (ROS-free); its nodes in :mod:`.ros`."""
