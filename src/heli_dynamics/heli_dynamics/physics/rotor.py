"""Rotor thrust, inflow and torque by momentum/blade-element theory, paper eqs. (12)-(16).

Used for both rotors. Nondimensional speeds are relative to the tip speed Omega R:
``mu`` in the disk plane, ``mu_z`` along the rotor shaft, positive in the direction
of the induced flow (down through the main rotor), so that mu_z > 0 raises thrust.
"""
from __future__ import annotations

import math

from ..jit import hot

#: Newton tolerance on the inflow ratio; the trim needs residuals below 1e-9.
INFLOW_TOL = 1e-14
#: Newton iteration cap before the bracketing fall-back takes over.
INFLOW_MAX_NEWTON = 30
#: Keeps the momentum-theory root away from its singularity (mu = 0, lambda = mu_z).
SQRT_FLOOR = 1e-10


class InflowError(ArithmeticError):
    """The inflow iteration found no root (only for non-finite inputs)."""


@hot
def solve_inflow(theta0: float, mu: float, mu_z: float, a_sigma: float,
                 eta_w: float, ct_max: float) -> tuple[float, float, int, bool]:
    """Solve eqs. (13)-(14) together for the inflow ratio and thrust coefficient.

    Returns ``(lambda0, C_T, iterations, limited)``, where ``limited`` tells that
    C_T was clipped to +-ct_max. A safeguarded Newton iteration is used; where it
    does not converge (near the vortex-ring region) bisection on a bracket that
    always exists takes over, so the result is always a root.
    """
    if not (math.isfinite(theta0) and math.isfinite(mu) and math.isfinite(mu_z)):
        raise InflowError('non-finite rotor inputs (theta0, mu, mu_z)', theta0, mu, mu_z)
    mu2 = mu * mu
    k = 0.5 * a_sigma

    def residual(lam):
        ct = k * ((1.0 / 3.0 + 0.5 * mu2) * theta0 + 0.5 * (mu_z - lam))
        clipped = ct > ct_max or ct < -ct_max
        if clipped:
            ct = math.copysign(ct_max, ct)
        d = lam - mu_z
        s = math.sqrt(mu2 + d * d + SQRT_FLOOR * SQRT_FLOOR)
        g = lam - ct / (2.0 * eta_w * s)
        dct = 0.0 if clipped else -0.5 * k
        dg = 1.0 - (dct * s - ct * d / s) / (2.0 * eta_w * s * s)
        return g, dg, ct, clipped

    # start from the hover momentum-theory value of the unclipped blade-element C_T
    ct0 = k * ((1.0 / 3.0 + 0.5 * mu2) * theta0 + 0.5 * mu_z)
    lam = math.copysign(math.sqrt(abs(ct0) / (2.0 * eta_w) + 1e-12), ct0) + mu_z
    for it in range(1, INFLOW_MAX_NEWTON + 1):
        g, dg, ct, clipped = residual(lam)
        if dg <= 0.1:           # flat or reversed slope: leave it to bisection
            break
        step = g / dg
        lam -= step
        if abs(step) < INFLOW_TOL:
            g, dg, ct, clipped = residual(lam)
            return lam, ct, it, clipped
    # bisection: g -> +inf as lam -> +inf and -inf as lam -> -inf
    lo, hi = -1.0, 1.0
    while residual(lo)[0] > 0.0:
        lo *= 2.0
    while residual(hi)[0] < 0.0:
        hi *= 2.0
    newton = it
    for it in range(newton + 1, newton + 200):  # noqa: B007 - the count is returned
        mid = 0.5 * (lo + hi)
        if residual(mid)[0] > 0.0:
            hi = mid
        else:
            lo = mid
        if hi - lo < INFLOW_TOL:
            break
    lam = 0.5 * (lo + hi)
    _, _, ct, clipped = residual(lam)
    return lam, ct, it, clipped


@hot
def torque_coefficient(ct: float, lam: float, mu: float, mu_z: float, sigma: float, cd0: float) -> float:
    """Rotor torque coefficient, eq. (16): induced plus profile part [-]."""
    return ct * (lam - mu_z) + 0.125 * sigma * cd0 * (1.0 + 7.0 / 3.0 * mu * mu)
