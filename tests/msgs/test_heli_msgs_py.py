"""heli_msgs_py conversions: mirrored pairs round-trip and reject bad input."""
import numpy as np
import pytest

from heli_msgs.msg import FlightCondition
from heli_msgs_py.arrays import from_flat, to_flat
from heli_msgs_py.condition import condition_fields, fill_condition


def test_matrix_round_trip_is_row_major():
    a = np.arange(6.0).reshape(2, 3)
    flat = to_flat(a)
    assert flat == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    assert np.array_equal(from_flat(flat, 2, 3), a)
    with pytest.raises(ValueError, match='2 x 2 = 4 values, got 6'):
        from_flat(flat, 2, 2)
    with pytest.raises(ValueError, match='2-D'):
        to_flat([1.0, 2.0])


def test_flight_condition_round_trip():
    msg = fill_condition(FlightCondition(), 'airspeed', airspeed=12.0, flight_path_angle=0.05,
                         turn_rate=-0.2, parameter_set='paper')
    assert msg.kind == FlightCondition.AIRSPEED and msg.parameter_set == 'paper'
    fields = condition_fields(msg)
    assert fields['kind'] == 'airspeed'
    assert (fields['airspeed'], fields['flight_path_angle'], fields['turn_rate']) == (12.0, 0.05, -0.2)


def test_flight_condition_errors_name_the_field():
    msg = FlightCondition(kind=FlightCondition.BODY_VELOCITY, w=float('inf'))
    with pytest.raises(ValueError, match='FlightCondition.w must be finite'):
        condition_fields(msg)
    with pytest.raises(ValueError, match='kind must be one of'):
        condition_fields(FlightCondition(kind=5))
    with pytest.raises(ValueError, match="no field 'speed'"):
        fill_condition(FlightCondition(), 'hover', speed=3.0)
