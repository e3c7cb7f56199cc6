"""The X-Cell 60 model: sums the component loads and forms the state derivatives.

The two state layouts of :mod:`.labels` (Euler for trim and linearization, quaternion
for simulation) share the same loads (:meth:`XCellModel.loads`).

Inputs are ``delta_coll delta_ped delta_lat delta_long`` [rad], eq. (47). The air is
still, so body velocities are air velocities.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import labels
from .integrate import fixed_step_run_for, rk4_for
from .jit import hot
from .labels import QUAT_A1S, QUAT_OMEGA, QUAT_W, QUAT_X_N
from .params import HeliParams
from .physics.engine import governor_rates, yaw_drive_torque
from .physics.fins import horizontal_fin, vertical_fin
from .physics.flapping import flapping_rates
from .physics.fuselage import fuselage_forces
from .physics.main_rotor import RotorState, main_rotor, main_rotor_wrench
from .physics.rigid_body import (
    body_accelerations,
    dcm_from_euler,
    dcm_from_quaternion,
    euler_rates,
    gravity_from_euler,
    quaternion_rates,
    rotate,
)
from .physics.tail_rotor import tail_rotor, tail_rotor_wrench
from .physics.wake import tail_vertical_velocity, wake_factor


class Loads(NamedTuple):
    """Aerodynamic loads and rotor states at one instant (body axes, SI)."""

    force: tuple          # X, Y, Z [N] without gravity
    moment: tuple         # L, M, N [N m]
    a1s_dot: float        # [rad/s]
    b1s_dot: float        # [rad/s]
    main_rotor: RotorState
    tail_rotor: RotorState
    k_lambda: float       # MR wake factor at the tail [-]


@hot
def component_loads(p, u, v, w, p_rate, q_rate, r_rate, a1s, b1s, omega, omega_i,
                    coll, ped, lat, lon) -> Loads:
    """All aerodynamic loads for body velocities [m/s], rates [rad/s], flapping [rad],
    rotor speed [rad/s], governor integrator [rad] and inputs [rad]; ``p`` is the
    parameter set as a tuple (:meth:`~.params.HeliParams.as_tuple`)."""
    mr = main_rotor(p, u, v, w, omega, coll)
    v_i = mr.induced_velocity
    k_lam = wake_factor(p, u, w, v_i)
    w_tail = tail_vertical_velocity(p, w, q_rate, v_i, k_lam)
    tr = tail_rotor(p, u, v, w_tail, p_rate, r_rate, omega, ped)
    x_mr, y_mr, z_mr, l_mr, m_mr = main_rotor_wrench(p, mr, a1s, b1s)
    y_tr, l_tr, m_tr, n_tr = tail_rotor_wrench(p, tr)
    x_f, y_f, z_f = fuselage_forces(p, u, v, w, v_i)
    y_vf, l_vf, n_vf = vertical_fin(p, u, v, w_tail, r_rate, tr.induced_velocity)
    z_ht, m_ht = horizontal_fin(p, u, w, q_rate, v_i, k_lam)
    n_drive = yaw_drive_torque(p, omega, omega_i, mr.torque, tr.torque)
    a1s_dot, b1s_dot = flapping_rates(p, a1s, b1s, p_rate, q_rate, u, v, w, omega,
                                      mr.mu, mr.inflow, coll, lat, lon)
    force = (x_mr + x_f, y_mr + y_tr + y_f + y_vf, z_mr + z_f + z_ht)
    moment = (l_mr + l_tr + l_vf, m_mr + m_tr + m_ht, n_drive + n_tr + n_vf)
    return Loads(force, moment, a1s_dot, b1s_dot, mr, tr, k_lam)


@hot
def _dynamics(p, x, flap_index, omega_index, gravity_b, inputs, out) -> None:
    """Fill the body accelerations (out[0:6]), the flapping rates (out[flap_index:+2])
    and, with the governor, the rotor-speed rates (out[omega_index:+2]) of state ``x``."""
    a1s, b1s = x[flap_index], x[flap_index + 1]
    omega, omega_i = (x[omega_index], x[omega_index + 1]) if p.governor else (p.Omega_nom, 0.0)
    ld = component_loads(p, x[0], x[1], x[2], x[3], x[4], x[5], a1s, b1s, omega, omega_i,
                         inputs[0], inputs[1], inputs[2], inputs[3])
    acc = body_accelerations(p, x[0], x[1], x[2], x[3], x[4], x[5], ld.force, ld.moment,
                             gravity_b)
    for k in range(6):
        out[k] = acc[k]
    out[flap_index], out[flap_index + 1] = ld.a1s_dot, ld.b1s_dot
    if p.governor:
        gov = governor_rates(p, omega, omega_i, ld.main_rotor.torque, ld.tail_rotor.torque,
                             acc[5])
        out[omega_index], out[omega_index + 1] = gov


@hot
def euler_derivatives(p, x, inputs) -> np.ndarray:
    """d(state)/dt in the Euler layout (see :mod:`.labels`) for float arrays x, inputs."""
    out = np.empty(len(x))
    phi, theta, psi = x[labels.PHI], x[labels.THETA], x[labels.PSI]
    _dynamics(p, x, labels.A1S, labels.OMEGA, gravity_from_euler(p.g, phi, theta), inputs, out)
    out[labels.PHI], out[labels.THETA], out[labels.PSI] = euler_rates(phi, theta, x[3], x[4], x[5])
    pos = rotate(dcm_from_euler(phi, theta, psi), x[0], x[1], x[2])
    out[labels.X_N], out[labels.Y_E], out[labels.Z_D] = pos
    return out


@hot
def quaternion_derivatives(p, x, inputs) -> np.ndarray:
    """d(state)/dt in the quaternion layout (see :mod:`.labels`) for float arrays x, inputs."""
    out = np.empty(len(x))
    qw, qx, qy, qz = x[QUAT_W], x[QUAT_W + 1], x[QUAT_W + 2], x[QUAT_W + 3]
    dcm = dcm_from_quaternion(qw, qx, qy, qz)
    gravity_b = (dcm[2][0] * p.g, dcm[2][1] * p.g, dcm[2][2] * p.g)
    _dynamics(p, x, QUAT_A1S, QUAT_OMEGA, gravity_b, inputs, out)
    (out[QUAT_W], out[QUAT_W + 1], out[QUAT_W + 2],
     out[QUAT_W + 3]) = quaternion_rates(qw, qx, qy, qz, x[3], x[4], x[5])
    out[QUAT_X_N], out[QUAT_X_N + 1], out[QUAT_X_N + 2] = rotate(dcm, x[0], x[1], x[2])
    return out


#: One RK4 step of the quaternion layout, ``(p, x, inputs, dt)``, and a fixed-step run
#: ``(p, x0, inputs, dt, steps)`` (compiled with the model).
quaternion_rk4 = rk4_for(quaternion_derivatives)
quaternion_fixed_step_run = fixed_step_run_for(quaternion_derivatives)


class XCellModel:
    """Nonlinear X-Cell 60 model for one parameter set (immutable, no ROS)."""

    def __init__(self, params: HeliParams):
        self.params = params
        self.hot_params = params.as_tuple()
        self.governor = bool(params.governor)
        self.state_names = labels.state_names(self.governor)
        self.state_units = labels.state_units(self.governor)
        self.quaternion_state_names = labels.quaternion_state_names(self.governor)
        self.input_names = labels.INPUTS
        self.input_units = labels.INPUT_UNITS

    @property
    def n_states(self) -> int:
        """Length of the Euler-layout state."""
        return len(self.state_names)

    def loads(self, body, a1s, b1s, omega, omega_i, inputs) -> Loads:
        """All aerodynamic loads (:func:`component_loads`) for body velocities and rates
        ``body`` (u v w [m/s], p q r [rad/s]), flapping [rad], rotor speed [rad/s], governor
        integrator [rad] and the four inputs [rad]."""
        u, v, w, p_rate, q_rate, r_rate = (float(value) for value in body)
        coll, ped, lat, lon = (float(value) for value in inputs)
        return component_loads(self.hot_params, u, v, w, p_rate, q_rate, r_rate, float(a1s),
                               float(b1s), float(omega), float(omega_i), coll, ped, lat, lon)

    def derivatives(self, x, inputs) -> np.ndarray:
        """d(state)/dt in the Euler layout, for state ``x`` and inputs [rad]."""
        return euler_derivatives(self.hot_params, np.asarray(x, dtype=float),
                                 np.asarray(inputs, dtype=float))

    def derivatives_quaternion(self, x, inputs) -> np.ndarray:
        """d(state)/dt in the quaternion layout, for state ``x`` and inputs [rad]."""
        return quaternion_derivatives(self.hot_params, np.asarray(x, dtype=float),
                                      np.asarray(inputs, dtype=float))

    def loads_at(self, x, inputs) -> Loads:
        """The loads of an Euler-layout state (for reports and trim outputs)."""
        omega, omega_i = ((x[labels.OMEGA], x[labels.OMEGA_I]) if self.governor
                          else (self.params.Omega_nom, 0.0))
        return self.loads(x[labels.BODY], x[labels.A1S], x[labels.B1S], omega, omega_i, inputs)

    @property
    def input_limits(self) -> tuple:
        """Control limits |delta| [rad] in input order (eq. 47)."""
        p = self.params
        return (p.coll_max, p.ped_max, p.lat_max, p.lon_max)

    def clip_inputs(self, inputs) -> tuple[np.ndarray, list]:
        """Inputs clipped to the control limits, and the names of those that were clipped."""
        limits = np.array(self.input_limits)
        raw = np.asarray(inputs, dtype=float)
        clipped = np.clip(raw, -limits, limits)
        return clipped, [name for name, a, b in zip(self.input_names, raw, clipped) if a != b]
