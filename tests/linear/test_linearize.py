"""Numerical A, B against analytic values and the paper's own matrices (issue 4, first part)."""
import math

import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import FORMS, in_form, linearize

S = labels.STATES.index
I = labels.INPUTS.index


def _linear(name='paper', condition=FlightCondition.hover(), **overrides):
    model = XCellModel(load_params(name, **overrides))
    return model, linearize(model, find_trim(model, condition))


@pytest.mark.parametrize('condition', [FlightCondition.hover(),
                                       FlightCondition.body_velocity(16.5557, 0.7456, 0.2585)])
def test_flapping_and_kinematic_rows_are_analytic(condition):
    model, lin = _linear('paper', condition)
    tau = model.params.tau_e
    a, b = lin.a, lin.b
    # eqs. (19)-(20): -1/tau_e on the diagonal, -1 from q and p, A/tau_e and B/tau_e from the sticks
    assert a[S('a1s'), S('a1s')] == pytest.approx(-1 / tau, rel=1e-9)
    assert a[S('b1s'), S('b1s')] == pytest.approx(-1 / tau, rel=1e-9)
    assert a[S('a1s'), S('q')] == pytest.approx(-1.0, rel=1e-9)
    assert a[S('b1s'), S('p')] == pytest.approx(-1.0, rel=1e-9)
    assert b[S('a1s'), I('delta_long')] == pytest.approx(model.params.A_dlon / tau, rel=1e-9)
    assert b[S('b1s'), I('delta_lat')] == pytest.approx(model.params.B_dlat / tau, rel=1e-9)
    # eq. (48): kinematic rows at zero rates
    phi, theta = lin.x_trim[S('phi')], lin.x_trim[S('theta')]
    assert a[S('phi'), S('p')] == pytest.approx(1.0, abs=1e-9)
    assert a[S('phi'), S('q')] == pytest.approx(math.sin(phi) * math.tan(theta), abs=1e-9)
    assert a[S('theta'), S('q')] == pytest.approx(math.cos(phi), abs=1e-9)
    assert a[S('theta'), S('r')] == pytest.approx(-math.sin(phi), abs=1e-9)
    assert a[S('psi'), S('r')] == pytest.approx(math.cos(phi) / math.cos(theta), abs=1e-9)


def test_hover_heave_derivatives_match_momentum_theory():
    # without the fuselage (S_z = 0) Z_w and Z_coll are the rotor's alone; [G15]'s hover
    # formulas with eta_w: Z_w = -(rho Omega R A/m) 2 a s eta l/(16 eta l + a s),
    # Z_coll = -(rho (Omega R)^2 A/m) (8/3) a s eta l/(16 eta l + a s)
    model, lin = _linear('paper', S_z=0.0)
    p = model.params
    trim = find_trim(model, FlightCondition.hover())
    omega_r = p.Omega_nom * p.R_mr
    lam = trim.quantities['w_i_MR'] / omega_r
    a_s = p.a_mr * p.sigma_mr
    el = p.eta_w * lam
    area = math.pi * p.R_mr ** 2
    z_w = -(p.rho * omega_r * area / p.m) * 2 * a_s * el / (16 * el + a_s)
    z_coll = -(p.rho * omega_r ** 2 * area / p.m) * (8 / 3) * a_s * el / (16 * el + a_s)
    # the trim is level only to phi = 4.5 deg, so the body z axis sees cos(phi) of the effect
    # of the rotor tilt: compare within 1e-3, well above the Jacobian error (1e-7)
    assert lin.a[S('w'), S('w')] == pytest.approx(z_w, rel=1e-3)
    assert lin.b[S('w'), I('delta_coll')] == pytest.approx(z_coll, rel=1e-3)


def test_richardson_error_estimate_is_small():
    _, lin = _linear('gavrilets', FlightCondition.steady(10.0))
    scale = np.maximum(np.abs(lin.a), 1.0)
    assert np.max(lin.error_a / scale) < 1e-6
    assert np.max(lin.error_b / np.maximum(np.abs(lin.b), 1.0)) < 1e-6


def test_quasi_static_reduction_removes_flapping():
    _, lin = _linear('paper')
    reduced = lin.quasi_static()
    assert 'a1s' not in reduced.state_names and reduced.a.shape == (9, 9)
    # a1s = tau_e (A/tau_e delta_long - q) at steady state: pitch acceleration per stick is
    # M_a1s A_dlon (same static gain through the flapping)
    a = lin.a
    m_a1s = a[S('q'), S('a1s')]
    assert reduced.b[reduced.state_names.index('q'), I('delta_long')] == pytest.approx(
        m_a1s * 4.2, rel=1e-6)


def test_governor_adds_rotor_speed_states():
    model, lin = _linear('gavrilets', governor=True)
    assert lin.state_names[-2:] == ('Omega', 'omega_i') and lin.a.shape == (13, 13)
    assert lin.b.shape == (13, 4)
    # the integrator integrates the speed error Omega_nom - Omega: d(omega_i_dot)/d(Omega) = -1
    n = lin.state_names.index
    assert lin.a[n('omega_i'), n('Omega')] == pytest.approx(-1.0, abs=1e-9)
    # more collective loads the rotor and slows it down
    assert lin.b[n('Omega'), I('delta_coll')] < 0


@pytest.mark.parametrize('form, n_states', [('full', 11), ('longitudinal', 5), ('lateral', 5),
                                            ('quasi_static', 9), ('longitudinal_quasi_static', 4),
                                            ('lateral_quasi_static', 4)])
def test_forms_have_the_paper_states(form, n_states):
    _, lin = _linear('gavrilets')
    sub = in_form(lin, form)
    assert sub.a.shape == (n_states, n_states) and sub.form == form
    assert ('a1s' in sub.state_names) == ('quasi' not in form and form != 'lateral')
    assert form in FORMS


def test_unknown_form_is_refused():
    _, lin = _linear('gavrilets')
    with pytest.raises(ValueError, match='unknown form'):
        in_form(lin, 'bogus')
