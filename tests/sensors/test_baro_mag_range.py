"""Barometer, magnetometer and rangefinder against independent references: the ISA
altitude inverted from the pressure, IGRF-14's field at the origin, the slant range."""
import datetime
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from heli_dynamics.sensors.barometer import Barometer, BaroSpec
from heli_dynamics.sensors.magnetometer import Magnetometer, MagSpec, earth_field
from heli_dynamics.sensors.rangefinder import Rangefinder, RangeSpec

# ISA troposphere (US Standard Atmosphere 1976), written out here independently
T0, P0, LAPSE, G0, R_STAR, M_AIR, R_EARTH = 288.15, 101325.0, 0.0065, 9.80665, 8.31432, \
    0.0289645, 6356766.0


def _isa_altitude(pressure):
    """Geometric altitude [m] of a standard-day static pressure [Pa]."""
    h = T0 / LAPSE * (1.0 - (pressure / P0) ** (R_STAR * LAPSE / (G0 * M_AIR)))
    return R_EARTH * h / (R_EARTH - h)


@pytest.mark.parametrize('field, height', [(0.0, 0.0), (0.0, 5.0), (701.6, 120.0),
                                           (1500.0, 800.0)])
def test_barometric_altitude_inverts_to_the_true_altitude(field, height):
    baro = Barometer(BaroSpec(), field, 0.0, 0.02, np.random.default_rng(0), noisy=False)
    # exact in both directions up to rounding: 1 mm
    assert _isa_altitude(baro.measure(height)) == pytest.approx(field + height, abs=1e-3)


def test_noisy_barometer_errors_have_the_configured_deviation():
    spec = BaroSpec()
    errors = []
    for seed in range(3000):
        baro = Barometer(spec, 0.0, 0.0, 0.02, np.random.default_rng(seed), noisy=True)
        errors.append(baro.measure(10.0) - baro.true_pressure(10.0))
    # 3000 independent barometers: deviation to 1.3 %, mean to 0.02 sigma; 5 % and 0.1 sigma
    assert np.std(errors) == pytest.approx(math.sqrt(spec.variance()), rel=0.05)
    assert abs(np.mean(errors)) < 0.1 * math.sqrt(spec.variance())


LAT, LON, DATE = math.radians(42.3601), math.radians(-71.0942), datetime.date(2025, 1, 1)


@pytest.fixture(scope='module')
def field():
    return earth_field(LAT, LON, 0.0, DATE)


def test_earth_field_is_igrf_at_the_origin(field):
    import ppigrf
    east, north, up = ppigrf.igrf(math.degrees(LON), math.degrees(LAT), 0.0,
                                  datetime.datetime(2025, 1, 1))
    reference = np.array([north, east, -up], dtype=float).ravel() * 1e-9
    np.testing.assert_allclose(field, reference, rtol=1e-12)
    # and it is the Earth's field there: 50-55 uT, dipping 60-75 deg (a gross check of
    # units and axes: nT -> T, ENU -> NED)
    assert 45e-6 < np.linalg.norm(field) < 60e-6
    assert 60.0 < math.degrees(math.atan2(field[2], math.hypot(field[0], field[1]))) < 75.0


@pytest.mark.parametrize('euler_deg', [(0, 0, 0), (10, -5, 90), (-30, 20, 217)])
def test_magnetometer_magnitude_and_inclination_in_any_attitude(field, euler_deg):
    attitude = Rotation.from_euler('ZYX', euler_deg[::-1], degrees=True).as_matrix()
    mag = Magnetometer(MagSpec(), field, 0.02, np.random.default_rng(0), noisy=False)
    body = mag.measure(attitude)
    assert np.linalg.norm(body) == pytest.approx(np.linalg.norm(field), rel=1e-12)
    back = attitude @ body   # to NED with the true attitude: the inclination comes back
    assert math.atan2(back[2], math.hypot(back[0], back[1])) == pytest.approx(
        math.atan2(field[2], math.hypot(field[0], field[1])), abs=1e-12)


def test_magnetometer_noise_and_hard_iron(field):
    spec = MagSpec(hard_iron=(1e-6, -2e-6, 3e-6))
    readings = np.array([Magnetometer(spec, field, 0.02, np.random.default_rng(s), True)
                         .measure(np.eye(3)) for s in range(3000)])
    # 3000 magnetometers: mean to sigma/55 (0.05 uT), deviation to 1.3 %
    np.testing.assert_allclose(readings.mean(axis=0), field + spec.hard_iron, atol=2e-8)
    np.testing.assert_allclose(readings.std(axis=0), math.sqrt(spec.variance(0.02)), rtol=0.05)


def _range(height, tilt_deg, spec=RangeSpec(), noisy=False):
    return Rangefinder(spec, np.random.default_rng(0), noisy).measure(
        height, math.cos(math.radians(tilt_deg)))


def test_rangefinder_on_the_ground_is_too_close():
    assert _range(0.0, 0.0) == -math.inf   # REP 117: below the minimum range


def test_rangefinder_in_hover_reads_the_height_and_the_slant():
    assert _range(5.0, 0.0) == pytest.approx(5.0, abs=1e-12)
    # tilted 30 deg, the nearest return of the 8 mrad beam is 4 mrad less tilted
    half = 0.5 * RangeSpec().field_of_view
    assert _range(5.0, 30.0) == pytest.approx(5.0 / math.cos(math.radians(30.0) - half), rel=1e-12)


def test_rangefinder_out_of_range_and_without_a_return():
    assert _range(45.0, 0.0) == math.inf
    assert _range(5.0, 95.0) == math.inf   # pointing above the horizon: no return


def test_rangefinder_noise():
    spec = RangeSpec()
    readings = [Rangefinder(spec, np.random.default_rng(s), True).measure(5.0, 1.0)
                for s in range(3000)]
    assert np.std(readings) == pytest.approx(spec.noise, rel=0.05)   # 3000 samples: 1.3 %
    assert np.mean(readings) == pytest.approx(5.0, abs=3 * spec.noise / math.sqrt(3000))


def test_rangefinder_limits_are_checked():
    with pytest.raises(ValueError, match='min_range < max_range'):
        Rangefinder(RangeSpec(min_range=5.0, max_range=1.0), np.random.default_rng(0), True)
