"""``observation="estimate"``: the truth's observation (:mod:`heli_control.observation`, 13
numbers) of the navigation filter's estimate instead of the truth, as a controller flying
on ``odom/estimate`` sees the vehicle. The sensors are those of ``observation="sensors"``
(:class:`.sensing.FleetSensors`, read once an action), each vehicle's filter
(:mod:`heli_navigation`) fed with them: the IMU, the magnetometer and the barometer, then
the newest GNSS fix when a new one has arrived. The reward and the crash stay on the truth.

The filter aligns at the episode's start (the first reading and the start's fix); the
estimated state is the filter's position and velocity, its attitude, the gyro's rates
less its bias estimate; the flapping is not estimated (the observation does not use it).
"""
from __future__ import annotations

import numpy as np

from heli_control.observation import OBSERVATION_SIZE, observe
from heli_dynamics import labels
from heli_dynamics.sensors.gnss import GnssFix
from heli_navigation.feed import filter_for

from .sensing import FleetSensors, specific_forces


class FleetEstimates(FleetSensors):
    """The sensors of ``n`` vehicles and a navigation filter on each."""

    def __init__(self, n: int, control_rate: float, noisy: bool = True,
                 outage: tuple = (0.0, 0.0)):
        super().__init__(n, control_rate, noisy, outage)
        self.filters: list = [None] * n
        self._fed = np.full(n, -np.inf)        # time of the last fix fed
        self._state = np.zeros(len(labels.QUATERNION_STATES))
        self._observed = np.zeros((n, OBSERVATION_SIZE))

    def begin(self, i: int, rng, model, state, air) -> None:
        """Vehicle ``i``'s sensors and a new filter for its episode."""
        super().begin(i, rng, model, state, air)
        self.filters[i] = filter_for(self.suites[i])
        self._fed[i] = -np.inf

    def _fix(self, i: int) -> GnssFix | None:
        """The newest released fix of vehicle ``i`` when the filter has not had it."""
        fix = self.released[i]
        if fix is None or fix.time <= self._fed[i]:
            return None
        self._fed[i] = fix.time
        return fix

    def observe(self, rows, states, params, inputs, airs, steps, targets, velocities,
                headings) -> np.ndarray:
        """The observations (n x 13, float32; those of ``rows`` new) of the vehicles'
        estimates after step ``steps`` of their episodes (as :meth:`FleetSensors.observe`)."""
        specific_forces(params, states, inputs, airs, self._forces)
        out, x = self._observed, self._state
        for i in rows:
            time = steps[i] / self.control_rate
            rates, force, _, pressure, field = self.read(i, states[i], time, steps[i])
            nav = self.filters[i]
            nav.imu(time, rates, force)
            nav.mag(time, field)
            nav.baro(time, pressure)
            fix = self._fix(i)
            if fix is not None:
                nav.gnss(fix)
            x[labels.VELOCITY], x[labels.RATES] = nav.body_velocity(), nav.rates()
            x[labels.ATTITUDE], x[labels.POSITION_NED] = nav.attitude, nav.position
            observe(x, targets[i], velocities[i], headings[i], out[i])
        return out.astype(np.float32)
