"""Optional compilation of the model's hot path with numba.

The model's functions are written once, as plain Python. :func:`hot` compiles one with
``numba.njit`` (cached on disk, so a warm start does not compile again) unless
``HELI_JIT`` is ``0``; otherwise it returns the function unchanged.
``HELI_JIT=0`` therefore runs the readable reference, and the tests compare the two
(tests/model/test_jit.py).

:func:`entry` is for the calls made hundreds of times a simulated second: numba's
dispatcher types every argument at every call, ~9 us for the parameter tuple and the
vehicle's bundles, more than the physics step itself.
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


def entry(func, *args):
    """The compiled code of ``hot`` function ``func`` for the types of ``args`` (compiled
    or loaded from the cache now), called without the dispatcher's per-call typing: the
    caller must pass arguments of exactly those types (arrays of the same dtype, number of
    dimensions and layout) at every call. ``func`` itself when not compiled."""
    if not ENABLED:
        return func
    return func.compile(tuple(numba.typeof(arg) for arg in args))
