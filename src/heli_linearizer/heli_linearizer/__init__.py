"""heli_linearizer."""
