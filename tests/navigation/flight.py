"""A hover flight with the suite's sensors, for the navigation filter's tests.

The nonlinear model with its servos in light Dryden turbulence, held by the suite's LQR
hover hold on the truth (the filter is judged, not flown on:
:func:`heli_control.navigated.fly_on_estimate` with ``on_estimate`` False), with the sim's
sensors at the sim's rates (200 Hz physics; IMU 100 Hz, GNSS 5 Hz with its 0.1 s latency,
barometer and magnetometer 50 Hz), each sample given to the filter as the estimator node
takes it."""
from __future__ import annotations

import numpy as np

from heli_control.closed_loop import Flight
from heli_control.lqr import design
from heli_control.navigated import COMPARED, estimate_errors, fly_on_estimate
from heli_dynamics.actuators import ServoSpec
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_linearizer.linearize import linear_model_at

PHYSICS_RATE, CONTROL_RATE = 200.0, 50.0


def hover_design(model: XCellModel):
    """The suite's hover hold for ``model``, with its servos."""
    lin = linear_model_at(model, FlightCondition.hover(), 'with_servos', ServoSpec())
    return design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                  model.input_limits, 1.0 / CONTROL_RATE)


def fly(seconds: float, seed: int = 0, sigma_w: float = 0.3, faults=None, altitude=20.0):
    """(truth rows, estimate rows, filter): rows of t, N E D, vN vE vD, roll pitch heading at
    each IMU sample once the filter is aligned. ``faults(k, t, sensors, samples, nav)`` may
    change the samples (a dict of 'time', 'fix' and, when due, 'gyro', 'accel', 'baro',
    'mag') before the filter sees them, switch the GNSS dropout and look at the filter."""
    model = XCellModel(load_params('gavrilets'))
    flight = Flight(duration=seconds, altitude=altitude, physics_rate=PHYSICS_RATE,
                    control_rate=CONTROL_RATE, sigma_w=sigma_w, turbulence_seed=seed)
    hook = None if faults is None else (
        lambda k, samples, feed: faults(k, samples['time'], feed.sensors, samples, feed.nav))
    result = fly_on_estimate(model, flight, hover_design(model), sensor_seed=seed + 1,
                             on_estimate=False, faults=hook)
    assert result.flight.outcome == 'completed', result.flight.outcome
    rows, n = result.compared, len(COMPARED)
    return rows[:, :1 + n], np.column_stack([rows[:, 0], rows[:, 1 + n:]]), result.nav


def errors(truth, estimate, since: float = 0.0) -> dict:
    """:func:`heli_control.navigated.estimate_errors` of the rows :func:`fly` returns."""
    return estimate_errors(np.column_stack([truth, estimate[:, 1:]]), since)
