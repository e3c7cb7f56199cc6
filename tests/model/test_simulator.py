"""The ROS-free simulator: step accuracy, ground contact, divergence (issue 5)."""
import numpy as np
import pytest

from heli_dynamics import simulator
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def _fly(model, dt, seconds, coll_step=0.01):
    sim = simulator.Simulator(model, dt)
    sim.reset(FlightCondition.hover(), 20.0)
    sim.set_inputs(sim.trim_inputs + np.array([coll_step, 0.0, 0.002, -0.002]))
    sim.step(int(round(seconds / dt)))
    return sim


def test_default_step_is_accurate_against_a_finer_one(model):
    # the sim node's default physics rate is 200 Hz; after 3 s of a combined stick step
    # its position differs from a 2000 Hz run by well under 1 mm (RK4 error ~ dt^4)
    coarse, fine = _fly(model, 1 / 200, 3.0), _fly(model, 1 / 2000, 3.0)
    assert np.max(np.abs(coarse.state[12:15] - fine.state[12:15])) < 1e-3
    assert np.max(np.abs(coarse.state[:6] - fine.state[:6])) < 1e-3


def test_hover_trim_stays_put(model):
    sim = simulator.Simulator(model, 1 / 200)
    sim.reset(FlightCondition.hover(), 5.0)
    sim.step(400)
    assert np.max(np.abs(sim.state[12:15] - [0.0, 0.0, -5.0])) < 1e-6


def test_collective_step_climbs(model):
    sim = _fly(model, 1 / 200, 2.0, coll_step=0.02)
    assert -sim.state[14] > 21.0   # climbed more than 1 m from 20 m


def test_gentle_descent_touches_down_and_rests(model):
    sim = simulator.Simulator(model, 1 / 200)
    sim.reset(FlightCondition.hover(), 0.5)
    sim.set_inputs(sim.trim_inputs - np.array([0.01, 0, 0, 0]))
    sim.step(2000)
    assert sim.status.mode == simulator.LANDED and 0 < sim.status.touchdown_speed < 3.0
    assert sim.state[14] == 0.0 and np.all(sim.state[:6] == 0.0)
    # at rest the accelerometer carries the weight: -g along earth down, in FRD
    assert sim.specific_force() == pytest.approx([0.0, 0.0, -model.params.g], abs=1e-12)


def test_hard_landing_stops_and_reset_recovers(model):
    sim = simulator.Simulator(model, 1 / 200)
    sim.reset(FlightCondition.hover(), 10.0)
    sim.set_inputs(sim.trim_inputs - np.array([0.18, 0, 0, 0]))   # collective right down
    sim.step(2000)
    assert sim.status.mode == simulator.STOPPED and 'hard landing' in sim.status.message
    t = sim.time
    sim.step(10)
    assert sim.time == t                                           # stopped means stopped
    assert sim.reset(FlightCondition.hover(), 5.0).success and sim.status.mode == simulator.FLYING


def test_nan_state_stops_the_integration(model):
    sim = simulator.Simulator(model, 1 / 200)
    sim.reset(FlightCondition.hover(), 5.0)
    sim.set_inputs([np.nan] * 4)
    sim.step(5)
    assert sim.status.mode == simulator.STOPPED


def test_hover_specific_force_is_g_along_the_thrust(model):
    sim = simulator.Simulator(model, 1 / 200)
    sim.reset(FlightCondition.hover(), 5.0)
    # at hover trim the rotor carries the weight: the specific force is g up the thrust line
    f = sim.specific_force()
    assert np.linalg.norm(f) == pytest.approx(model.params.g, rel=0.01)
