"""Closed-loop flights on the navigation filter's estimate, without ROS: the loop of
:mod:`.closed_loop` with the sim's sensors and the filter between the vehicle and the hold
law, as the ROS suite flies with ``estimate:=true`` (sim, estimator, hover_hold).

The vehicle steps in Python one physics step at a time (the sensors read between steps):
a 30-s flight takes about two seconds instead of milliseconds. Every physics step the
sensors due are read and fed to the filter (:class:`heli_navigation.feed.SensorFeed`);
every control step the law flies on the filter's position, body velocity, bias-corrected
rates and attitude (``on_estimate``; False: on the truth, with the filter judged beside
it), the trim sticks until the filter has aligned. The record is the truth's, as
:data:`.closed_loop.RECORD` (the hold error on the truth); the estimate's own errors come
beside it. A flight ends early on ground contact or on a stop of the integration.

Axes NED/FRD, SI, angles in rad.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from heli_dynamics.actuators import Servos
from heli_dynamics.air import Air
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.physics.rigid_body import dcm_from_quaternion, euler_from_quaternion
from heli_dynamics.sensors.suite import SensorConfig, SensorSuite
from heli_dynamics.simulator import FLYING, STOPPED, Simulator
from heli_dynamics.states import measured_states
from heli_navigation.ekf import NavigationFilter
from heli_navigation.feed import SensorFeed, filter_for

from .closed_loop import COMPLETED, DIVERGED, GROUND_STRIKE, NO_TRIM, OUTCOMES, RECORD, Flight, FlightResult
from .controller import HoldController
from .lqr import Design

#: The sim's sensor periods [s] (config/sim.yaml: IMU 100 Hz, GNSS 5 Hz, barometer and
#: magnetometer 50 Hz); the altimeter is not fused.
PERIODS = {'imu': 0.01, 'gps': 0.2, 'baro': 0.02, 'mag': 0.02, 'altimeter': 0.05}
#: Columns of the estimate's comparison, one row per IMU sample once aligned: the time,
#: then the truth's and the estimate's position NED, velocity NED and roll, pitch, heading.
COMPARED = ('north', 'east', 'down', 'v_north', 'v_east', 'v_down', 'phi', 'theta', 'psi')


@dataclass
class NavigatedResult:
    """The truth's flight (:class:`~.closed_loop.FlightResult`), the comparison rows
    (time, then :data:`COMPARED` of the truth, then of the estimate) and the filter."""

    flight: FlightResult
    compared: np.ndarray
    nav: NavigationFilter | None      # None: the flight did not trim

    def errors(self, since: float = 0.0) -> dict:
        """:func:`estimate_errors` of this flight."""
        return estimate_errors(self.compared, since)


def estimate_errors(compared: np.ndarray, since: float = 0.0, until: float = math.inf) -> dict:
    """RMS and largest error of the estimate from ``since`` to ``until`` [s] in comparison
    rows (time, then :data:`COMPARED` of the truth, then of the estimate): position (3-D),
    horizontal and vertical [m], velocity [m/s] (3-D), tilt and heading [rad]; NaN when
    no row is in the window."""
    n = len(COMPARED)
    rows = compared[(compared[:, 0] >= since) & (compared[:, 0] < until)]
    d = rows[:, 1 + n:] - rows[:, 1:1 + n]
    d[:, 8] = np.remainder(d[:, 8] + math.pi, 2 * math.pi) - math.pi
    parts = {'position': np.linalg.norm(d[:, 0:3], axis=1),
             'horizontal': np.hypot(d[:, 0], d[:, 1]), 'vertical': np.abs(d[:, 2]),
             'velocity': np.linalg.norm(d[:, 3:6], axis=1),
             'tilt': np.hypot(d[:, 6], d[:, 7]), 'heading': np.abs(d[:, 8])}
    return {k: (float(np.sqrt(np.mean(v ** 2))), float(v.max())) if len(v) else
            (math.nan, math.nan) for k, v in parts.items()}


def _row(position, velocity_ned, attitude) -> list:
    return [*position, *velocity_ned, *euler_from_quaternion(*attitude)]


def fly_on_estimate(model: XCellModel, flight: Flight, design: Design, sensor_seed: int = 0,
                    on_estimate: bool = True, faults=None,
                    gps_outage: tuple = ()) -> NavigatedResult:
    """Fly ``flight`` with the hold law of ``design`` on the filter's estimate of the sim's
    sensors (seeded by ``sensor_seed``); ``faults(k, samples, feed)`` may change each
    physics step's samples (:meth:`SensorFeed.step`); ``gps_outage`` (start, end) [s]:
    the receiver has no fix then."""
    p = model.params
    dt = 1.0 / flight.physics_rate
    air = Air(p, flight.wind)
    servos = Servos(flight.servos, dt, model.input_limits) if flight.servos else None
    sim = Simulator(model, dt, air, servos)
    trim = sim.reset(FlightCondition.hover(), flight.altitude)
    empty = np.empty((0, 1 + 2 * len(COMPARED)))
    if not trim.success:
        return NavigatedResult(FlightResult(np.empty((0, len(RECORD))), OUTCOMES[NO_TRIM], 0.0,
                                            np.asarray(trim.state, float),
                                            np.asarray(trim.inputs, float)), empty, None)
    air.set_turbulence(flight.sigma_w, flight.turbulence_seed)
    sensors = SensorSuite(sim, SensorConfig(periods=PERIODS, seed=sensor_seed))
    feed = SensorFeed(sensors, filter_for(sensors), dt)
    nav = feed.nav
    law = HoldController([design], np.asarray(model.input_limits, float),
                         1.0 / flight.control_rate, flight.max_speed, flight.max_accel)
    start = sim.position.copy()
    law.set_position(start, euler_from_quaternion(*sim.attitude)[2])   # as the truth's loop
    setpoints = sorted(flight.setpoints, key=lambda s: s.time)
    records, compared = [], []
    sticks = sim.trim_inputs.copy()
    outcome, end = COMPLETED, flight.duration
    for k in range(flight.physics_steps):
        t = k * dt                 # from the start, as the setpoints' times
        if gps_outage:
            sensors.gps.dropout = gps_outage[0] <= t < gps_outage[1]
        samples = feed.step(k, faults)
        if k % flight.control_every == 0:
            while setpoints and setpoints[0].time <= t:
                s = setpoints.pop(0)
                law.set_position(start + np.asarray(s.offset, float), s.heading)
            if nav.aligned:
                states, position = ((measured_states(nav.body_velocity(), nav.rates(),
                                                     nav.attitude), nav.position)
                                    if on_estimate else
                                    (measured_states(sim.velocity, sim.rates, sim.attitude),
                                     sim.position))
                sticks = law.update(states, position)
                sim.set_inputs(sticks)
            target = start if law.target is None else law.target
            phi, theta, psi = euler_from_quaternion(*sim.attitude)
            records.append([t, *sim.position, *target, *sticks, float(law.saturated),
                            phi, theta, psi])
        if 'gyro' in samples and nav.aligned:
            truth_v = np.asarray(dcm_from_quaternion(*sim.attitude)) @ sim.velocity
            compared.append([t, *_row(sim.position, truth_v, sim.attitude),
                             *_row(nav.position, nav.velocity, nav.attitude)])
        sim.step(1)
        if sim.status.mode != FLYING or not np.all(np.isfinite(sim.state)):
            outcome = DIVERGED if sim.status.mode == STOPPED else GROUND_STRIKE
            end = (k + 1) * dt
            break
    result = FlightResult(np.array(records).reshape(-1, len(RECORD)), OUTCOMES[outcome], end,
                          np.asarray(trim.state, float), np.asarray(trim.inputs, float))
    return NavigatedResult(result, np.array(compared).reshape(-1, 1 + 2 * len(COMPARED)), nav)
