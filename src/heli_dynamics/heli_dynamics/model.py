"""The X-Cell 60 model: sums the component loads and forms the state derivatives.

The two state layouts of :mod:`.labels` (Euler for trim and linearization, quaternion
for simulation) share the same loads (:meth:`XCellModel.loads`).

Inputs are ``delta_coll delta_ped delta_lat delta_long`` [rad], eq. (47). The state's
velocities are over the ground; every aerodynamic component sees the velocity relative
to the air (the ``air`` vector: wind, turbulence and the ground, :data:`AIR_FIELDS`), and
the air's density (the ISA at the vehicle's altitude, sampled with the wind).
"""
from __future__ import annotations

import math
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
    quaternion_rates,
    rotate,
)
from .physics.tail_rotor import tail_rotor, tail_rotor_wrench
from .physics.wake import tail_vertical_velocity, wake_factor

#: The air a state is evaluated in, the ``air`` vector of the derivative functions: the
#: wind (steady plus turbulence) in NED [m/s], the turbulence's rotational components in
#: body axes [rad/s] (Etkin's gust rates: the aerodynamic rates are p - p_g, ...), the
#: down coordinate of the ground plane [m] (inf: no ground, out of ground effect) and the
#: air density [kg/m^3] (the ISA at the vehicle's altitude, set by whoever samples the air:
#: once per step in the sim, once per trim; it changes by 1e-4 per metre).
AIR_FIELDS = ('wind_n', 'wind_e', 'wind_d', 'gust_p', 'gust_q', 'gust_r', 'ground_z', 'density')
GROUND_Z, DENSITY = 6, 7


def still_air(ground_z: float = math.inf, density: float = math.nan) -> np.ndarray:
    """An ``air`` vector of calm air of ``density`` [kg/m^3] over a ground plane at
    ``ground_z`` [m, down]."""
    air = np.zeros(len(AIR_FIELDS))
    air[GROUND_Z], air[DENSITY] = ground_z, density
    return air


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
def component_loads(p, rho, rotor_height, u, v, w, p_rate, q_rate, r_rate, p_air, q_air, r_air,
                    a1s, b1s, omega, omega_i, coll, ped, lat, lon, inflow) -> Loads:
    """All aerodynamic loads for air density [kg/m^3], the main-rotor hub's height above the
    ground [m] (inf: none), body velocities relative to the air [m/s], body rates and rates
    relative to the air [rad/s], flapping [rad], rotor speed [rad/s], governor integrator
    [rad] and inputs [rad]; ``p`` is the parameter set as a tuple
    (:meth:`~.params.HeliParams.as_tuple`). Body rates drive the rotor's flapping (an
    inertial effect); the rates relative to the air give the tail's and fins' velocities.
    ``inflow`` holds the main and tail rotors' inflow roots of the last evaluation, the
    warm starts of theirs, and takes these (an empty array: cold starts, nothing kept)."""
    warm = len(inflow) == 2
    mr = main_rotor(p, rho, rotor_height, u, v, w, omega, coll, inflow[0] if warm else math.nan)
    v_i = mr.induced_velocity
    k_lam = wake_factor(p, u, w, v_i)
    w_tail = tail_vertical_velocity(p, w, q_air, v_i, k_lam)
    tr = tail_rotor(p, rho, u, v, w_tail, p_air, r_air, omega, ped,
                    inflow[1] if warm else math.nan)
    if warm:
        inflow[0], inflow[1] = mr.inflow, tr.inflow
    x_mr, y_mr, z_mr, l_mr, m_mr = main_rotor_wrench(p, mr, a1s, b1s)
    y_tr, l_tr, m_tr, n_tr = tail_rotor_wrench(p, tr)
    x_f, y_f, z_f = fuselage_forces(p, rho, u, v, w, v_i)
    y_vf, l_vf, n_vf = vertical_fin(p, rho, u, v, w_tail, r_air, tr.induced_velocity)
    z_ht, m_ht = horizontal_fin(p, rho, u, w, q_air, v_i, k_lam)
    n_drive = yaw_drive_torque(p, omega, omega_i, mr.torque, tr.torque)
    a1s_dot, b1s_dot = flapping_rates(p, a1s, b1s, p_rate, q_rate, u, v, w, omega,
                                      mr.mu, mr.inflow, coll, lat, lon)
    force = (x_mr + x_f, y_mr + y_tr + y_f + y_vf, z_mr + z_f + z_ht)
    moment = (l_mr + l_tr + l_vf, m_mr + m_tr + m_ht, n_drive + n_tr + n_vf)
    return Loads(force, moment, a1s_dot, b1s_dot, mr, tr, k_lam)


@hot
def air_loads(p, x, flap_index, omega_index, dcm, z_d, air, inputs, inflow) -> Loads:
    """The loads of state ``x`` (either layout: flapping and rotor speed at the given
    indices) with body -> NED rotation ``dcm`` and down position ``z_d`` [m] in ``air``
    (``inflow``: the warm starts of :func:`component_loads`)."""
    a1s, b1s = x[flap_index], x[flap_index + 1]
    omega, omega_i = (x[omega_index], x[omega_index + 1]) if p.governor else (p.Omega_nom, 0.0)
    # the wind in body axes: dcm^T w_ned
    wn, we, wd = air[0], air[1], air[2]
    u_air = x[0] - (dcm[0][0] * wn + dcm[1][0] * we + dcm[2][0] * wd)
    v_air = x[1] - (dcm[0][1] * wn + dcm[1][1] * we + dcm[2][1] * wd)
    w_air = x[2] - (dcm[0][2] * wn + dcm[1][2] * we + dcm[2][2] * wd)
    rotor_height = air[GROUND_Z] - z_d + p.h_mr * dcm[2][2]
    return component_loads(p, air[DENSITY], rotor_height, u_air, v_air, w_air, x[3], x[4], x[5],
                           x[3] - air[3], x[4] - air[4], x[5] - air[5], a1s, b1s, omega,
                           omega_i, inputs[0], inputs[1], inputs[2], inputs[3],
                           inflow)


@hot
def _dynamics(p, x, flap_index, omega_index, dcm, z_d, air, inputs, inflow, out) -> None:
    """Fill the body accelerations (out[0:6]), the flapping rates (out[flap_index:+2])
    and, with the governor, the rotor-speed rates (out[omega_index:+2]) of state ``x``."""
    ld = air_loads(p, x, flap_index, omega_index, dcm, z_d, air, inputs, inflow)
    gravity_b = (dcm[2][0] * p.g, dcm[2][1] * p.g, dcm[2][2] * p.g)
    acc = body_accelerations(p, x[0], x[1], x[2], x[3], x[4], x[5], ld.force, ld.moment,
                             gravity_b)
    for k in range(6):
        out[k] = acc[k]
    out[flap_index], out[flap_index + 1] = ld.a1s_dot, ld.b1s_dot
    if p.governor:
        omega, omega_i = x[omega_index], x[omega_index + 1]
        gov = governor_rates(p, omega, omega_i, ld.main_rotor.torque, ld.tail_rotor.torque,
                             acc[5])
        out[omega_index], out[omega_index + 1] = gov


@hot
def euler_derivatives(p, x, inputs, air) -> np.ndarray:
    """d(state)/dt in the Euler layout (see :mod:`.labels`) for float arrays x, inputs
    and ``air`` (:data:`AIR_FIELDS`)."""
    out = np.empty(len(x))
    phi, theta, psi = x[labels.PHI], x[labels.THETA], x[labels.PSI]
    dcm = dcm_from_euler(phi, theta, psi)
    _dynamics(p, x, labels.A1S, labels.OMEGA, dcm, x[labels.Z_D], air, inputs, np.empty(0),
              out)
    out[labels.PHI], out[labels.THETA], out[labels.PSI] = euler_rates(phi, theta, x[3], x[4], x[5])
    out[labels.X_N], out[labels.Y_E], out[labels.Z_D] = rotate(dcm, x[0], x[1], x[2])
    return out


@hot
def quaternion_derivatives(p, x, inputs, air) -> np.ndarray:
    """d(state)/dt in the quaternion layout (see :mod:`.labels`) for float arrays x, inputs
    and ``air`` (:data:`AIR_FIELDS`)."""
    return flight_derivatives(p, x, inputs, (air, np.empty(0)))


@hot
def flight_derivatives(p, x, inputs, env) -> np.ndarray:
    """:func:`quaternion_derivatives` in ``env`` = (air, inflow): the air and the rotors'
    last inflow roots, the warm starts of the inflow solves, updated (the vehicle's
    flight, from one RK4 stage to the next; :func:`component_loads`)."""
    air, inflow = env
    out = np.empty(len(x))
    qw, qx, qy, qz = x[QUAT_W], x[QUAT_W + 1], x[QUAT_W + 2], x[QUAT_W + 3]
    dcm = dcm_from_quaternion(qw, qx, qy, qz)
    _dynamics(p, x, QUAT_A1S, QUAT_OMEGA, dcm, x[QUAT_X_N + 2], air, inputs, inflow, out)
    (out[QUAT_W], out[QUAT_W + 1], out[QUAT_W + 2],
     out[QUAT_W + 3]) = quaternion_rates(qw, qx, qy, qz, x[3], x[4], x[5])
    out[QUAT_X_N], out[QUAT_X_N + 1], out[QUAT_X_N + 2] = rotate(dcm, x[0], x[1], x[2])
    return out


@hot
def force_and_vortex_ring(p, x, inputs, air) -> tuple[float, float, float, float, bool]:
    """The aerodynamic force (body FRD [N]), the main-rotor thrust [N] and whether the main
    rotor is inside the vortex ring boundary, of quaternion-layout state ``x``: what the
    sim publishes, as a few floats out of compiled code (the full Loads costs ~20 us to
    box into Python)."""
    dcm = dcm_from_quaternion(x[QUAT_W], x[QUAT_W + 1], x[QUAT_W + 2], x[QUAT_W + 3])
    loads = air_loads(p, x, QUAT_A1S, QUAT_OMEGA, dcm, x[QUAT_X_N + 2], air, inputs,
                      np.empty(0))
    fx, fy, fz = loads.force
    return fx, fy, fz, loads.main_rotor.thrust, loads.main_rotor.vortex_ring


#: One RK4 step of the quaternion layout, ``(p, x, inputs, air, dt)``; the vehicle's, with
#: the inflow's warm starts, ``(p, x, inputs, (air, inflow), dt)``, and its fixed-step run
#: ``(p, x0, inputs, (air, inflow), dt, steps)`` (compiled with the model).
quaternion_rk4 = rk4_for(quaternion_derivatives)
flight_rk4 = rk4_for(flight_derivatives)
flight_fixed_step_run = fixed_step_run_for(flight_derivatives)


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

    def _air(self, air) -> np.ndarray:
        """A float ``air`` vector; None is calm air at the field's density with no ground."""
        return still_air(math.inf, self.params.rho) if air is None else np.asarray(air, dtype=float)

    @property
    def n_states(self) -> int:
        """Length of the Euler-layout state."""
        return len(self.state_names)

    def derivatives(self, x, inputs, air=None) -> np.ndarray:
        """d(state)/dt in the Euler layout, for state ``x``, inputs [rad] and ``air``
        (:data:`AIR_FIELDS`; default: calm, the field's density, no ground)."""
        return euler_derivatives(self.hot_params, np.asarray(x, dtype=float),
                                 np.asarray(inputs, dtype=float), self._air(air))

    def derivatives_quaternion(self, x, inputs, air=None) -> np.ndarray:
        """d(state)/dt in the quaternion layout, for state ``x``, inputs [rad] and ``air``."""
        return quaternion_derivatives(self.hot_params, np.asarray(x, dtype=float),
                                      np.asarray(inputs, dtype=float), self._air(air))

    def loads_at(self, x, inputs, air=None) -> Loads:
        """The loads of an Euler-layout state in ``air`` (for reports and trim outputs)."""
        x = np.asarray(x, dtype=float)
        dcm = dcm_from_euler(x[labels.PHI], x[labels.THETA], x[labels.PSI])
        return air_loads(self.hot_params, x, labels.A1S, labels.OMEGA, dcm, float(x[labels.Z_D]),
                         self._air(air), np.asarray(inputs, dtype=float), np.empty(0))

    def loads_quaternion(self, x, inputs, air=None) -> Loads:
        """The loads of a quaternion-layout state in ``air``."""
        x = np.asarray(x, dtype=float)
        dcm = dcm_from_quaternion(*x[labels.ATTITUDE])
        return air_loads(self.hot_params, x, QUAT_A1S, QUAT_OMEGA, dcm,
                         float(x[labels.POSITION_NED][2]), self._air(air),
                         np.asarray(inputs, dtype=float), np.empty(0))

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
