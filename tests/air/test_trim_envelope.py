"""Trim anywhere: vertical flight, sideways and rearward flight, wind, named limits."""
import math

import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import RESIDUAL_TOL, find_trim


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


@pytest.mark.parametrize('condition', [
    FlightCondition.steady(5.0, math.radians(90)), FlightCondition.steady(5.0, math.radians(89)),
    FlightCondition.steady(5.0, math.radians(-90)), FlightCondition.steady(8.0, 0, math.radians(90)),
    FlightCondition.steady(8.0, 0, math.radians(-90)), FlightCondition.steady(8.0, 0, math.pi),
    FlightCondition.steady(12.0, 0, math.radians(-135)), FlightCondition.body_velocity(0, 0, -5),
    FlightCondition.ground_velocity(0.0, -6.0), FlightCondition.hover().with_air((3, 4, 0)),
])
def test_full_envelope_trims(model, condition):
    trim = find_trim(model, condition)
    assert trim.success, trim.message
    assert trim.max_residual < RESIDUAL_TOL


def test_vertical_climb_goes_straight_up(model):
    trim = find_trim(model, FlightCondition.steady(5.0, math.radians(90)))
    # the earth-frame velocity is (0, 0, -5) m/s to the trim's tolerance, whatever the attitude
    velocity = model.derivatives(trim.state, trim.inputs)[labels.X_N:labels.Z_D + 1]
    assert velocity == pytest.approx([0.0, 0.0, -5.0], abs=1e-9)


def test_headwind_trim_equals_the_still_air_trim(model):
    still = find_trim(model, FlightCondition.steady(10.0))
    # fly north at 4 m/s over the ground into a 6 m/s wind from the north
    windy = find_trim(model, FlightCondition.ground_velocity(4.0).with_air((-6.0, 0.0, 0.0)))
    assert still.success and windy.success
    # states relative to the air are equal: the air-relative body velocity, attitude,
    # flapping and inputs (tolerance: two trims solved to 1e-9 residuals)
    dcm_t = np.eye(3)   # heading north, so body = earth rotated by phi, theta only
    assert windy.state[labels.PSI] == pytest.approx(0.0, abs=1e-12)
    wind_body = _wind_in_body(windy.state, (-6.0, 0.0, 0.0)) @ dcm_t
    assert windy.state[labels.VELOCITY] - wind_body == pytest.approx(still.state[labels.VELOCITY], abs=1e-7)
    for index in (labels.PHI, labels.THETA, labels.A1S, labels.B1S):
        assert windy.state[index] == pytest.approx(still.state[index], abs=1e-8)
    assert windy.inputs == pytest.approx(still.inputs, abs=1e-8)


def _wind_in_body(state, wind):
    from heli_dynamics.physics.rigid_body import dcm_from_euler
    return np.array(dcm_from_euler(*state[labels.PHI:labels.PSI + 1])).T @ np.array(wind)


@pytest.mark.parametrize('condition, limit', [
    (FlightCondition.steady(30.0), 'beyond its limit'),
    (FlightCondition.steady(20.0, math.radians(60)), 'beyond its limit'),
    (FlightCondition.steady(60.0), 'outside the envelope'),
])
def test_failed_trims_name_the_limit(model, condition, limit):
    trim = find_trim(model, condition)
    assert not trim.success and limit in trim.message


def test_a_turn_in_wind_is_refused_with_the_reason(model):
    trim = find_trim(model, FlightCondition.steady(10.0, 0.0, 0.0, 0.2).with_air((3, 0, 0)))
    assert not trim.success and 'relative to the air' in trim.message


def test_descent_inside_the_vortex_ring_state_says_so(model):
    trim = find_trim(model, FlightCondition.body_velocity(0.0, 0.0, 3.0))
    assert trim.success and 'vortex ring state' in trim.message


def test_every_vertical_descent_to_15_m_s_trims_on_the_physical_branch(model):
    # before issue 25 the airspeed trims at 9.5, 11.5, 12, 12.5 and 13.5 m/s found a root
    # upside down ("attitude beyond +-80 deg", thrust -66 to -79 N) while the body-velocity
    # trims at the same speeds succeed. The two conditions differ only by the attitude's
    # small tilt of the flow (a few hundredths of v_h), so their thrusts agree to 1 %
    for speed in np.arange(0.5, 15.01, 0.5):
        descent = find_trim(model, FlightCondition.steady(speed, -math.pi / 2))
        body = find_trim(model, FlightCondition.body_velocity(0.0, 0.0, speed))
        assert descent.success and body.success, (speed, descent.message, body.message)
        assert descent.quantities['T_MR'] == pytest.approx(body.quantities['T_MR'], rel=0.01)
