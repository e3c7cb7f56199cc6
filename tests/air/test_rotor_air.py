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
                                    c, True, math.nan)
    out_of_ground = math.sqrt(ct / (2 * params.eta_w))    # momentum theory at that C_T
    # C-B at constant thrust: v_IGE / v_OGE = 1 - (R/4z)^2 (tolerance: the solver's 1e-14)
    assert lam / out_of_ground == pytest.approx(1 - (1 / (4 * z_over_r)) ** 2, abs=1e-12)


@pytest.mark.parametrize('z_over_r', [0.5, 1.0, 2.0])
def test_at_constant_induced_power_the_hover_thrust_ratio_is_k_to_the_minus_two_thirds(
        params, z_over_r):
    # what docs/air.md says the model implements (issue 25): Cheeseman-Bennett's factor k
    # on the induced velocity at the same thrust, so with v ~ sqrt(T) the thrust at the
    # same induced power C_T lambda is k^(-2/3) of the free-air one (1.211 at z = R/2, not
    # their 1/k = 1.333); the collective is solved to 1e-13, so 1e-9
    from scipy.optimize import brentq
    a_sigma = params.a_mr * params.sigma_mr
    c = ground_coefficient(params.R_mr, z_over_r * params.R_mr)

    def rotor(theta0, ground):
        return solve_inflow(theta0, 0.0, 0.0, a_sigma, params.eta_w, params.CT_max_mr,
                            ground, True, math.nan)

    lam_free, ct_free, _, _, _ = rotor(0.08, 0.0)
    theta = brentq(lambda t: rotor(t, c)[0] * rotor(t, c)[1] - lam_free * ct_free, 0.02, 0.12,
                   xtol=1e-15)
    _, ct, _, limited, _ = rotor(theta, c)
    k = 1.0 - (1.0 / (4.0 * z_over_r)) ** 2
    assert not limited and ct / ct_free == pytest.approx(k ** (-2.0 / 3.0), rel=1e-9)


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


@pytest.mark.parametrize('w', [1.0, 2.0, 5.0])
def test_a_trim_with_no_in_plane_speed_has_the_vertical_descents_heave_damping(params, w):
    # `heli trim --w W` puts the rotor at exactly zero in-plane speed (Johnson's vx = 0
    # branch); a vertical descent at the same airspeed trims a few hundredths of v_h off
    # the axis (its attitude), which moves Z_w by about 0.01 1/s: 0.03 bounds that. Before
    # the slopes' sign fix (issue 25) Z_w was +0.38 1/s at 2 m/s against 0.00
    from heli_linearizer.linearize import linearize
    model = XCellModel(params)
    body = find_trim(model, FlightCondition.body_velocity(0.0, 0.0, w))
    descent = find_trim(model, FlightCondition.steady(w, -math.pi / 2))
    assert body.success and descent.success
    z_w = [linearize(model, t).a[labels.W, labels.W] for t in (body, descent)]
    assert z_w[0] == pytest.approx(z_w[1], abs=0.03)
