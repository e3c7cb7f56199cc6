"""The vehicle's sensors together: one IMU, GNSS receiver, barometer, magnetometer and
downward rangefinder, with independent seeded streams, read from a Simulator's truth."""
from __future__ import annotations

import datetime
import math
from dataclasses import dataclass, field

import numpy as np

from ..labels import ATTITUDE, POSITION_NED, VELOCITY
from ..physics.rigid_body import dcm_from_quaternion
from .barometer import Barometer, BaroSpec
from .gnss import Gnss, GnssFix, GnssSpec, Origin
from .imu import Imu, ImuSpec
from .magnetometer import Magnetometer, MagSpec, earth_field
from .rangefinder import Rangefinder, RangeSpec

#: The sensors, in the order their random streams are spawned from the seed.
SENSORS = ('imu', 'gps', 'baro', 'mag', 'altimeter')
#: Default origin: the MIT campus, Cambridge MA, where the X-Cell model was identified
#: (a choice), and the IGRF-14 reference epoch.
DEFAULT_ORIGIN_DEG = (42.3601, -71.0942)
DEFAULT_DATE = datetime.date(2025, 1, 1)


@dataclass(frozen=True)
class SensorConfig:
    """Everything the suite needs besides the simulator: specs, origin, date, seed,
    sample periods [s] per sensor, and whether noise is on."""

    periods: dict
    noisy: bool = True
    seed: int = 0
    latitude: float = math.radians(DEFAULT_ORIGIN_DEG[0])    # rad
    longitude: float = math.radians(DEFAULT_ORIGIN_DEG[1])   # rad
    geoid_height: float = 0.0     # m, geoid above the ellipsoid at the origin
    date: datetime.date = DEFAULT_DATE
    imu: ImuSpec = field(default_factory=ImuSpec)
    gps: GnssSpec = field(default_factory=GnssSpec)
    baro: BaroSpec = field(default_factory=BaroSpec)
    mag: MagSpec = field(default_factory=MagSpec)
    altimeter: RangeSpec = field(default_factory=RangeSpec)


class SensorSuite:
    """The five sensors of a :class:`~heli_dynamics.simulator.Simulator`."""

    def __init__(self, sim, config: SensorConfig):
        self.sim, self.config = sim, config
        params = sim.model.params
        self.origin = Origin(config.latitude, config.longitude,
                             params.field_elevation + config.geoid_height)
        streams = dict(zip(SENSORS, (np.random.default_rng(s) for s in
                                     np.random.SeedSequence(config.seed).spawn(len(SENSORS)))))
        periods, noisy = config.periods, config.noisy
        self.imu = Imu(config.imu, periods['imu'], streams['imu'], noisy)
        self.gps = Gnss(config.gps, self.origin, periods['gps'], streams['gps'], noisy)
        self.baro = Barometer(config.baro, params.field_elevation, params.temperature_offset,
                              periods['baro'], streams['baro'], noisy)
        self.field_ned = earth_field(self.origin.latitude, self.origin.longitude,
                                     self.origin.height, config.date)
        self.mag = Magnetometer(config.mag, self.field_ned, periods['mag'], streams['mag'], noisy)
        self.altimeter = Rangefinder(config.altimeter, streams['altimeter'], noisy)

    @property
    def noisy(self) -> bool:
        """True while the sensors read with their noise."""
        return self.imu.noisy

    @noisy.setter
    def noisy(self, value: bool) -> None:
        """Switch the noise of every sensor; their streams and biases go on where they
        were, so switching it back on continues the same seeded series."""
        for sensor in (self.imu, self.gps, self.baro, self.mag, self.altimeter):
            sensor.noisy = bool(value)

    def _body_to_ned(self):
        return dcm_from_quaternion(*self.sim.state[ATTITUDE])

    def read_imu(self) -> tuple:
        """(rates [rad/s], specific force [m/s^2] FRD, attitude quaternion FRD -> NED)."""
        sim = self.sim
        return self.imu.measure(sim.rates, sim.specific_force(), sim.attitude)

    def measure_gps(self) -> None:
        """Take a GNSS fix now (delivered after the latency by :meth:`release_gps`)."""
        sim = self.sim
        velocity_ned = np.asarray(self._body_to_ned()) @ sim.state[VELOCITY]
        self.gps.measure(sim.time, sim.state[POSITION_NED], velocity_ned)

    def release_gps(self) -> GnssFix | None:
        """The GNSS fix due now, if any."""
        return self.gps.release(self.sim.time)

    def height(self) -> float:
        """True height of the CG above the ground [m]."""
        return -float(self.sim.state[POSITION_NED][2])

    def read_baro(self) -> float:
        """Static pressure [Pa]."""
        return self.baro.measure(self.height())

    def read_mag(self) -> np.ndarray:
        """Magnetic field, body FRD [T]."""
        return self.mag.measure(self._body_to_ned())

    def read_altimeter(self) -> float:
        """Downward range [m] (+-Inf out of range, REP 117)."""
        return self.altimeter.measure(self.height(), self._body_to_ned()[2][2])


#: Largest hard-iron offset a setting may ask for [T] (ten times the Earth's field).
MAX_HARD_IRON = 1e-3


def config_from_settings(settings: dict, periods: dict) -> SensorConfig:
    """A :class:`SensorConfig` from the sim's settings (degrees and a date string at this
    edge): ``sensor_noise``, ``sensor_seed``, ``origin_latitude_deg``,
    ``origin_longitude_deg``, ``geoid_height`` [m], ``magnetic_date`` (YYYY-MM-DD, within
    IGRF-14's 1900-2030) and ``mag_hard_iron`` (x, y, z in the FLU sensor frame [T]).
    ValueError with the reason for a bad value."""
    try:
        date = datetime.date.fromisoformat(str(settings['magnetic_date']))
    except ValueError as err:
        raise ValueError(f'magnetic_date must be a date YYYY-MM-DD, got '
                         f'{settings["magnetic_date"]!r}') from err
    if not 1900 <= date.year < 2030:
        raise ValueError(f'magnetic_date must be within IGRF-14 (1900 to 2029), got {date}')
    iron = [float(v) for v in settings['mag_hard_iron']]
    if len(iron) != 3 or not all(math.isfinite(v) and abs(v) <= MAX_HARD_IRON for v in iron):
        raise ValueError(f'mag_hard_iron must be three numbers within +-{MAX_HARD_IRON:g} T '
                         f'(x, y, z FLU), got {settings["mag_hard_iron"]!r}')
    bad = [name for name, period in periods.items()
           if not (math.isfinite(period) and period > 0.0)]
    if bad:
        raise ValueError(f'sample periods must be positive: {", ".join(bad)}')
    return SensorConfig(
        periods=dict(periods), noisy=bool(settings['sensor_noise']),
        seed=int(settings['sensor_seed']),
        latitude=math.radians(float(settings['origin_latitude_deg'])),
        longitude=math.radians(float(settings['origin_longitude_deg'])),
        geoid_height=float(settings['geoid_height']), date=date,
        mag=MagSpec(hard_iron=(iron[0], -iron[1], -iron[2])))
