"""Optional compilation of the model's hot path with numba.

The model's functions are written once, as plain Python. :func:`hot` compiles one with
``numba.njit`` (cached on disk, so a warm start does not compile again) unless
``HELI_JIT`` is ``0``; otherwise it returns the function unchanged.
``HELI_JIT=0`` therefore runs the readable reference, and the tests compare the two
(tests/model/test_jit.py).
"""
from __future__ import annotations

import os

import numba

#: True when the hot path is compiled in this process.
ENABLED = os.environ.get('HELI_JIT', '1') != '0'


def hot(func):
    """``func`` compiled in nopython mode (with its cache) when ENABLED, else ``func``."""
    if not ENABLED:
        return func
    return numba.njit(cache=True, error_model='python')(func)
