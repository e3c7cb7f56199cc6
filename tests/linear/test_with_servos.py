"""The linear model in series with the servos: its structure, eigenvalues, frequency
response against the product of the vehicle's and the servos' transfer functions, its
servo modes, and the service form."""
import math

import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.actuators import ServoSpec, bank
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import in_form, linearize
from heli_linearizer.modes import modes_of


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


@pytest.fixture(scope='module')
def hover(model):
    return linearize(model, find_trim(model, FlightCondition.hover()))


def test_servo_states_follow_the_vehicle_and_sit_at_the_trim(hover):
    aug = in_form(hover, 'with_servos')
    assert aug.form == 'with_servos'
    assert aug.state_names[:11] == hover.state_names
    assert aug.state_names[11] == 'delta_coll_servo' and len(aug.state_names) == 22
    assert aug.b[:11].tolist() == np.zeros((11, 4)).tolist()   # the sticks act through servos
    _, _, c, _, _ = bank(ServoSpec())
    np.testing.assert_allclose(c @ aug.x_trim[11:], hover.u_trim, atol=1e-15)
    assert aug.e.shape == (22, 6) and not aug.e[11:].any()


def test_eigenvalues_are_the_vehicles_and_the_servos(hover):
    aug = in_form(hover, 'with_servos')
    a_s, _, _, _, _ = bank(ServoSpec())
    expected = np.sort_complex(np.concatenate([np.linalg.eigvals(hover.a),
                                               np.linalg.eigvals(a_s)]))
    # block triangular: the union, up to the eigen-solver's rounding on a 22 x 22 matrix
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(aug.a)), expected, atol=1e-8)


@pytest.mark.parametrize('frequency', [0.5, 3.0, 10.0])
def test_frequency_response_is_vehicle_times_servo(hover, frequency):
    aug = in_form(hover, 'with_servos')
    s = 2j * math.pi * frequency

    def response(a, b):
        return np.linalg.solve(s * np.eye(a.shape[0]) - a, b)[:11]

    servo = np.diag([(s / 104 + 1) / (s / 33 + 1) * 36 ** 2 / (s * s + 36 * s + 36 ** 2)
                     if ch != labels.PED else
                     (2 * math.pi * 7) ** 2 / (s * s + 2 * 0.6 * 2 * math.pi * 7 * s
                                               + (2 * math.pi * 7) ** 2) for ch in range(4)])
    # [G15]'s servo transfer functions written out: the series connection to rounding
    np.testing.assert_allclose(response(aug.a, aug.b), response(hover.a, hover.b) @ servo,
                               rtol=1e-9, atol=1e-12)


def test_the_modal_report_names_the_servo_modes(model, hover):
    names = [mode.name for mode in modes_of(in_form(hover, 'with_servos'), model.params)]
    for servo in ('collective servo', 'tail servo', 'lateral cyclic servo',
                  'longitudinal cyclic servo'):
        assert servo in names
    vehicle = [mode.name for mode in modes_of(hover, model.params)]
    assert sorted(n for n in names if 'servo' not in n) == sorted(vehicle)
