"""Horizontal and vertical fins with their stall limits ([G15] 15.4.4)."""
from __future__ import annotations

import math

from ..jit import hot


@hot
def vertical_fin(p, rho: float, ua: float, va: float, w_tr: float, r_rate: float,
                 tr_induced_velocity: float) -> tuple:
    """Side force Y [N] and moments L, N [N m] of the vertical fin.

    The fin sees v_vf = v - eps_vf V_i,TR - l_tr r and, in its plane, u and the
    tail's vertical velocity w_tr (:func:`heli_dynamics.wake.tail_vertical_velocity`).
    Lift is capped at the stall value 0.5 rho S (V^2 + v_vf^2).
    """
    v_vf = va - p.eps_vf * tr_induced_velocity - p.l_tr * r_rate
    speed2 = ua * ua + w_tr * w_tr
    y = -0.5 * rho * p.S_vf * (p.CLa_vf * math.sqrt(speed2) + abs(v_vf)) * v_vf
    y_stall = 0.5 * rho * p.S_vf * (speed2 + v_vf * v_vf)
    y = max(-y_stall, min(y_stall, y))
    return y, y * p.h_tr, -y * p.l_tr


@hot
def horizontal_fin(p, rho: float, ua: float, wa: float, q_rate: float, mr_induced_velocity: float,
                   k_lambda: float) -> tuple:
    """Vertical force Z [N] and pitching moment M [N m] of the horizontal stabilizer.

    w_ht = w + l_ht q - K_lambda V_i,MR is the stabilizer's velocity through the air.
    With option ``horizontal_fin_sign`` = ``physical`` a descending tail gets an
    upward force (pitch damping, G4); ``as_printed`` keeps [G15]'s sign.
    """
    w_ht = wa + p.l_ht * q_rate - k_lambda * mr_induced_velocity
    z = 0.5 * rho * p.S_ht * (p.CLa_ht * abs(ua) * w_ht + abs(w_ht) * w_ht)
    if p.physical_horizontal_fin:
        z = -z
    z_stall = 0.5 * rho * p.S_ht * (ua * ua + w_ht * w_ht)
    z = max(-z_stall, min(z_stall, z))
    return z, z * p.l_ht
