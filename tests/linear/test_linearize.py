"""Numerical A, B against analytic values and the paper's own matrices (issue 4, first part)."""
import math

import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import damp, linearize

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
    a, b = lin.a, lin.b
    m_a1s = a[S('q'), S('a1s')]
    assert reduced.b[reduced.state_names.index('q'), I('delta_long')] == pytest.approx(
        m_a1s * 4.2, rel=1e-6)


# The paper's own hover matrices, eqs. (62)-(63), and its eigenvalues, Tables 10-11.
PAPER_A_LONG = np.array([[-0.0352, 0, 0.9953, -9.8066, -9.9532], [0, -0.096, 0, 0.0161, 0.0161],
                         [0.0693, 0, -21.5235, 0, 102.4125], [0, 0, 0.997, 0, 0],
                         [0.0032, 0, -1, 0, -10]])
PAPER_A_LAT = np.array([[-0.0698, -0.9953, 0, 9.7771, -9.9529], [0.1212, -40.6551, 0, 0, 193.4487],
                        [0.0708, 0, 0.0001, 0, 0], [0, 1, -0.0016, 0, 0], [0.0032, -1, 0, 0, -10]])
TABLE_10 = [-9.6e-2, complex(-1.55e-2, 1.77e-1), complex(-15.8, 8.32)]
TABLE_11 = [4.54e-2, 1.08e-1, -2.27e-1, -18.9, -31.8]


@pytest.mark.parametrize('matrix, table', [(PAPER_A_LONG, TABLE_10), (PAPER_A_LAT, TABLE_11)])
def test_paper_matrices_give_the_paper_eigenvalues(matrix, table):
    eig = [m['eigenvalue'] for m in damp(matrix)]
    for expected in table:
        nearest = min(eig, key=lambda e: abs(e - expected))
        # the tables print three significant figures
        assert abs(nearest - expected) <= 0.01 * abs(expected) + 1e-3, (expected, eig)


def test_damp_signs_unstable_modes_negative():
    modes = damp(np.diag([0.5, -2.0]))
    assert [m['damping_ratio'] for m in modes] == [-1.0, 1.0]
