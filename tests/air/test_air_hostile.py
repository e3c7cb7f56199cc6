"""Hostile air settings and gust requests: refused with the reason, or accepted and finite."""
import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics.air import Air
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.runtime import AIR_SETTINGS, setting_error
from heli_dynamics.simulator import Simulator

MODEL = XCellModel(load_params('gavrilets'))
anything = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10**20, 10**20),
                     st.text(max_size=20), st.booleans(), st.none())


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(AIR_SETTINGS), anything)
def test_a_setting_is_refused_with_its_name_or_applies(name, value):
    error = setting_error(name, value)
    if error is not None:
        assert name in error
        return
    settings_ = {'wind_speed': 0.0, 'wind_from_deg': 0.0, 'wind_profile': 'constant',
                 'turbulence': 'none', 'turbulence_sigma': 0.0, 'turbulence_seed': 0}
    settings_[name] = value
    Air(MODEL.params).configure(settings_)      # must not raise for an accepted value


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=3, max_size=3),
       st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=3, max_size=3),
       st.floats(allow_nan=True, allow_infinity=True))
def test_a_gust_is_refused_or_keeps_the_flight_finite(amplitude, length, hold):
    sim = Simulator(MODEL, 0.005)
    sim.reset(FlightCondition.hover(), 20.0)
    try:
        sim.air.add_gust(amplitude, length, hold, sim.attitude)
    except ValueError as err:
        assert 'gust' in str(err)
        return
    sim.step(40)
    assert np.all(np.isfinite(sim.air.vector[:6])) or sim.status.mode == 'stopped'
    assert math.isfinite(sim.air.data.airspeed)
