"""Ground effect (Cheeseman-Bennett) and the vortex ring state (Johnson) in the rotor."""
import math

import numpy as np
import pytest

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.physics import vortex_ring as vr
from heli_dynamics.physics.ground_effect import MIN_HEIGHT_RATIO, ground_coefficient
from heli_dynamics.physics.rotor import solve_inflow
from heli_dynamics.trim import find_trim


@pytest.fixture(scope='module')
def params():
    return load_params('gavrilets')


@pytest.mark.parametrize('z_over_r', [0.5, 0.75, 1.0, 1.5, 2.0, 3.0])
def test_hover_inflow_ratio_is_cheeseman_bennett(params, z_over_r):
    a_sigma = params.a_mr * params.sigma_mr
    c = ground_coefficient(params.R_mr, z_over_r * params.R_mr)
    lam, ct, _, _, _ = solve_inflow(0.1, 0.0, 0.0, a_sigma, params.eta_w, params.CT_max_mr,
                                    c, True)
    out_of_ground = math.sqrt(ct / (2 * params.eta_w))    # momentum theory at that C_T
    # C-B at constant thrust: v_IGE / v_OGE = 1 - (R/4z)^2 (tolerance: the solver's 1e-14)
    assert lam / out_of_ground == pytest.approx(1 - (1 / (4 * z_over_r)) ** 2, abs=1e-12)


def test_below_half_a_radius_the_value_at_half_a_radius_is_held(params):
    held = ground_coefficient(params.R_mr, MIN_HEIGHT_RATIO * params.R_mr)
    assert ground_coefficient(params.R_mr, 0.1) == held == pytest.approx(0.25)
    assert ground_coefficient(params.R_mr, math.inf) == 0.0


def test_hover_in_ground_effect_needs_less_induced_velocity(params):
    model = XCellModel(params)
    free = find_trim(model, FlightCondition.hover())
    low = find_trim(model, FlightCondition.hover().with_air(altitude=0.5))
    assert free.success and low.success and low.max_residual < 1e-9
    # hub 0.5 m + h_mr above the ground: C-B at (nearly) the same thrust; 1 % covers the
    # thrust change (the fuselage download falls with the induced velocity)
    z = 0.5 + params.h_mr * math.cos(low.state[labels.PHI]) * math.cos(low.state[labels.THETA])
    ratio = low.quantities['w_i_MR'] / free.quantities['w_i_MR']
    assert ratio == pytest.approx(1 - (params.R_mr / (4 * z)) ** 2, rel=0.01)
    assert low.inputs[labels.COLL] < free.inputs[labels.COLL]


@pytest.mark.parametrize('vz, total', [(vr.VZ_N, vr.TOTAL_N), (vr.VZ_X, vr.TOTAL_X)])
def test_johnson_breakpoints_in_axial_descent(vz, total):
    v, modified = vr.johnson_inflow(0.0, vz)
    assert modified and vz + v == pytest.approx(total, abs=1e-12)


@pytest.mark.parametrize('vx', [0.0, 0.3, 0.6, 0.9])
def test_johnson_is_continuous_at_its_edges(vx):
    vz_d, _, _, vz_e = vr.boundary(vx)
    for edge in (vz_d, vz_e, vr.VZ_A, vr.VZ_B):
        below, _ = vr.johnson_inflow(vx, edge - 1e-9)
        above, _ = vr.johnson_inflow(vx, edge + 1e-9)
        # value continuity: the cubics match momentum theory (or zero correction) at the
        # edges, so a 2e-9 step moves v by ~slope x 2e-9
        assert below == pytest.approx(above, abs=1e-7)


def test_inside_the_ring_the_total_inflow_falls_with_climb_rate():
    # d(vz + v)/d(vz) < 0 between N and X: thrust rises as the descent slows, so the heave
    # damping reverses (Johnson's instability)
    zs = np.linspace(vr.VZ_X + 0.05, vr.VZ_N - 0.05, 20)
    totals = [z + vr.johnson_inflow(0.0, z)[0] for z in zs]
    assert np.all(np.diff(totals) < 0)


def test_heave_damping_is_unstable_in_the_vortex_ring_state(params):
    from heli_linearizer.linearize import linearize
    model = XCellModel(params)
    inside = find_trim(model, FlightCondition.body_velocity(0.0, 0.0, 5.0))   # ~1.2 v_h descent
    outside = find_trim(model, FlightCondition.hover())
    assert inside.success and 'vortex ring state' in inside.message
    assert 'vortex ring' not in outside.message
    z_w = linearize(model, inside).a[labels.W, labels.W]
    assert z_w > 0.0 > linearize(model, outside).a[labels.W, labels.W]
