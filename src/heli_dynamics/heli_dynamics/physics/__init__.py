"""The components of the X-Cell 60 model, one module each: rotors, flapping, wake, fuselage,
fins, engine and the rigid body (ROS-free, compiled with numba through :mod:`..jit`)."""
