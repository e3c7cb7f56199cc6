"""Gusts are bounded (issue 26): at most MAX_GUSTS at once, adding to at most MAX_WIND per
earth axis, cleared on request and by a reset (which restarts the turbulence too)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics.air import MAX_GUSTS, MAX_WIND, RECORD_VECTORS
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.simulator import Simulator

MODEL = XCellModel(load_params('gavrilets'))
LONG = [1.0, 1.0, 1.0]


def hover_sim(sigma_w=0.0):
    sim = Simulator(MODEL, 0.005)
    sim.air.set_turbulence(sigma_w, 7)
    sim.reset(FlightCondition.hover(), 20.0)
    return sim


def test_three_full_gusts_that_stay_cannot_pile_up_beyond_the_limit():
    """The finding: three 50 m/s gusts with hold inf summed to -146.6 m/s."""
    sim = hover_sim()
    sim.air.add_gust([0.0, 0.0, -50.0], LONG, np.inf, sim.attitude)
    with pytest.raises(ValueError, match='down axis'):
        sim.air.add_gust([0.0, 0.0, -1.0], LONG, np.inf, sim.attitude)
    sim.step(400)
    gust = sim.air.data.turbulence
    assert np.all(np.abs(gust) <= MAX_WIND + 1e-9)


def test_the_number_of_gusts_is_capped():
    sim = hover_sim()
    for _ in range(MAX_GUSTS):
        sim.air.add_gust([0.1, 0.0, 0.0], LONG, np.inf, sim.attitude)
    with pytest.raises(ValueError, match=f'{MAX_GUSTS} gusts are active'):
        sim.air.add_gust([0.1, 0.0, 0.0], LONG, np.inf, sim.attitude)
    assert sim.air.clear_gusts() == MAX_GUSTS
    sim.air.add_gust([0.1, 0.0, 0.0], LONG, np.inf, sim.attitude)   # room again


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.lists(st.floats(-MAX_WIND, MAX_WIND), min_size=3, max_size=3),
                          st.floats(0.0, 1e3)), max_size=20))
def test_whatever_gusts_are_accepted_the_air_stays_within_the_limit(gusts):
    sim = hover_sim()
    for amplitude, hold in gusts:
        try:
            sim.air.add_gust(amplitude, LONG, hold, sim.attitude)
        except ValueError as err:
            assert 'gust' in str(err)
        sim.step(2)
        # each gust's shape is within [0, 1]: the sum per axis within the bound (rounding)
        assert np.all(np.abs(sim.air.record[RECORD_VECTORS['turbulence']]) <= MAX_WIND + 1e-9)
    assert sim.air.active_gusts <= MAX_GUSTS


def test_a_reset_clears_the_gusts_and_restarts_the_turbulence_from_its_seed():
    """The finding: a reset kept the gusts and the vehicle diverged again 1.3 s later."""
    sim = hover_sim(sigma_w=1.0)
    sim.step(100)
    first = sim.air.data.turbulence
    sim.air.add_gust([0.0, 0.0, 30.0], LONG, np.inf, sim.attitude)
    sim.step(50)
    sim.reset(FlightCondition.hover(), 20.0)
    assert sim.air.active_gusts == 0
    sim.step(100)
    # the same seed from the same start: the same turbulence, bit for bit
    assert np.array_equal(sim.air.data.turbulence, first)
