"""Flights of the suite for the identification tests, without ROS: the nonlinear model of
a parameter set with its servos, light Dryden turbulence and the IMU's noise, flown open
about the hover trim with one scripted input (heli_flight_test.inputs, the shapes
``heli maneuver`` flies) added to the sticks of the suite's LQR hover hold designed on
the ``gavrilets`` set (a stabilized flight test: open loop, the X-Cell drifts and spins
within a long sweep), recorded at 100 Hz as a FlightLog whose body rates are the IMU's
gyro readings (the velocities and attitude are the truth, as the sim's odom)."""
from __future__ import annotations

import math

import numpy as np

from heli_control.controller import HoldController
from heli_control.lqr import design
from heli_dynamics.actuators import Servos, ServoSpec
from heli_dynamics.air import Air
from heli_dynamics.condition import FlightCondition
from heli_dynamics.labels import INPUTS
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.sensors.imu import Imu, ImuSpec
from heli_dynamics.simulator import Simulator
from heli_dynamics.states import measured_states
from heli_dynamics.trim import find_trim
from heli_flight_test.flight_log import FlightLog
from heli_flight_test.inputs import Maneuver
from heli_linearizer.linearize import linearize

#: Physics step [s], steps per recorded sample (the sim's 200 Hz, odometry at 100 Hz) and
#: per control step (the hold's 50 Hz).
DT, EVERY, CONTROL_EVERY = 0.005, 2, 4
#: Light turbulence [m/s] (MIL-F-8785C's light intensity at low altitude is about 0.5-1).
LIGHT_TURBULENCE = 0.3


def hold(params) -> HoldController:
    """The suite's hover hold designed on the ``gavrilets`` set (what the pilot knows)."""
    nominal = XCellModel(load_params('gavrilets'))
    lin = linearize(nominal, find_trim(nominal, FlightCondition.hover())).with_servos(ServoSpec())
    gains = design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                   nominal.input_limits, DT * CONTROL_EVERY)
    return HoldController([gains], XCellModel(params).input_limits, DT * CONTROL_EVERY)


def fly(params, maneuver: Maneuver, seed: int = 0, sigma_w: float = LIGHT_TURBULENCE,
        lead: float = 2.0, after: float = 1.0, altitude: float = 20.0,
        closed: bool = True) -> FlightLog:
    """Fly ``maneuver`` (its start counted from ``lead`` s into the record) and return the
    log; ``closed`` False flies it open loop about the trim sticks, as ``heli maneuver``."""
    model = XCellModel(params)
    air = Air(params)
    servos = Servos(ServoSpec(), DT, model.input_limits)
    sim = Simulator(model, DT, air, servos)
    trim = sim.reset(FlightCondition.hover(), altitude)
    assert trim.success, trim.message
    air.set_turbulence(sigma_w, seed)
    imu = Imu(ImuSpec(), DT * EVERY, np.random.default_rng(seed + 1), noisy=True)
    index = INPUTS.index(maneuver.input_name)
    steps = int(round((lead + maneuver.end + after) / DT))
    law = hold(params)
    rows, times, sticks, actuators, positions = [], [], [], [], []
    command = sim.trim_inputs.copy()
    for k in range(steps):
        t = k * DT
        if k % CONTROL_EVERY == 0:
            truth = measured_states(sim.velocity, sim.rates, sim.attitude)
            command = law.update(truth, sim.position) if closed else sim.trim_inputs.copy()
            command[index] += maneuver.deviation(t - lead)
            sim.set_inputs(command)
        if k % EVERY == 0:
            gyro, _, _ = imu.measure(sim.rates, sim.specific_force(), sim.attitude)
            states = np.array(measured_states(sim.velocity, sim.rates, sim.attitude))
            states[3:6] = gyro
            rows.append(states)
            times.append(t)
            sticks.append(command)
            positions.append(sim.position.copy())
            before = sim.inputs.copy()
        sim.step(1)
        if k % EVERY == 0:      # the servo positions over the step (they move within it)
            actuators.append(0.5 * (before + sim.inputs))
    time = np.array(times)
    return FlightLog(time, np.array(rows), np.array(positions), time.copy(), np.array(sticks),
                     params.name, actuator_time=time.copy(), actuators=np.array(actuators))


def sweep(input_name: str, f0: float, f1: float, duration: float, amplitude_deg: float) -> Maneuver:
    """A frequency sweep as ``heli maneuver sweep`` flies it."""
    return Maneuver('sweep', input_name, math.radians(amplitude_deg), 0.0, duration, f0, f1)
