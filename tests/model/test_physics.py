"""Physics checks of the X-Cell model against closed-form results (issue 3)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.physics.fuselage import fuselage_forces
from heli_dynamics.physics.main_rotor import main_rotor
from heli_dynamics.physics.rigid_body import body_accelerations, euler_from_quaternion, quaternion_from_euler
from heli_dynamics.physics.rotor import solve_inflow
from heli_dynamics.trim import find_trim


@pytest.fixture(scope='module', params=['paper', 'gavrilets'])
def model(request):
    return XCellModel(load_params(request.param))


def test_hover_inflow_and_power_match_momentum_theory(model):
    p = model.params
    result = find_trim(model, FlightCondition.hover())
    assert result.success, result.message
    thrust = result.quantities['T_MR']
    area = math.pi * p.R_mr ** 2
    # momentum theory with the wake-contraction factor of eq. (14): T = 2 eta_w rho A v_i^2
    v_i = math.sqrt(thrust / (2.0 * p.eta_w * p.rho * area))
    assert result.quantities['w_i_MR'] == pytest.approx(v_i, rel=1e-10)
    # induced part of eq. (16) is the ideal power T v_i; the rest is profile power
    omega = p.Omega_nom
    profile = p.rho * (omega * p.R_mr) ** 3 * area * p.sigma_mr * p.CD0_mr / 8.0
    power = result.quantities['Q_MR'] * omega
    assert power == pytest.approx(thrust * v_i + profile, rel=1e-10)


@pytest.mark.parametrize('condition', [
    FlightCondition.hover(),
    FlightCondition.body_velocity(16.5557, 0.7456, 0.2585),
    FlightCondition.steady(8.0, math.radians(5.0)),
    FlightCondition.steady(12.0, 0.0, math.radians(3.0), math.radians(15.0)),
    FlightCondition.steady(5.0, math.radians(-4.0), 0.0, math.radians(-30.0)),
])
def test_trim_residuals_below_1e9(model, condition):
    result = find_trim(model, condition)
    assert result.success, result.message
    assert result.max_residual < 1e-9
    xdot = model.derivatives(result.state, result.inputs)
    # every rate of the paper's states except the heading rate vanishes; psi_dot is the turn rate
    rates = np.delete(xdot[:11], labels.PSI)
    assert np.max(np.abs(rates)) < 1e-9
    expected_turn = condition.turn_rate if condition.kind == 'airspeed' else 0.0
    assert xdot[labels.PSI] == pytest.approx(expected_turn, abs=1e-9)
    if condition.kind == 'airspeed':
        climb = -xdot[labels.Z_D]
        assert climb == pytest.approx(condition.airspeed * math.sin(condition.flight_path_angle), abs=1e-8)


def test_at_rest_the_accelerations_are_gravity_plus_the_aerodynamic_loads():
    # zero velocity and rates, level: u_dot, v_dot, w_dot = F/m + g (down) and the angular
    # accelerations M/I, with no other term (the air cannot be switched off: ISA density)
    model = XCellModel(load_params('gavrilets'))
    x = np.zeros(model.n_states)
    inputs = [0.0, 0.0, 0.0, 0.0]
    xdot = model.derivatives(x, inputs)
    loads = model.loads_at(x, inputs)
    p = model.params
    expected = np.array(loads.force) / p.m + np.array([0.0, 0.0, p.g])
    assert xdot[labels.VELOCITY] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    inertia = np.array([p.I_xx, p.I_yy, p.I_zz])
    assert xdot[labels.RATES] == pytest.approx(np.array(loads.moment) / inertia, rel=1e-12, abs=1e-12)


def _torque_free_step(p, omega, dt):
    def f(w):
        return np.array(body_accelerations(p.as_tuple(), 0, 0, 0, *w, (0, 0, 0), (0, 0, 0),
                                           (0, 0, 0))[3:])
    k1 = f(omega)
    k2 = f(omega + 0.5 * dt * k1)
    k3 = f(omega + 0.5 * dt * k2)
    k4 = f(omega + dt * k3)
    return omega + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def test_rigid_body_conserves_energy_and_angular_momentum():
    p = load_params('gavrilets')
    inertia = np.array([p.I_xx, p.I_yy, p.I_zz])
    omega = np.array([1.0, 0.3, -2.0])
    energy0 = 0.5 * np.sum(inertia * omega ** 2)
    momentum0 = np.linalg.norm(inertia * omega)
    for _ in range(5000):   # 5 s at 1 ms
        omega = _torque_free_step(p, omega, 1e-3)
    # RK4 at 1 ms on rates of ~2 rad/s: local error ~1e-13, so 1e-9 is a loose bound
    assert 0.5 * np.sum(inertia * omega ** 2) == pytest.approx(energy0, rel=1e-9)
    assert np.linalg.norm(inertia * omega) == pytest.approx(momentum0, rel=1e-9)


def test_mirror_symmetry_of_the_symmetric_parts():
    params = load_params('gavrilets')
    p = params.as_tuple()   # the form the model's functions take
    # fuselage: mirroring v mirrors the side force and leaves the others
    fx, fy, fz = fuselage_forces(p, params.rho, 5.0, 2.0, 0.5, 4.0)
    gx, gy, gz = fuselage_forces(p, params.rho, 5.0, -2.0, 0.5, 4.0)
    assert (gx, gy, gz) == pytest.approx((fx, -fy, fz), rel=1e-15)
    # main rotor: thrust and torque do not depend on the sign of the side velocity
    a = main_rotor(p, params.rho, math.inf, 5.0, 2.0, 0.5, p.Omega_nom, 0.1, math.nan)
    b = main_rotor(p, params.rho, math.inf, 5.0, -2.0, 0.5, p.Omega_nom, 0.1, math.nan)
    assert (a.thrust, a.torque) == pytest.approx((b.thrust, b.torque), rel=1e-14)
    # flapping: mirrored lateral input, roll rate, side velocity and b1s mirror b1s_dot
    model = XCellModel(params)
    x = np.zeros(model.n_states)
    x[[labels.U, labels.V, labels.P, labels.B1S]] = (6.0, 1.5, 0.2, 0.01)
    xm = x.copy()
    xm[[labels.V, labels.P, labels.B1S]] *= -1
    u = np.array([0.1, 0.2, 0.02, 0.01])
    um = u * np.array([1, 1, -1, 1])
    b1s_dot = model.loads_at(x, u).b1s_dot
    assert model.loads_at(xm, um).b1s_dot == pytest.approx(-b1s_dot, rel=1e-14)


def test_lateral_flapping_sign_option_flaps_away_from_the_air():
    # moving right (v > 0) the air comes from the right: the disk must tilt left (b1s_dot < 0)
    for sign, expect_negative in (('physical', True), ('as_printed', False)):
        model = XCellModel(load_params('gavrilets', lateral_flapping_sign=sign))
        x = np.zeros(model.n_states)
        x[labels.V] = 3.0
        b1s_dot = model.loads_at(x, [0.1, 0.2, 0.0, 0.0]).b1s_dot
        assert (b1s_dot < 0) == expect_negative


@pytest.mark.parametrize('mu, mu_z', [(0.0, 0.0), (0.12, 0.0), (0.0, 0.03), (0.0, -0.05), (0.02, 0.04)])
def test_inflow_is_a_root_of_eqs_13_14(mu, mu_z):
    p = load_params('gavrilets')
    a_sigma = p.a_mr * p.sigma_mr
    lam, ct, iterations, limited, _ = solve_inflow(0.1, mu, mu_z, a_sigma, p.eta_w, p.CT_max_mr,
                                                  0.0, False, math.nan)
    ct_blade = 0.5 * a_sigma * ((1 / 3 + mu * mu / 2) * 0.1 + (mu_z - lam) / 2)
    assert not limited and ct == pytest.approx(ct_blade, rel=1e-12)
    momentum = ct / (2 * p.eta_w * math.sqrt(mu * mu + (lam - mu_z) ** 2))
    assert lam == pytest.approx(momentum, abs=1e-12)
    assert iterations < 200


def test_thrust_is_clipped_at_ct_max():
    p = load_params('gavrilets')
    _, ct, _, limited, _ = solve_inflow(0.5, 0.0, 0.0, p.a_mr * p.sigma_mr, p.eta_w, p.CT_max_mr,
                                       0.0, False, math.nan)
    assert limited and ct == p.CT_max_mr


@settings(max_examples=400, deadline=None)
@given(st.floats(0.02, 0.3), st.floats(0.0, 0.3), st.floats(-0.1, 0.1), st.floats(0.0, 0.25),
       st.booleans(), st.floats(allow_nan=True, allow_infinity=True) | st.floats(-0.2, 0.3))
def test_a_warm_start_finds_the_root_of_the_cold_start(theta0, mu, mu_z, ground, johnson,
                                                       guess):
    # issue 27: any guess (NaN, infinite, negative, below mu_z, far off) gives the root of
    # the cold start; the two differ only by the cold start's own stopping error (its last
    # Newton step below 1e-8 leaves about 1e-14 in lambda), so 1e-12. Collectives from
    # 0.02 rad: at zero thrust in hover the root is only defined to the 1e-10 floor that
    # keeps momentum theory off its singularity (SQRT_FLOOR)
    p = load_params('gavrilets')
    args = (theta0, mu, mu_z, p.a_mr * p.sigma_mr, p.eta_w, p.CT_max_mr, ground, johnson)
    cold, warm = solve_inflow(*args, math.nan), solve_inflow(*args, guess)
    assert warm[0] == pytest.approx(cold[0], abs=1e-12)
    assert warm[1] == pytest.approx(cold[1], abs=1e-12) and warm[3:] == cold[3:]


def test_a_warm_start_from_the_last_root_takes_fewer_steps():
    # from one RK4 stage to the next the root moves ~1e-4 of itself: two Newton steps
    # (the second only confirms) instead of the cold start's three to six (the faster
    # step of docs/performance.md)
    p = load_params('gavrilets')
    for mu, mu_z in ((0.0, 0.0), (0.1, -0.01), (0.05, 0.0), (0.2, -0.02)):
        args = (0.1, mu, mu_z, p.a_mr * p.sigma_mr, p.eta_w, p.CT_max_mr, 0.0, True)
        cold = solve_inflow(*args, math.nan)
        warm = solve_inflow(*args, cold[0] * (1.0 + 1e-4))
        assert warm[2] == 2 < cold[2], (mu, mu_z, warm[2], cold[2])


def test_quaternion_and_euler_layouts_agree():
    model = XCellModel(load_params('gavrilets'))
    x = np.array([3.0, -1.0, 0.5, 0.1, -0.2, 0.3, 0.2, -0.1, 1.0, 0.01, -0.02, 0, 0, 0])
    quat = quaternion_from_euler(*x[6:9])
    assert euler_from_quaternion(*quat) == pytest.approx(tuple(x[6:9]), abs=1e-14)
    xq = np.concatenate([x[:6], quat, x[9:]])
    u = [0.1, 0.2, 0.01, -0.01]
    de = model.derivatives(x, u)
    dq = model.derivatives_quaternion(xq, u)
    assert dq[:6] == pytest.approx(de[:6], rel=1e-12, abs=1e-12)
    assert dq[10:] == pytest.approx(de[9:], rel=1e-12, abs=1e-12)


def test_governed_trim_matches_the_constant_speed_trim():
    # in steady state the drive train delivers Q_MR + n_tr Q_TR, so with the governor on the
    # trim is the constant-speed one, with a throttle strictly inside (0, 1)
    from heli_dynamics.physics.engine import throttle
    plain = find_trim(XCellModel(load_params('gavrilets')), FlightCondition.steady(10.0))
    model = XCellModel(load_params('gavrilets', governor=True))
    governed = find_trim(model, FlightCondition.steady(10.0))
    assert governed.success, governed.message
    assert 'Omega_dot' in governed.residuals and governed.max_residual < 1e-9
    assert governed.inputs == pytest.approx(plain.inputs, abs=1e-10)
    delta_t = throttle(model.hot_params, governed.state[labels.OMEGA], governed.state[labels.OMEGA_I])
    assert 0.0 < delta_t < 1.0
