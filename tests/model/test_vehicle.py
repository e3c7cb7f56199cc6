"""The compiled vehicle step in batches: the same flight, bit for bit, however it is cut,
and the sim node's event arithmetic against a search step by step."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics import labels
from heli_dynamics.actuators import Servos, ServoSpec
from heli_dynamics.air import Air
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.runtime import CommandTimeout, Decimator, first_step_after
from heli_dynamics.sensors.suite import SensorConfig, SensorSuite
from heli_dynamics.simulator import FLYING, LANDED, STOPPED, Simulator

DT = 0.005
PERIODS = {'imu': 0.01, 'gps': 0.2, 'baro': 0.02, 'mag': 0.02}


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def _fly(model, cuts, altitude=10.0, descend=False):
    """A flight with servos, Dryden turbulence, a gust, stick steps and noisy sensors,
    advanced in runs of the lengths ``cuts`` cycles through; a row per 4 steps of the
    time, the state, the flown inputs, the air record and the IMU, barometer and
    magnetometer readings."""
    air = Air(model.params, sigma_w=1.5, seed=3)
    sim = Simulator(model, DT, air, Servos(ServoSpec(), DT, model.input_limits))
    assert sim.reset(altitude=altitude).success
    suite = SensorSuite(sim, SensorConfig(periods=PERIODS, noisy=True, seed=5))
    rows, cut, modes = [], 0, []
    while sim.steps < 1600 and sim.status.mode != STOPPED:
        if sim.steps == 100:
            air.add_gust([3.0, -1.0, 2.0], [8.0, 6.0, 4.0], 2.0, sim.attitude)
        if sim.steps == 200:
            sticks = sim.trim_inputs.copy()
            sticks[labels.COLL] += -0.02 if descend else 0.01
            sticks[labels.LAT] += 0.005
            sim.set_inputs(sticks)
        if descend and sim.steps == 900:
            sticks = sim.trim_inputs.copy()
            sticks[labels.COLL] += 0.03
            sim.set_inputs(sticks)
        left = 4 - sim.steps % 4
        step = min(cuts[cut % len(cuts)], left)
        cut += 1
        before = sim.status.mode
        taken = sim.run(step)
        assert 1 <= taken <= step
        if sim.status.mode != before:
            modes.append((sim.steps, sim.status.mode))
        if sim.steps % 4 == 0:
            rates, accel, attitude = suite.read_imu()
            rows.append(np.concatenate([[sim.time], sim.state, sim.inputs, air.record, rates,
                                        accel, attitude, [suite.read_baro()],
                                        suite.read_mag()]))
    return np.array(rows), modes


def test_a_flight_is_the_same_bit_for_bit_however_its_steps_are_cut(model):
    one, _ = _fly(model, [1])
    for cuts in ([4], [2, 1, 1], [3, 1]):
        other, _ = _fly(model, cuts)
        assert np.array_equal(one, other), cuts
    assert len(one) == 400
    assert np.ptp(one[:, 1 + labels.QUAT_X_N]) > 0.1, 'the flight moved'


def test_a_touchdown_and_a_lift_off_end_a_run_and_the_flight_is_the_same(model):
    """From 1 m, a collective cut lands the vehicle and a collective step lifts it off
    again: each change of mode ends a run there, and the flight is the one stepped one
    step at a time."""
    one, modes = _fly(model, [1], altitude=1.0, descend=True)
    batched, batched_modes = _fly(model, [4], altitude=1.0, descend=True)
    assert [mode for _, mode in modes] == [LANDED, FLYING]
    assert batched_modes == modes
    assert np.array_equal(one, batched)


def test_a_state_past_the_limits_stops_the_run_at_that_step(model):
    sim = Simulator(model, DT)
    assert sim.reset(altitude=50.0).success
    sim.state[labels.P] = 55.0       # past 50 rad/s after the first step
    assert sim.run(1000) == 1 and sim.steps == 1
    assert sim.status.mode == STOPPED and 'body rate beyond' in sim.status.message
    assert np.max(np.abs(sim.rates)) > 50.0, 'the step past the limit is kept, as reported'


@settings(max_examples=200, deadline=None)
@given(st.dictionaries(st.sampled_from(['odom', 'imu', 'clock', 'gps', 'baro']),
                       st.floats(0.5, 400.0), min_size=1),
       st.integers(0, 10_000))
def test_the_next_output_is_the_first_step_with_one_due(rates, step):
    decimator = Decimator(200.0, rates)
    ahead = decimator.steps_to_next(step)
    assert ahead >= 1 and decimator.due(step + ahead)
    assert not any(decimator.due(step + k) for k in range(1, ahead))


@settings(max_examples=300, deadline=None)
@given(st.floats(0.0, 100.0), st.floats(0.0, 50.0), st.integers(0, 40_000),
       st.sampled_from([0.005, 0.01, 0.02, 1.0 / 300.0]))
def test_the_time_out_acts_at_the_step_a_search_step_by_step_finds(last, timeout, step, dt):
    clock = CommandTimeout(timeout, 'hold_trim', last)
    if clock.expiry() is None or clock.expires_by(step * dt):
        return                      # disabled, or it acts at this step already
    found = first_step_after(step, dt, clock.expiry(), clock.expires_by)
    assert clock.expires_by(found * dt)
    k = step + 1
    while not clock.expires_by(k * dt):
        k += 1
    assert found == k


def test_the_search_starts_anywhere_near_the_answer():
    def holds(t):
        return t >= 1.2345
    for near in (0.0, 1.0, 1.2345, 2.0, 100.0):
        assert first_step_after(10, 0.01, near, holds) == math.ceil(1.2345 / 0.01)
