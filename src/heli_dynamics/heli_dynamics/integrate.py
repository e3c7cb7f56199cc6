"""Fixed-step integration: classical fourth-order Runge-Kutta for the model, and the
exact zero-order-hold discretization of a linear model.

Inputs are held constant over a step (zero-order hold), as a stick sampled at the
physics rate is. Times in s.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg

from .jit import hot


def discretize(a, b, dt: float):
    """Exact zero-order-hold discretization (Ad, Bd) of dx/dt = A x + B u over ``dt`` [s]."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n, m = b.shape
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = a, b
    phi = scipy.linalg.expm(block * dt)
    return phi[:n, :n], phi[:n, n:]


def rk4_for(rhs):
    """An RK4 step ``step(p, x, inputs, env, dt)`` of dx/dt = rhs(p, x, inputs, env), inputs
    and the environment ``env`` (the model's air) held over ``dt`` [s]; compiled (and
    cached) when ``rhs`` is a compiled function."""
    def step(p, x, inputs, env, dt):
        k1 = rhs(p, x, inputs, env)
        k2 = rhs(p, x + 0.5 * dt * k1, inputs, env)
        k3 = rhs(p, x + 0.5 * dt * k2, inputs, env)
        k4 = rhs(p, x + dt * k3, inputs, env)
        return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return hot(step) if hasattr(rhs, 'py_func') else step


def fixed_step_run_for(rhs):
    """``run(p, x0, inputs, env, dt, steps)``: the state after ``steps`` RK4 steps of ``rhs``
    with the inputs and environment held, a run without events (the model's raw step
    throughput); compiled when ``rhs`` is."""
    step = rk4_for(rhs)

    def run(p, x0, inputs, env, dt, steps):
        x = x0.copy()
        for _ in range(steps):
            x = step(p, x, inputs, env, dt)
        return x
    return hot(run) if hasattr(rhs, 'py_func') else run


def _python_step(rhs):
    """The RK4 step of :func:`rk4_for` for a Python callable ``rhs(x, inputs)``."""
    return rk4_for(lambda _, y, u, __: rhs(y, u))


def rk4_step(rhs, x, inputs, dt: float) -> np.ndarray:
    """One RK4 step of dx/dt = rhs(x, inputs), for any Python callable ``rhs``."""
    return _python_step(rhs)(None, x, inputs, None, dt)


def simulate(rhs, x0, inputs, dt: float) -> np.ndarray:
    """States at t = 0, dt, ..., N dt for the N rows of ``inputs`` (one per step).

    Stops early, with the remaining rows NaN, when the state stops being finite or the
    model cannot be evaluated (an ArithmeticError such as a failed inflow solve).
    """
    inputs = np.asarray(inputs, dtype=float)
    out = np.full((len(inputs) + 1, len(x0)), np.nan)
    out[0] = x = np.asarray(x0, dtype=float)
    step = _python_step(rhs)
    for k, u in enumerate(inputs):
        try:
            x = step(None, x, u, None, dt)
        except ArithmeticError:
            break
        if not np.all(np.isfinite(x)):
            break
        out[k + 1] = x
    return out

