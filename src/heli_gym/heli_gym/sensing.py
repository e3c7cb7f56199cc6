"""``observation="sensors"``: what the vehicle's own sensors read, as the learner's
observation (:mod:`heli_control.sensed`, 21 numbers, shared with the policy node), from
the suite's models (:mod:`heli_dynamics.sensors`: IMU, GNSS, barometer and magnetometer,
with their noise, biases and the GNSS latency), each vehicle's seeded from its episode's
stream. The reward and the crash stay on the truth.

Sample rates: the IMU, barometer and magnetometer once an action (their noise densities
for that period), the GNSS at GPS_RATE, the sim node's default. Each episode's receiver
starts with a fix of the start, as if taken its latency before.
"""
from __future__ import annotations

import numpy as np
import pymap3d

from heli_control.sensed import SENSED_SIZE, height_error, sensed_observation
from heli_dynamics import labels
from heli_dynamics.air import air_step
from heli_dynamics.jit import hot
from heli_dynamics.model import force_and_vortex_ring
from heli_dynamics.physics.rigid_body import dcm_from_quaternion
from heli_dynamics.sensors.suite import SensorConfig, SensorSuite

#: [Hz] of the GNSS fixes (the sim node's gps rate).
GPS_RATE = 5.0


@hot
def specific_forces(params, states, inputs, airs, out) -> None:
    """Fill ``out`` (n x 3) with what an accelerometer at each vehicle's CG reads, body
    FRD [m/s^2]: its aerodynamic force over its mass, at its state, applied inputs and
    the air of its last step."""
    for i in range(len(states)):
        f = force_and_vortex_ring(params[i], states[i], inputs[i], airs[i].vector)
        m = params[i].m
        out[i, 0], out[i, 1], out[i, 2] = f[0] / m, f[1] / m, f[2] / m


class _Truth:
    """What a SensorSuite reads of one vehicle of a fleet (its ``sim``)."""

    def __init__(self, model, state: np.ndarray):
        self.model, self.state = model, state


class FleetSensors:
    """The sensors of ``n`` vehicles flown at ``control_rate`` [Hz]; ``noisy`` False: they
    read the truth (the GNSS latency stays); ``outage`` (start, end) [s of each episode]:
    the receiver has no fix then (the observation keeps the last fix, its age growing)."""

    def __init__(self, n: int, control_rate: float, noisy: bool = True,
                 outage: tuple = (0.0, 0.0)):
        self.n, self.control_rate, self.noisy, self.outage = n, control_rate, noisy, outage
        period = 1.0 / control_rate
        self.periods = {'imu': period, 'gps': 1.0 / GPS_RATE, 'baro': period, 'mag': period}
        self.gps_every = max(1, int(round(control_rate / GPS_RATE)))
        self.suites: list = [None] * n
        self.fixes = np.zeros((n, 7))       # position NED, velocity NED, time of the fix
        self.released: list = [None] * n   # the newest fix itself (GnssFix)
        self._forces = np.zeros((n, 3))
        self._out = np.zeros((n, SENSED_SIZE))

    def begin(self, i: int, rng: np.random.Generator, model, state: np.ndarray,
              air) -> None:
        """Vehicle ``i``'s sensors for a new episode (``model`` its model, ``state`` its
        start, ``air`` its AirBank), seeded from ``rng``; the air sampled at the start (a
        zero step: no noise taken), which the first reading of the accelerometer needs."""
        air_step(air, state, np.zeros(6), 0.0)
        config = SensorConfig(periods=self.periods, noisy=self.noisy,
                              seed=int(rng.integers(2**63)))
        suite = SensorSuite(_Truth(model, state), config)
        self.suites[i] = suite
        latency = suite.gps.spec.latency
        self._measure(i, state, -latency)
        self._release(i, 0.0)

    def _measure(self, i: int, state: np.ndarray, time: float) -> None:
        dcm = np.asarray(dcm_from_quaternion(*state[labels.ATTITUDE]))
        self.suites[i].gps.measure(time, state[labels.POSITION_NED], dcm @ state[labels.VELOCITY])

    def _release(self, i: int, time: float) -> None:
        suite = self.suites[i]
        fix = suite.gps.release(time)
        if fix is None or not fix.fix:
            return
        self.released[i] = fix
        o = suite.origin
        north, east, down = pymap3d.geodetic2ned(fix.latitude, fix.longitude, fix.height,
                                                 o.latitude, o.longitude, o.height, deg=False)
        self.fixes[i] = (north, east, down, *fix.velocity_ned, fix.time)

    def read(self, i: int, x: np.ndarray, time: float, step: int) -> tuple:
        """Vehicle ``i``'s sensors read once at ``x`` after control step ``step`` (``time``
        [s]): a fix measured when one is due and the newest released into :attr:`fixes`,
        then (rates [rad/s], specific force [m/s^2], attitude, FRD) of the IMU, the
        barometer's pressure [Pa] and the magnetometer's field [T, FRD], in that order
        (each reading draws from its sensor's own stream). ``self._forces`` must hold the
        vehicles' specific forces (:func:`specific_forces`)."""
        suite = self.suites[i]
        suite.sim.state = x
        suite.gps.dropout = self.outage[0] <= time < self.outage[1]
        if step % self.gps_every == 0 and step > 0:
            self._measure(i, x, time)
        self._release(i, time)
        rates, force, attitude = suite.imu.measure(x[labels.RATES], self._forces[i],
                                                   x[labels.ATTITUDE])
        pressure = suite.baro.measure(-x[labels.POSITION_NED][2])
        return rates, force, attitude, pressure, suite.read_mag()

    def observe(self, rows, states, params, inputs, airs, steps, targets, velocities,
                headings) -> np.ndarray:
        """The observations (n x 21, float32; those of ``rows`` new, each of their
        sensors sampled once) of the vehicles at ``states`` after step ``steps`` (per
        vehicle) of their episodes, flying to the targets (positions and velocities NED,
        headings [rad])."""
        specific_forces(params, states, inputs, airs, self._forces)
        out = self._out
        for i in rows:
            time = steps[i] / self.control_rate
            rates, force, attitude, pressure, field = self.read(i, states[i], time, steps[i])
            p = self.suites[i].sim.model.params
            height = height_error(pressure, -targets[i, 2], p.field_elevation,
                                  p.temperature_offset, p.g)
            sensed_observation(self.fixes[i], time, rates, force, attitude, height, field,
                               targets[i], velocities[i], headings[i], out[i])
        return out.astype(np.float32)
