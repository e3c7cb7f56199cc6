"""The sensor suite on a simulator: the same seed reads bit-identically, another differs;
noise off reads the truth; bad settings are refused with the reason."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.physics.rigid_body import dcm_from_quaternion
from heli_dynamics.sensors.rangefinder import RangeSpec
from heli_dynamics.sensors.suite import SensorSuite, config_from_settings
from heli_dynamics.simulator import Simulator

PERIODS = {'imu': 0.01, 'gps': 0.2, 'baro': 0.02, 'mag': 0.02}
SETTINGS = {'sensor_noise': True, 'sensor_seed': 0, 'origin_latitude_deg': 42.3601,
            'origin_longitude_deg': -71.0942, 'geoid_height': 0.0, 'magnetic_date': '2025-01-01',
            'mag_hard_iron': [0.0, 0.0, 0.0]}


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def _readings(model, **settings):
    sim = Simulator(model, 0.005)
    sim.reset(FlightCondition.hover(), 10.0)
    suite = SensorSuite(sim, config_from_settings({**SETTINGS, **settings}, PERIODS))
    out = []
    for _ in range(50):
        sim.step(2)
        suite.measure_gps()
        fix = suite.release_gps()
        out.append(np.concatenate([*suite.read_imu(), [suite.read_baro()], suite.read_mag(),
                                   [suite.read_altimeter()],
                                   [fix.latitude, fix.height] if fix else [0.0, 0.0]]))
    return np.array(out), sim


def test_same_seed_is_bit_identical_and_another_differs(model):
    a, _ = _readings(model, sensor_seed=7)
    b, _ = _readings(model, sensor_seed=7)
    c, _ = _readings(model, sensor_seed=8)
    assert a.tobytes() == b.tobytes()
    assert np.all(a[:, :6] != c[:, :6])


def test_noise_off_reads_the_truth(model):
    readings, sim = _readings(model, sensor_noise=False)
    last = readings[-1]
    np.testing.assert_array_equal(last[0:3], sim.rates)
    np.testing.assert_array_equal(last[3:6], sim.specific_force())
    # the altimeter: the slant range through the hover's 4.6 deg of roll
    body_down = np.array(dcm_from_quaternion(*sim.attitude))[2, 2]
    half_beam = 0.5 * RangeSpec().field_of_view
    assert last[14] == pytest.approx(-sim.position[2] / math.cos(math.acos(body_down) - half_beam),
                                     rel=1e-12)


@pytest.mark.parametrize('name, value, reason', [
    ('magnetic_date', '2025-13-01', 'YYYY-MM-DD'), ('magnetic_date', '2031-01-01', 'IGRF-14'),
    ('mag_hard_iron', [0.0, 0.0], 'three numbers'), ('mag_hard_iron', [math.nan, 0, 0], 'three'),
    ('mag_hard_iron', [1.0, 0.0, 0.0], 'within')])
def test_bad_settings_are_refused_with_the_reason(name, value, reason):
    with pytest.raises(ValueError, match=reason):
        config_from_settings({**SETTINGS, name: value}, PERIODS)


@settings(max_examples=200, deadline=None)
@given(date=st.one_of(st.text(max_size=12), st.dates().map(str)),
       iron=st.lists(st.floats(allow_nan=True, allow_infinity=True), max_size=5))
def test_any_date_and_hard_iron_give_a_config_or_a_reason(date, iron):
    try:
        config = config_from_settings({**SETTINGS, 'magnetic_date': date, 'mag_hard_iron': iron},
                                      PERIODS)
    except ValueError as err:
        assert str(err).startswith(('magnetic_date', 'mag_hard_iron'))
        return
    assert 1900 <= config.date.year < 2030
    assert len(config.mag.hard_iron) == 3 and all(math.isfinite(v) for v in config.mag.hard_iron)
