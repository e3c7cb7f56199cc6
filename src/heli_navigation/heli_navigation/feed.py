"""The sim's sensors read at their rates and given to a navigation filter, as the sim node
publishes them and the estimator node takes them, without ROS: for flights that fly on
the estimate (campaigns, environments) and the filter's tests.

Every physics step :meth:`SensorFeed.step` takes the GNSS fix due (measured every GNSS
period, delivered after its latency), and the IMU, barometer and magnetometer samples
due, and feeds them to the filter in the order a node receives them at one stamp (the fix,
then the IMU, the barometer, the magnetometer). ``faults`` may change the samples first.
"""
from __future__ import annotations

import numpy as np

from heli_dynamics.sensors.suite import SensorSuite

from .ekf import NavigationFilter
from .spec import FilterSpec

#: Streams the feed reads; the altimeter is not fused.
STREAMS = ('imu', 'gps', 'baro', 'mag')


def filter_for(sensors: SensorSuite) -> NavigationFilter:
    """A filter set for ``sensors``: their specs, origin, field and the air at the field."""
    config, params = sensors.config, sensors.sim.model.params
    field = sensors.field_ned
    spec = FilterSpec.from_sensors(config.imu, config.gps, config.baro, config.mag,
                                   mag_period=config.periods['mag'],
                                   field_horizontal=float(np.hypot(field[0], field[1])))
    return NavigationFilter(spec, sensors.origin, field, params.field_elevation,
                            params.temperature_offset)


class SensorFeed:
    """Reads ``sensors`` at their periods (whole physics steps of ``dt`` [s]) into ``nav``."""

    def __init__(self, sensors: SensorSuite, nav: NavigationFilter, dt: float):
        periods = sensors.config.periods
        self.every = {name: max(1, int(round(periods[name] / dt))) for name in STREAMS}
        self.sensors, self.nav = sensors, nav

    def step(self, k: int, faults=None) -> dict:
        """Read what is due at physics step ``k`` and feed it; returns the samples (a dict
        of 'time', 'fix' and, when due, 'gyro', 'accel', 'baro', 'mag').
        ``faults(k, samples, self)`` may change them before the filter sees them."""
        sensors, nav, every = self.sensors, self.nav, self.every
        t = sensors.sim.time
        if k % every['gps'] == 0:
            sensors.measure_gps()
        samples = {'time': t, 'fix': sensors.release_gps()}
        if k % every['imu'] == 0:
            samples['gyro'], samples['accel'], _ = sensors.read_imu()
        if k % every['baro'] == 0:
            samples['baro'] = sensors.read_baro()
        if k % every['mag'] == 0:
            samples['mag'] = sensors.read_mag()
        if faults is not None:
            faults(k, samples, self)
        if samples['fix'] is not None:
            nav.gnss(samples['fix'])
        if 'gyro' in samples:
            nav.imu(samples['time'], samples['gyro'], samples['accel'])
        if 'baro' in samples:
            nav.baro(t, samples['baro'])
        if 'mag' in samples:
            nav.mag(t, samples['mag'])
        return samples
