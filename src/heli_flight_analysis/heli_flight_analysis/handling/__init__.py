"""Handling qualities (issue 41): ADS-33E-PRF's small-amplitude measures of the airframe's
and of a controller's responses, from the linear models (and, to come, recorded sweeps)."""
