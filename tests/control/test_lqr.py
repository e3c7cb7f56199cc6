"""The hold controller's design and closed loop, without ROS, on the nonlinear model."""
import math

import numpy as np
import pytest

from heli_control.controller import HoldController
from heli_control.lqr import augmented, design, interpolate
from heli_dynamics import labels
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.physics.rigid_body import euler_from_quaternion
from heli_dynamics.simulator import Simulator
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import linearize

DT = 0.02
SPEEDS = (0.0, 5.0, 10.0)


@pytest.fixture(scope='module')
def plant():
    model = XCellModel(load_params('gavrilets'))
    lins = {v: linearize(model, find_trim(model, FlightCondition.steady(v))) for v in SPEEDS}
    designs = [design(v, l.a, l.b, l.state_names, l.x_trim, l.u_trim, model.input_limits, DT)
               for v, l in lins.items()]
    return model, lins, designs


def test_position_rows_match_the_models_own_kinematics(plant):
    # the augmented rows d(position)/dt against the model's x_n y_e z_d derivatives for a
    # small perturbation of the velocities and angles: perturbations of 1e-5 leave
    # second-order terms of about V d^2 = 10 m/s x 1e-10, summed over six states < 1e-8 m/s
    model, lins, _ = plant
    for lin in lins.values():
        a, _, velocity = augmented(lin.a, lin.b, lin.state_names, lin.x_trim)
        n = len(lin.state_names)
        full = np.zeros(len(model.state_names))
        full[:n] = lin.x_trim
        full[labels.PSI] = 0.0
        dx = np.zeros(n)
        for name in ('u', 'v', 'w', 'phi', 'theta', 'psi'):
            dx[lin.state_names.index(name)] = 1e-5
        rates = lambda x: model.derivatives(x, lin.u_trim)[labels.X_N:labels.Z_D + 1]  # noqa
        perturbed = full.copy()
        perturbed[:n] += dx
        assert np.allclose(rates(full), velocity, atol=1e-12)
        assert np.allclose(rates(perturbed) - rates(full), a[n:n + 3, :n] @ dx, atol=1e-8)


def test_every_design_is_stable_and_interpolation_meets_the_points(plant):
    _, _, designs = plant
    for d in designs:
        assert np.abs(d.closed_loop).max() < 1.0
    x, u, k, _ = interpolate(designs, 5.0)
    assert np.array_equal(k, designs[1].k) and np.array_equal(u, designs[1].u_trim)
    _, u_mid, _, _ = interpolate(designs, 7.5)
    assert np.allclose(u_mid, 0.5 * (designs[1].u_trim + designs[2].u_trim), atol=1e-15)


def _fly(controller, sim, seconds):
    out = []
    for _ in range(int(round(seconds / DT))):
        x = sim.state
        states = np.concatenate([x[0:6], euler_from_quaternion(*x[6:10])])
        sim.set_inputs(controller.update(states, x[12:15]))
        sim.step(4)
        out.append((sim.state[12:15].copy(), sim.state[0]))
    return out


def test_closed_loop_on_the_nonlinear_model_holds_and_flies_forward(plant):
    model, _, designs = plant
    sim = Simulator(model, DT / 4)
    sim.reset(FlightCondition.hover(), 5.0)
    controller = HoldController(designs, model.input_limits, DT)
    controller.set_position([0.0, 2.0, -5.0], 0.0)       # 2 m east
    track = _fly(controller, sim, 15.0)
    assert np.linalg.norm(track[-1][0] - [0.0, 2.0, -5.0]) < 0.05
    controller.set_speed(8.0)
    track = _fly(controller, sim, 20.0)
    assert abs(track[-1][1] - 8.0) < 0.1                 # forward speed [m/s]
    assert abs(track[-1][0][2] + 5.0) < 0.5              # height held
    with pytest.raises(ValueError):
        controller.set_speed(math.nan)
    with pytest.raises(ValueError):
        controller.set_speed(designs[-1].speed + 1.0)


@pytest.mark.parametrize('point, psi', [((1e200, 0.0, -5.0), 0.0), ((math.nan, 0.0, 0.0), 0.0),
                                        ((0.0, 0.0, -5.0), math.inf), ((0.0, 0.0), 0.0)])
def test_a_setpoint_must_be_finite_and_near(point, psi):
    with pytest.raises(ValueError, match='setpoint'):
        HoldController.check_position(point, psi)
