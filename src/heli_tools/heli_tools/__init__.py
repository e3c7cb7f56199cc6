"""Desk tools of the suite: the heli command, reports, plots, benchmarks and offline
validation. Nothing that runs a vehicle imports this package."""
