"""Rotor thrust, inflow and torque by momentum/blade-element theory, paper eqs. (12)-(16).

Used for both rotors. Nondimensional speeds are relative to the tip speed Omega R:
``mu`` in the disk plane, ``mu_z`` along the rotor shaft, positive in the direction
of the induced flow (down through the main rotor), so that mu_z > 0 raises thrust.
"""
from __future__ import annotations

import math

from ..jit import hot
from .ground_effect import inflow_factor
from .vortex_ring import departs, departure, in_vortex_ring

#: Tolerance on the inflow ratio; the trim needs residuals below 1e-9.
INFLOW_TOL = 1e-14
#: Newton on momentum theory converges quadratically, the next error about C s^2 after a
#: step s, with C = g''/2g' about 1/lambda (< 1e2 where lambda > 0.01): a step below this
#: leaves an error below INFLOW_TOL, so the loop stops there instead of one step later.
NEWTON_LAST_STEP = 1e-8
#: Newton iteration cap before the bracketing fall-back takes over.
INFLOW_MAX_NEWTON = 30
#: Newton iteration cap from a warm start (the last root), before the cold start instead;
#: from one RK4 stage to the next the root moves by ~1e-4 of itself, two or three steps.
WARM_MAX_NEWTON = 6
#: Smallest lambda - mu_z of a warm start: far above SQRT_FLOOR, where Newton's steps
#: near the singularity are tiny without a root there (from above this, they double the
#: distance to it until the cap hands over to the cold start).
WARM_MIN_GAP = 1e-6
#: Secant steps on Johnson's residual before the bracketing method takes over.
SECANT_STEPS = 12
#: A bound on the curvature ratio g''/2g' of Johnson's residual in lambda (about 1/lambda,
#: lambda >= 0.01 where it departs), used to stop the secant a step early.
SECANT_C_BOUND = 1e3
#: Keeps the momentum-theory root away from its singularity (mu = 0, lambda = mu_z).
SQRT_FLOOR = 1e-10


class InflowError(ArithmeticError):
    """The inflow iteration found no root (only for non-finite inputs)."""


@hot
def solve_inflow(theta0: float, mu: float, mu_z: float, a_sigma: float, eta_w: float,
                 ct_max: float, ground: float, johnson: bool,
                 guess: float) -> tuple[float, float, int, bool, bool]:
    """Solve eqs. (13)-(14) together for the inflow ratio and thrust coefficient.

    ``ground`` is the ground-effect coefficient (R/4z)^2 of :mod:`.ground_effect` (0 out
    of ground effect); with ``johnson``, the induced velocity follows Johnson's model
    (:mod:`.vortex_ring`) where momentum theory is invalid. Returns ``(lambda0, C_T,
    iterations, limited, vortex_ring)``: ``limited`` tells that C_T was clipped to
    +-ct_max, ``vortex_ring`` that the rotor is inside the vortex ring boundary. A
    safeguarded Newton iteration on momentum theory is used; where its root lies where
    Johnson's model departs from momentum theory, secant steps from that root; where
    either does not converge, the Illinois method on a bracket that always exists takes
    over, so the result is always a root.

    ``guess`` (NaN: none) is a warm start, the root of the last solve of this rotor.
    Newton starts there only on the working branch of momentum theory (a positive inflow
    above mu_z by WARM_MIN_GAP, where its residual rises monotonically, so the root is
    the one the cold start reaches); if it does not converge in WARM_MAX_NEWTON steps
    without a flat slope (near the fold of the windmill branch), the cold start takes
    over.
    """
    if not (math.isfinite(theta0) and math.isfinite(mu) and math.isfinite(mu_z)):
        raise InflowError('non-finite rotor inputs (theta0, mu, mu_z)', theta0, mu, mu_z)
    mu2 = mu * mu
    k = 0.5 * a_sigma

    def thrust(lam):
        ct = k * ((1.0 / 3.0 + 0.5 * mu2) * theta0 + 0.5 * (mu_z - lam))
        clipped = ct > ct_max or ct < -ct_max
        if clipped:
            ct = math.copysign(ct_max, ct)
        return ct, clipped

    def momentum(lam):
        """Residual of momentum theory with ground effect, its slope, C_T and the clip.
        Ground effect scales the induced velocity at a given thrust (Cheeseman-Bennett),
        so momentum theory holds for the out-of-ground-effect inflow lam / factor."""
        ct, clipped = thrust(lam)
        free, d_free = lam, 1.0
        if ground != 0.0:
            factor, d_factor = inflow_factor(ground, mu, lam)
            inverse = 1.0 / factor
            free = lam * inverse
            d_free = (factor - lam * d_factor) * inverse * inverse
        d = free - mu_z
        s = math.sqrt(mu2 + d * d + SQRT_FLOOR * SQRT_FLOOR)
        inverse_s = 1.0 / s
        induced = ct * inverse_s / (2.0 * eta_w)
        dct = 0.0 if clipped else -0.5 * k
        d_induced = (dct - ct * d * d_free * inverse_s * inverse_s) * inverse_s / (2.0 * eta_w)
        return free - induced, d_free - d_induced, ct, clipped

    def johnson_point(lam):
        """Johnson's normalization at this inflow: (lam_h, vx, vz) with the hover inflow
        lam_h of the thrust, or lam_h = 0 when the thrust is not positive (momentum theory
        holds there)."""
        ct, _ = thrust(lam)
        if ct <= 0.0:
            return 0.0, 0.0, 0.0
        lam_h = math.sqrt(ct / (2.0 * eta_w))
        return lam_h, mu / lam_h, -mu_z / lam_h

    def residual(lam):
        if johnson:
            lam_h, vx, vz = johnson_point(lam)
            if lam_h > 0.0:
                v, modified = departure(vx, vz)
                if modified:
                    factor, _ = inflow_factor(ground, mu, lam)
                    return lam / factor - lam_h * v
        return momentum(lam)[0]

    def result(lam, iterations):
        """The answer at a root of the full residual, with the vortex ring flag."""
        ct, clipped = thrust(lam)
        vortex_ring = False
        if johnson:
            lam_h, vx, vz = johnson_point(lam)
            vortex_ring = lam_h > 0.0 and in_vortex_ring(vx, vz)
        return lam, ct, iterations, clipped, vortex_ring

    def departs_at(lam):
        """True where Johnson's model departs from momentum theory at this inflow."""
        lam_h, vx, vz = johnson_point(lam)
        return lam_h > 0.0 and departs(vx, vz)

    # Newton on momentum theory: from the warm start, where it applies, then (if that did
    # not converge) from the hover momentum-theory value of the unclipped blade-element C_T
    newton_done = False
    it = 0
    dg = 1.0
    lam = guess
    for cold in (False, True):
        if cold:
            ct0 = k * ((1.0 / 3.0 + 0.5 * mu2) * theta0 + 0.5 * mu_z)
            lam = math.copysign(math.sqrt(abs(ct0) / (2.0 * eta_w) + 1e-12), ct0) + mu_z
        elif not (guess > 0.0 and guess - mu_z > WARM_MIN_GAP):     # False for NaN
            continue
        for it in range(1, (INFLOW_MAX_NEWTON if cold else WARM_MAX_NEWTON) + 1):  # noqa: B007
            g, dg, ct, clipped = momentum(lam)
            if dg <= 0.1:           # flat or reversed slope: leave it to the bracket
                break
            step = g / dg
            lam -= step
            if abs(step) < NEWTON_LAST_STEP:
                newton_done = True
                break
        if newton_done:
            break
    # Johnson departs from momentum theory only in descent (mu_z > 0), so climb and hover
    # skip the check
    if newton_done and not (johnson and mu_z > 0.0 and departs_at(lam)):
        ct, clipped = thrust(lam)
        return lam, ct, it, clipped, False
    # The residual -> +inf as lam -> +inf and -inf as lam -> -inf, so a bracket exists.
    if newton_done:
        # from the momentum root, secant steps on the full residual (superlinear: about
        # five evaluations of Johnson's model); the bracket below only if they stall
        g_at = residual(lam)
        x0, g0 = lam, g_at
        x1 = x0 - g0 / dg        # the momentum residual's slope: a first secant guess
        g1 = residual(x1)
        newton = it
        for it in range(newton + 1, newton + 1 + SECANT_STEPS):
            if g1 == g0:
                break
            x2 = x1 - g1 * (x1 - x0) / (g1 - g0)
            # the secant's next error is about C times the product of its last two steps
            # (C = g''/2g'), so x2 is taken once that product is below INFLOW_TOL / C_BOUND
            if abs(x2 - x1) < INFLOW_TOL or abs((x2 - x1) * (x1 - x0)) < INFLOW_TOL / SECANT_C_BOUND:
                return result(x2, it)
            x0, g0, x1 = x1, g1, x2
            g1 = residual(x1)
        # Johnson's inflow is within a factor 1.4 of momentum theory's, so one end of the
        # bracket is the momentum root and the other is found in steps of a quarter of it
        step = 0.25 * abs(lam) + 1e-9
        if g_at > 0.0:
            hi, g_hi, lo = lam, g_at, lam - step
            g_lo = residual(lo)
            while g_lo > 0.0:
                lo -= step
                step *= 2.0
                g_lo = residual(lo)
        else:
            lo, g_lo, hi = lam, g_at, lam + step
            g_hi = residual(hi)
            while g_hi < 0.0:
                hi += step
                step *= 2.0
                g_hi = residual(hi)
    else:
        lo, hi = -1.0, 1.0
        g_lo, g_hi = residual(lo), residual(hi)
        while g_lo > 0.0:
            lo *= 2.0
            g_lo = residual(lo)
        while g_hi < 0.0:
            hi *= 2.0
            g_hi = residual(hi)
    # Illinois on the bracket
    side = 0
    start = it
    for it in range(start + 1, start + 200):  # noqa: B007 - the count is returned
        mid = (lo * g_hi - hi * g_lo) / (g_hi - g_lo)
        if not lo < mid < hi:
            mid = 0.5 * (lo + hi)
        g_mid = residual(mid)
        if g_mid > 0.0:
            hi, g_hi = mid, g_mid
            if side == 1:
                g_lo *= 0.5
            side = 1
        else:
            lo, g_lo = mid, g_mid
            if side == -1:
                g_hi *= 0.5
            side = -1
        if hi - lo < INFLOW_TOL or g_mid == 0.0:
            break
    return result(mid, it)


@hot
def torque_coefficient(ct: float, lam: float, mu: float, mu_z: float, sigma: float, cd0: float) -> float:
    """Rotor torque coefficient, eq. (16): induced plus profile part [-]."""
    return ct * (lam - mu_z) + 0.125 * sigma * cd0 * (1.0 + 7.0 / 3.0 * mu * mu)
