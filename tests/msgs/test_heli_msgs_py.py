"""heli_msgs_py conversions: mirrored pairs round-trip and reject bad input."""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from heli_msgs.msg import FlightCondition
from heli_msgs_py.arrays import from_flat, to_flat
from heli_msgs_py.condition import KINDS, condition_fields, fill_condition, number_fields
from heli_msgs_py.messages import fill_sticks, sticks_from_msg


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


def test_the_model_and_the_message_have_the_same_condition_fields():
    from heli_dynamics import condition
    msg = FlightCondition()
    assert number_fields(msg) == condition.FIELDS
    assert [KINDS[k] for k in sorted(KINDS)] == list(condition.KINDS)
    assert [getattr(FlightCondition, name.upper()) for name in condition.KINDS] == sorted(KINDS)


def test_a_condition_survives_model_to_message_to_model():
    from heli_dynamics.condition import FlightCondition as Condition
    original = Condition.steady(7.5, 0.1, -0.2, 0.3)
    msg = fill_condition(FlightCondition(), original.kind, **original.field_values())
    assert Condition.from_fields(condition_fields(msg)) == original


@given(st.lists(st.floats(allow_nan=False, allow_infinity=False, width=64), min_size=4,
                max_size=4))
def test_sticks_round_trip(values):
    from builtin_interfaces.msg import Time

    from heli_msgs.msg import StickCommand
    msg = fill_sticks(StickCommand(), values, Time(sec=3, nanosec=5))
    assert sticks_from_msg(msg).tolist() == values
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (3, 5)


def test_sticks_reject_non_finite_and_wrong_lengths():
    from heli_msgs.msg import StickCommand
    with pytest.raises(ValueError, match='pedal'):
        sticks_from_msg(fill_sticks(StickCommand(), [0.0, float('nan'), 0.0, 0.0]))
    with pytest.raises(ValueError, match='expected 4 stick values, got 3'):
        fill_sticks(StickCommand(), [0.0, 0.0, 0.0])
