"""The disturbance matrix E: against A where the physics says they mirror, in every form,
and in the LinearModel message (the JSON: tests/cli/test_heli_air.py)."""
import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import DISTURBANCES, FORMS, in_form, linearize


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


@pytest.mark.parametrize('condition', [FlightCondition.hover(), FlightCondition.steady(12.0),
                                       FlightCondition.hover().with_air((4.0, -2.0, 0.0))])
def test_a_gust_is_the_negative_of_a_body_velocity(model, condition):
    # the loads depend on u - u_g; with zero body rates the rigid-body terms in u (r v - q w)
    # vanish, so dx/dt's response to u_g is minus its response to u (tolerance: the two
    # Richardson estimates, whose error bounds are ~1e-7 of the entries)
    lin = linearize(model, find_trim(model, condition))
    assert lin.e.shape == (11, 6) and lin.disturbance_names == DISTURBANCES
    scale = np.max(np.abs(lin.a[:, :3]))
    assert lin.e[:, :3] == pytest.approx(-lin.a[:, :3], abs=1e-6 * scale)
    # the rotational gusts act on the tail and fins only: no force along x; q_g moves the
    # stabilizer (a force along z) and r_g the tail rotor's inflow
    assert np.all(np.abs(lin.e[labels.U, 3:]) < 1e-6 * scale)
    assert abs(lin.e[labels.Q, 4]) > 0.0 and abs(lin.e[labels.R, 5]) > 0.0


def test_every_form_carries_e(model):
    lin = linearize(model, find_trim(model, FlightCondition.steady(8.0)))
    for form in FORMS:
        reduced = in_form(lin, form)
        assert reduced.e.shape == (len(reduced.state_names), len(DISTURBANCES)), form


def test_linear_model_message_round_trips_e(model):
    from heli_msgs.msg import LinearModel
    from heli_msgs_py.linear import disturbance_matrix_of, fill_linear_model
    lin = linearize(model, find_trim(model, FlightCondition.hover()))
    msg = fill_linear_model(LinearModel(), lin)
    assert msg.n_disturbances == 6 and list(msg.disturbance_names) == list(DISTURBANCES)
    assert np.array_equal(disturbance_matrix_of(msg), lin.e)
