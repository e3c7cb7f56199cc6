"""Tail rotor, computed as the main rotor (paper sec. 2.2.1) in the MR wake, with fin blockage."""
from __future__ import annotations

import math

from ..jit import hot
from .main_rotor import RotorState, rotor_state


@hot
def tail_rotor(p, rho: float, ua: float, va: float, w_tr: float, p_rate: float, r_rate: float,
               omega: float, ped: float, guess: float) -> RotorState:
    """Tail-rotor state; its thrust (to the left, -y) includes the blockage factor f_t.

    Hub velocities: along the shaft v_tr = v - l_tr r + h_tr p, in the disk plane
    u and w_tr (:func:`heli_dynamics.wake.tail_vertical_velocity`). Blade pitch is
    delta_ped + pedal_offset. Rates are relative to the air (body rates less the
    turbulence's rotational components); ``rho`` is the air density [kg/m^3], ``guess``
    the inflow's warm start (NaN: none).
    """
    tip_speed = p.n_tr * omega * p.R_tr
    v_tr = va - p.l_tr * r_rate + p.h_tr * p_rate
    mu = math.sqrt(ua * ua + w_tr * w_tr) / tip_speed
    return rotor_state(ped + p.pedal_offset, mu, v_tr / tip_speed, tip_speed, p.R_tr, p.a_tr,
                       p.sigma_tr, p.CD0_tr, p.eta_w, p.CT_max_tr, rho, 0.0, p.johnson_inflow, p.f_t,
                       guess)


@hot
def tail_rotor_wrench(p, rotor: RotorState) -> tuple:
    """Body force Y [N] and moments L, M, N [N m] of the tail rotor, paper eqs. (55)-(56).

    The TR's own drag torque acts about the body y axis (M = -Q_TR, eq. 56) when
    option ``tail_rotor_torque_axis`` is ``pitch``; with ``yaw`` it enters through
    the drive train as in [G15] (G6) and M is zero here.
    """
    y = -rotor.thrust
    pitch = -rotor.torque if p.tail_rotor_torque_in_pitch else 0.0
    return y, y * p.h_tr, pitch, -y * p.l_tr
