"""Modal analysis: the paper's matrices give its tables and names; damp conventions (issue 4)."""
import math

import numpy as np
import pytest

from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import linearize
from heli_linearizer.modes import modal_analysis, modes_of, normalization, participation_factors
from heli_tools.reports import paper_linear

OMEGA, RADIUS = 167.0, 0.775
#: The names the paper gives its modes (section 3), in the order of its tables.
PAPER_NAMES = {
    'hover_longitudinal': ('heave', 'phugoid', 'pitch rotor-fuselage'),  # its "short period"
    'forward_longitudinal': ('phugoid', 'heave', 'pitch subsidence'),    # "damped pitching mode"
    'forward_lateral': ('spiral', 'dutch roll', 'roll subsidence'),
}


def _nearest(modes, value):
    return min(modes, key=lambda m: abs(m.eigenvalue - complex(value)))


@pytest.mark.parametrize('key', list(paper_linear.MODELS))
def test_paper_matrices_give_the_paper_eigenvalues(key):
    spec = paper_linear.MODELS[key]
    modes = modal_analysis(spec['a'], spec['states'], OMEGA, RADIUS)
    assert len(modes) == len(spec['eigenvalues'])
    for expected in spec['eigenvalues']:
        # the tables print three significant figures
        got = _nearest(modes, expected).eigenvalue
        assert abs(got - complex(expected)) <= 0.01 * abs(expected) + 1e-3, (expected, got)


@pytest.mark.parametrize('key', list(PAPER_NAMES))
def test_modes_are_named_as_the_paper_names_them(key):
    spec = paper_linear.MODELS[key]
    modes = modal_analysis(spec['a'], spec['states'], OMEGA, RADIUS)
    names = [_nearest(modes, value).name for value in spec['eigenvalues']]
    assert tuple(names) == PAPER_NAMES[key]


def test_damping_time_scales_follow_matlab_damp():
    # an unstable real mode at +0.5 and a stable pair -1 +- 2i
    a = np.array([[0.5, 0, 0], [0, -1.0, 2.0], [0, -2.0, -1.0]])
    modes = modal_analysis(a, ('u', 'w', 'q'), OMEGA, RADIUS)
    real = next(m for m in modes if not m.oscillatory)
    pair = next(m for m in modes if m.oscillatory)
    assert real.damping_ratio == -1.0 and real.time_to_double == pytest.approx(math.log(2) / 0.5)
    assert math.isnan(real.time_to_half) and real.time_constant == pytest.approx(-2.0)
    assert pair.natural_frequency == pytest.approx(math.sqrt(5.0))
    assert pair.damping_ratio == pytest.approx(1.0 / math.sqrt(5.0))
    assert pair.period == pytest.approx(math.pi) and pair.time_to_half == pytest.approx(math.log(2))


def test_normalization_of_eqs_64_65_with_p_over_omega():
    div = normalization(('u', 'v', 'w', 'p', 'q', 'r', 'theta', 'a1s'), OMEGA, RADIUS)
    assert div.tolist() == pytest.approx([OMEGA * RADIUS] * 3 + [OMEGA] * 3 + [1.0, 1.0])


def test_participation_factors_sum_to_one_and_pick_the_state():
    left, right = np.array([0.0, 1.0]), np.array([0.3, 1.0])
    factors = participation_factors(left, right)
    assert factors.sum() == pytest.approx(1.0) and factors[1] == pytest.approx(1.0)


def test_hover_modes_of_the_model_are_named_and_stable():
    model = XCellModel(load_params('gavrilets'))
    lin = linearize(model, find_trim(model, FlightCondition.hover()))
    modes = {m.name: m for m in modes_of(lin, model.params)}
    assert set(modes) == {'heading', 'phugoid', 'lateral phugoid', 'heave', 'yaw',
                          'pitch rotor-fuselage', 'roll rotor-fuselage'}
    # heave is nearly decoupled in hover: its eigenvalue is Z_w within 5 %
    z_w = lin.a[2, 2]
    assert modes['heave'].eigenvalue.real == pytest.approx(z_w, rel=0.05)
    # the rotor-fuselage modes are about 1/tau_e away from the origin (fast, damped)
    assert modes['pitch rotor-fuselage'].natural_frequency > 10
    assert modes['heading'].natural_frequency < 1e-7


def test_dominant_states_are_the_ones_the_modes_are_named_for():
    # the heave mode of the hover trim is Z_w alone (its eigenvalue is Z_w within 5 %,
    # above), the yaw mode the tail's N_r: the states a control engineer reads them by.
    # Until issue 25 dominant_states came from the normalized shape, where the heading
    # psi = r / lambda led every slow mode (heave: psi 1 against w_hat 0.07)
    model = XCellModel(load_params('gavrilets'))
    lin = linearize(model, find_trim(model, FlightCondition.hover()))
    modes = {m.name: m for m in modes_of(lin, model.params)}
    assert modes['heave'].dominant_states[0] == 'w'
    assert modes['yaw'].dominant_states[0] == 'r'
    assert 'psi' not in modes['lateral phugoid'].dominant_states[:1]
    for mode in modes.values():   # largest participation first, each at least 0.3 of it
        shares = [mode.participation[mode.state_names.index(s)] for s in mode.dominant_states]
        assert shares == sorted(shares, reverse=True) and min(shares) >= 0.3 * max(shares)
