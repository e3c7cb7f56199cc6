"""heli_dynamics."""
