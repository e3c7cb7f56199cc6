"""X-Cell 60 model, parameters, trim, simulator and its run-time logic (ROS-free);
the sim node in :mod:`.ros`."""
