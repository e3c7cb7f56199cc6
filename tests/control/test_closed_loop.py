"""The compiled closed loop (heli_control.closed_loop) against the same flight stepped in
Python: Simulator (servos, air) and HoldController, one call at a time, as the sim and
hover_hold nodes step it; and its accuracy at the campaigns' 100 Hz physics rate."""
import math
from dataclasses import replace

import numpy as np
import pytest

from heli_control.closed_loop import COLUMN, Flight, Setpoint, fly
from heli_control.controller import HoldController
from heli_control.lqr import design
from heli_dynamics.actuators import Servos
from heli_dynamics.air import Air, SteadyWind
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.simulator import Simulator
from heli_dynamics.states import measured_states
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import in_form, linearize

FLIGHT = Flight(duration=12.0, altitude=10.0, setpoints=(Setpoint(2.0, (2.0, -1.0, 0.5), 0.3),),
                wind=SteadyWind(2.0, math.radians(30.0)), sigma_w=1.0, turbulence_seed=11)


@pytest.fixture(scope='module')
def plant():
    model = XCellModel(load_params('gavrilets'))
    lin = linearize(model, find_trim(model, FlightCondition.hover()))
    servo = lin.with_servos()
    gains = {form: design(0.0, l.a, l.b, l.state_names, l.x_trim, l.u_trim, model.input_limits,
                          1.0 / FLIGHT.control_rate)
             for form, l in (('with_servos', servo), ('full', in_form(lin, 'full')))}
    return model, gains


def _python_flight(model, flight, gains, cold=False):
    """The same flight through Simulator.step and HoldController.update (the node path);
    ``cold``: every inflow solve from its cold start (the flight before issue 27)."""
    dt = 1.0 / flight.physics_rate
    air = Air(model.params, flight.wind)
    servos = Servos(flight.servos, dt, model.input_limits) if flight.servos else None
    sim = Simulator(model, dt, air, servos)
    sim.reset(FlightCondition.hover(), flight.altitude)
    if cold:
        sim.inflow = np.zeros(0)
    air.set_turbulence(flight.sigma_w, flight.turbulence_seed)
    law = HoldController([gains], model.input_limits, 1.0 / flight.control_rate)
    start, rows = sim.position.copy(), []
    for tick in range(flight.physics_steps // flight.control_every):
        for s in flight.setpoints:
            if round(s.time * flight.control_rate) == tick:
                law.set_position(start + np.array(s.offset), s.heading)
        sticks = law.update(measured_states(sim.velocity, sim.rates, sim.attitude), sim.position)
        rows.append(np.concatenate([sim.position, sticks]))
        sim.set_inputs(sticks)
        sim.step(flight.control_every)
    return np.array(rows)


@pytest.mark.parametrize('servos', [True, False])
def test_the_compiled_loop_flies_as_the_simulator_and_the_hold_controller(plant, servos):
    # the same arithmetic in the same order (the law is one compiled function; the RK4 step,
    # the servo step and the air sample are the Simulator's own), so the two agree to
    # rounding: 1e-9 m and 1e-9 rad leave room for the Euler-angle round trip of the
    # Python path (measured_states) over 600 control steps of a stable closed loop
    model, gains = plant
    flight = FLIGHT if servos else replace(FLIGHT, servos=None)
    result = fly(model, flight, gains['with_servos' if servos else 'full'])
    reference = _python_flight(model, flight, gains['with_servos' if servos else 'full'])
    assert result.outcome == 'completed' and result.end_time == pytest.approx(flight.duration)
    assert len(result.record) == len(reference) == 600
    position = result.record[:, COLUMN['north']:COLUMN['down'] + 1]
    sticks = result.record[:, COLUMN['delta_coll']:COLUMN['delta_long'] + 1]
    assert np.abs(position - reference[:, :3]).max() < 1e-9
    assert np.abs(sticks - reference[:, 3:]).max() < 1e-9
    # and it did fly the step: within 0.5 m of the target for the last 4 s, in 1 m/s turbulence
    error = np.linalg.norm(position - result.record[:, COLUMN['target_north']:
                                                    COLUMN['target_down'] + 1], axis=1)
    assert error[-200:].max() < 0.5


def test_the_inflow_warm_start_flies_the_flight_of_the_cold_start(plant):
    # issue 27: the inflow solves start from the rotors' last roots; the cold start stops
    # with about 1e-14 left in lambda (its last Newton step below 1e-8), the warm one at
    # rounding, and the stable closed loop carries that difference over 600 control steps
    # in 1 m/s turbulence to 7.5e-12 m (measured). 1e-10 m and 1e-10 rad: the flight's own
    # sensitivity, not a change of the model (docs/performance.md)
    model, gains = plant
    result = fly(model, FLIGHT, gains['with_servos'])
    cold = _python_flight(model, FLIGHT, gains['with_servos'], cold=True)
    position = result.record[:, COLUMN['north']:COLUMN['down'] + 1]
    sticks = result.record[:, COLUMN['delta_coll']:COLUMN['delta_long'] + 1]
    assert 0.0 < np.abs(position - cold[:, :3]).max() < 1e-10
    assert np.abs(sticks - cold[:, 3:]).max() < 1e-10


def test_100_hz_physics_flies_within_millimetres_of_200_hz(plant):
    # the campaigns' default physics rate: calm air (the turbulence's discretization differs
    # between rates), the same step. The difference is mostly the servo positions held over
    # each physics step (first order in the step); 5 mm is 0.25 % of the 2 m step
    model, gains = plant
    calm = replace(FLIGHT, sigma_w=0.0)
    slow = fly(model, calm, gains['with_servos'])
    fast = fly(model, replace(calm, physics_rate=200.0), gains['with_servos'])
    difference = np.abs(slow.record[:, 1:4] - fast.record[:, 1:4]).max()
    print(f'100 Hz against 200 Hz: largest position difference {difference * 1e3:.2f} mm')
    assert difference < 5e-3


def test_a_flight_that_strikes_the_ground_or_diverges_says_when(plant):
    model, gains = plant
    # from 1 m up, a setpoint 3 m down: the hold flies it into the ground
    low = replace(FLIGHT, altitude=1.0, sigma_w=0.0, setpoints=(Setpoint(1.0, (0.0, 0.0, 3.0)),))
    strike = fly(model, low, gains['with_servos'])
    assert strike.outcome == 'ground_strike' and 1.0 < strike.end_time < FLIGHT.duration
    assert strike.record[-1, COLUMN['down']] > -1.0
    # the nominal gains on a vehicle of a thousandth of the inertias: the sampled loop
    # cannot hold its roll and pitch, the body rates pass 50 rad/s within a second
    light = XCellModel(replace(model.params, I_xx=1e-3, I_yy=1e-3, I_zz=1e-3))
    runaway = fly(light, replace(FLIGHT, altitude=500.0), gains['with_servos'])
    assert runaway.outcome == 'diverged' and 0.0 < runaway.end_time < 1.0
    # a vehicle whose rotor cannot lift it has no hover trim at all
    heavy = fly(XCellModel(replace(model.params, m=80.0)), FLIGHT, gains['with_servos'])
    assert heavy.outcome == 'no_trim' and len(heavy.record) == 0


def test_the_control_rate_must_divide_the_physics_rate(plant):
    model, gains = plant
    with pytest.raises(ValueError, match='must divide'):
        fly(model, replace(FLIGHT, control_rate=30.0), gains['with_servos'])
