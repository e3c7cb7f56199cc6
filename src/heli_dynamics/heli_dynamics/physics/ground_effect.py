"""Ground effect on the main rotor: Cheeseman and Bennett (ARC R&M 3021, 1955).

Their image-vortex result is implemented as they derive it, for the induced velocity at
the same thrust: v_IGE = v_OGE (1 - (R/4z)^2 / (1 + (V/v_i)^2)), z the rotor's height above
the ground and V the speed in the disk plane. Their thrust ratio at constant power,
1/(1 - (R/4z)^2) in hover, holds the induced velocity at its free-air value while the
thrust changes; with momentum theory's v ~ sqrt(T), which the rotor solves with, the same
induced velocity factor gives (1 - (R/4z)^2)^(-2/3) at constant induced power: 1.211
against their 1.333 at z = R/2 (docs/air.md). The formula is singular at z = R/4 and is
used down to z = R/2 (:data:`MIN_HEIGHT_RATIO`): below that the value at R/2 is held. On
its skids the X-Cell's hub is h_mr = 0.235 m = 0.30 R above the ground, so the hold
covers the last 0.15 m of a landing.
"""
from __future__ import annotations

import math

from ..jit import hot

#: Lowest rotor height, in rotor radii, the formula is evaluated at; below it is held.
MIN_HEIGHT_RATIO = 0.5


@hot
def ground_coefficient(radius: float, rotor_height: float) -> float:
    """(R / 4z)^2 for a rotor of ``radius`` [m] at ``rotor_height`` [m] above the ground;
    0 out of ground effect (an infinite or NaN height: no ground)."""
    if not rotor_height < math.inf:
        return 0.0
    ratio = radius / (4.0 * max(rotor_height, MIN_HEIGHT_RATIO * radius))
    return ratio * ratio


@hot
def inflow_factor(coefficient: float, mu: float, inflow: float) -> tuple[float, float]:
    """v_IGE / v_OGE at the in-plane advance ratio ``mu`` and induced inflow ratio
    ``inflow`` (both over the tip speed), and its derivative with respect to the inflow."""
    if coefficient == 0.0:
        return 1.0, 0.0
    lam2, mu2 = inflow * inflow, mu * mu
    total = lam2 + mu2
    if total == 0.0:
        return 1.0 - coefficient, 0.0
    inverse = 1.0 / total
    factor = 1.0 - coefficient * lam2 * inverse
    slope = -coefficient * 2.0 * inflow * mu2 * inverse * inverse
    return factor, slope
