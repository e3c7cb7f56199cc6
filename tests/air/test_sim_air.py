"""The simulator in the air: reproducible turbulence, wind, landing and take-off near the ground."""
import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.air import Air, SteadyWind
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.simulator import FLYING, LANDED, Simulator


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def _flight(model, seed, steps=400):
    sim = Simulator(model, 0.005, Air(model.params, SteadyWind(4.0, 0.5), 1.5, seed))
    assert sim.reset().success
    sim.step(steps)
    return sim.state.copy()


def test_same_seed_bit_identical_flights(model):
    assert np.array_equal(_flight(model, 11), _flight(model, 11))
    assert not np.array_equal(_flight(model, 11), _flight(model, 12))


def test_hover_trim_in_wind_holds_position(model):
    sim = Simulator(model, 0.005, Air(model.params, SteadyWind(6.0, 0.0)))
    assert sim.reset(FlightCondition.hover(), 5.0).success
    sim.step(400)
    # trimmed in its wind: after 2 s the vehicle has drifted < 1 cm (trim residual 1e-9
    # plus the RK4 step's error)
    assert np.linalg.norm(sim.position - [0.0, 0.0, -5.0]) < 0.01
    assert sim.air.data.airspeed == pytest.approx(6.0, abs=0.01)


def test_landing_and_take_off_feel_the_ground(model):
    sim = Simulator(model, 0.005)
    trim = sim.reset(FlightCondition.hover(), 3.0)
    # a little less collective (0.004 rad) only sinks it onto the ground cushion, where it
    # hovers in ground effect; 0.015 rad less lands it, slowed by the cushion
    sim.set_inputs(trim.inputs - np.array([0.004, 0, 0, 0]))
    sim.step(3000)
    assert sim.status.mode == FLYING and 0.05 < -sim.position[2] < 2.5
    sim.set_inputs(trim.inputs - np.array([0.015, 0, 0, 0]))
    for _ in range(4000):
        sim.step()
        if sim.status.mode == LANDED:
            break
    assert sim.status.mode == LANDED and sim.status.touchdown_speed < 1.5
    # more collective than the hover trim out of ground effect lifts it off again
    sim.set_inputs(trim.inputs + np.array([0.01, 0, 0, 0]))
    sim.step(400)
    assert sim.status.mode == FLYING and sim.position[2] < -0.1
    assert sim.air.data.height == pytest.approx(-sim.state[labels.POSITION_NED][2], abs=0.5)
