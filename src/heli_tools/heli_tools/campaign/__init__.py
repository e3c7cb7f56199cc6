"""Monte Carlo campaigns over the model's uncertain parameters, run on Dask."""

#: Wall time [s] to reach a given scheduler, its handshake included (``--connect-timeout``).
CONNECT_TIMEOUT = 30.0
