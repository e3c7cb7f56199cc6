"""A Monte Carlo campaign's spec (its YAML, checked; each run's draws) and the figures of
merit of its flights: what `heli campaign` runs on Dask (heli_tools.campaign) and what
heli_gym's domain randomization draws from."""
