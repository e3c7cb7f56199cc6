"""Frequency-domain system identification of the X-Cell model from flight logs (``heli identify``)."""
