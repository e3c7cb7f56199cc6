"""Fuselage drag in the main-rotor downwash ([G15] 15.4.3), centre of pressure at the c.g."""
from __future__ import annotations

import math

from ..jit import hot


@hot
def fuselage_forces(p, rho: float, ua: float, va: float, wa: float, mr_induced_velocity: float) -> tuple:
    """Body forces X, Y, Z [N] of the fuselage drag.

    The vertical velocity seen by the fuselage is w_a - V_i (option
    ``fuselage_downwash`` = ``download``: the downwash pushes the fuselage down, G5)
    or w_a + V_i as printed in [G15].
    """
    if p.fuselage_download:
        w_rel = wa - mr_induced_velocity
    else:
        w_rel = wa + mr_induced_velocity
    speed = math.sqrt(ua * ua + va * va + w_rel * w_rel)
    q = 0.5 * rho * speed
    return -q * p.S_x * ua, -q * p.S_y * va, -q * p.S_z * w_rel
