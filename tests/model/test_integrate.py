"""RK4 integration: fourth order, exact on the step-held input, stops on a failing model."""
import math

import numpy as np
import pytest

from heli_dynamics.integrate import rk4_step, simulate


def test_rk4_is_fourth_order():
    def rhs(x, u):
        return -x + u

    errors = []
    for dt in (0.1, 0.05):
        out = simulate(rhs, np.array([1.0]), np.zeros((int(round(1 / dt)), 1)), dt)
        errors.append(abs(out[-1, 0] - math.exp(-1.0)))
    # halving the step divides a 4th-order error by 16 (15-17 with the higher terms)
    assert 14.0 < errors[0] / errors[1] < 18.0


def test_input_is_held_over_the_step():
    x = rk4_step(lambda x, u: np.array([u[0]]), np.array([0.0]), np.array([2.0]), 0.5)
    assert x[0] == pytest.approx(1.0, abs=1e-15)


def test_simulation_stops_when_the_model_fails():
    def rhs(x, u):
        if x[0] > 1.5:
            raise ZeroDivisionError('model failed')
        return np.array([1.0])

    out = simulate(rhs, np.array([0.0]), np.zeros((40, 1)), 0.1)
    finite = np.isfinite(out[:, 0])
    assert finite[:10].all() and np.isnan(out[-1, 0])
