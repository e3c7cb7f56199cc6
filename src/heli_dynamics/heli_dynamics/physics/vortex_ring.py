"""Mean induced velocity through the vortex ring state: Johnson's empirical model.

W. Johnson, "Model for Vortex Ring State Influence on Rotorcraft Flight Dynamics",
NASA/TP-2005-213477 (2005), pp. 23-24, as read through its MATLAB implementation in
iff-gsc/LADAC (see docs/air.md for what was and was not checked in the TP itself).

Velocities are normalized by the hover induced velocity v_h = sqrt(T / (2 rho A eta_w)):
``vx`` >= 0 is the speed in the disk plane, ``vz`` the axial speed, > 0 climbing
(up through the rotor's thrust direction). Momentum theory gives v = 1/sqrt(vx^2 + (vz + v)^2).
It has no valid root in steep descent, so Johnson (1) bridges its climb branch to its
windmill-brake branch with a cubic between the points A and B (the baseline), and (2)
adds a correction Delta(vz + v) inside the vortex ring boundary D-N-X-E, built from cubics
matched in value and slope, that makes d(vz + v)/d(vz) negative between N and X: the
heave-damping instability of the vortex ring state.
"""
from __future__ import annotations

import math

from ..jit import hot

# baseline model, p. 24
VZ_A, VZ_B, VX_C = -1.50, -2.10, 0.75
# vortex ring boundary and correction, p. 24
VZ_D, VZ_N, VZ_X, VZ_E, VX_M = -0.20, -0.45, -1.50, -2.00, 0.95
#: (vz + v) at the points N and X of the correction.
TOTAL_N, TOTAL_X = 0.85, 1.25
#: Johnson's extra induced loss kappa and instability gain f (f = 0: baseline only).
KAPPA, GAIN = 1.0, 1.0
#: Newton converges quadratically here, so a step below this leaves an error of order its
#: square: the root to about 1e-15 (checked over vx in [0, 0.95], vz in [-2, -0.2]).
_NEWTON_LAST_STEP = 1e-8


@hot
def _momentum_residual(vx: float, vz: float, v: float) -> tuple[float, float]:
    """h(v) = v^2 (vx^2 + (vz + v)^2) - 1 and dh/dv."""
    s = vz + v
    q = vx * vx + s * s
    return v * v * q - 1.0, 2.0 * v * q + 2.0 * v * v * s


@hot
def _momentum_root(vx: float, vz: float, largest: bool) -> tuple[float, float]:
    """The largest (climb branch) or smallest (windmill branch) positive root of
    v^2 (vx^2 + (vz + v)^2) = 1, and dv/dvz, by Newton safeguarded by bisection inside a
    bracket. The largest root lies below the axial one (vx = 0) and below 1/vx, where the
    residual is already >= 0; the smallest is bracketed by a scan up from 0 in steps of 0.1."""
    step = 0.1
    if largest:
        lo, hi = 0.0, -0.5 * vz + math.sqrt(0.25 * vz * vz + 1.0)
        if vx * hi > 1.0:
            hi = 1.0 / vx
    else:
        lo, hi = 0.0, step
        while _momentum_residual(vx, vz, hi)[0] < 0.0:
            lo, hi = hi, hi + step
    v = hi if largest else 0.5 * (lo + hi)
    for _ in range(60):
        h, dh = _momentum_residual(vx, vz, v)
        if h > 0.0:
            hi = v
        else:
            lo = v
        new = v - h / dh if dh != 0.0 else 0.5 * (lo + hi)
        if abs(new - v) < _NEWTON_LAST_STEP:
            v = new
            break
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        v = new
    s = vz + v
    return v, -v * s / (vx * vx + s * s + v * s)


@hot
def momentum_climb(vx: float, vz: float) -> tuple[float, float]:
    """Momentum theory's climb (normal working state) branch, its largest root, and dv/dvz."""
    if vx == 0.0:
        root = math.sqrt(0.25 * vz * vz + 1.0)
        v = -0.5 * vz + root
        return v, -0.5 + 0.25 * vz / root
    return _momentum_root(vx, vz, True)


@hot
def momentum_windmill(vx: float, vz: float) -> tuple[float, float]:
    """Momentum theory's windmill-brake branch (flow up through the disk), and dv/dvz."""
    if vx == 0.0 and vz <= -2.0:
        root = math.sqrt(0.25 * vz * vz - 1.0)
        v = -0.5 * vz - root
        return v, -0.5 - 0.25 * vz / root
    return _momentum_root(vx, vz, False)


@hot
def _cubic_through_origin(z, za, fa, da, zb, fb) -> tuple[float, float]:
    """f(z) = b z + c z^2 + d z^3 with f(za) = fa, f'(za) = da, f(zb) = fb, and f'(z)."""
    # rows (za, za^2, za^3), (1, 2 za, 3 za^2), (zb, zb^2, zb^3); Cramer's rule
    m = ((za, za * za, za ** 3), (1.0, 2.0 * za, 3.0 * za * za), (zb, zb * zb, zb ** 3))
    rhs = (fa, da, fb)

    def det(a):
        return (a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]))

    full = det(m)
    b = det(((rhs[0], m[0][1], m[0][2]), (rhs[1], m[1][1], m[1][2]),
             (rhs[2], m[2][1], m[2][2]))) / full
    c = det(((m[0][0], rhs[0], m[0][2]), (m[1][0], rhs[1], m[1][2]),
             (m[2][0], rhs[2], m[2][2]))) / full
    d = det(((m[0][0], m[0][1], rhs[0]), (m[1][0], m[1][1], rhs[1]),
             (m[2][0], m[2][1], rhs[2]))) / full
    return b * z + c * z * z + d * z ** 3, b + 2.0 * c * z + 3.0 * d * z * z


@hot
def _hermite(z, z0, f0, d0, z1, f1, d1) -> float:
    """The cubic through (z0, f0) and (z1, f1) with slopes d0 and d1, at z."""
    h = z1 - z0
    t = (z - z0) / h
    t2, t3 = t * t, t * t * t
    return ((2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * h * d0
            + (-2 * t3 + 3 * t2) * f1 + (t3 - t2) * h * d1)


@hot
def baseline(vx: float, vz: float) -> tuple[float, float]:
    """Johnson's baseline: momentum theory, with the cubic bridge between A and B for
    vx < VX_C; the induced velocity and its slope dv/dvz."""
    if vz >= 0.0 or vx >= VX_C:
        return momentum_climb(vx, vz)
    shift = 0.2 * (vx / VX_C) ** 2
    vz_a, vz_b = VZ_A + shift, VZ_B + shift
    if vx / VX_C > 0.5:
        vz_b += 0.7 * (vz_a - vz_b) * (2.0 * vx / VX_C - 1.0) ** 3
    if vz > vz_a:
        return momentum_climb(vx, vz)
    if vz < vz_b:
        return momentum_windmill(vx, vz)
    v_a, slope_a = momentum_climb(vx, vz_a)
    v_b, _ = momentum_windmill(vx, vz_b)
    return _cubic_through_origin(vz, vz_a, v_a, slope_a, vz_b, v_b)


@hot
def boundary(vx: float) -> tuple[float, float, float, float]:
    """The vortex ring points D, N, X, E (vz) at in-plane speed vx < VX_M."""
    ratio = 1.0 - (vx / VX_M) ** 2
    middle, half = 0.5 * (VZ_N + VZ_X), 0.5 * (VZ_N - VZ_X)
    vz_n = middle + half * ratio ** 0.2
    vz_x = middle - half * ratio ** 1.5
    return VZ_D, vz_n, vz_x, VZ_E + (vz_x - VZ_X)


@hot
def _region(vx: float, vz: float) -> tuple[bool, bool, float, float, float]:
    """(below A on the baseline bridge, inside the vortex ring boundary, and the points N,
    X, E of :func:`boundary` when inside) at in-plane speed vx >= 0."""
    if vz >= VZ_D or vx >= max(VX_C, VX_M):
        return False, False, 0.0, 0.0, 0.0
    bridged = vx < VX_C and vz < VZ_A + 0.2 * (vx / VX_C) ** 2
    if vx < VX_M:
        _, vz_n, vz_x, vz_e = boundary(vx)
        if vz > vz_e:
            return bridged, True, vz_n, vz_x, vz_e
    return bridged, False, 0.0, 0.0, 0.0


@hot
def in_vortex_ring(vx: float, vz: float) -> bool:
    """True inside Johnson's vortex ring boundary (between D and E, vx < VX_M)."""
    return _region(abs(vx), vz)[1]


@hot
def _correction(vx: float, vz: float, vz_n: float, vz_x: float, vz_e: float) -> float:
    """Johnson's Delta(vz + v) at a point inside the boundary N, X, E of :func:`boundary`."""
    r2 = (vx / VX_M) * (vx / VX_M)
    scale = math.sqrt(1.0 - r2 * r2 * r2)
    v_n, slope_n = baseline(vx, vz_n)
    delta_n, d_delta_n = (TOTAL_N - (vz_n + v_n)) * scale, -(1.0 + slope_n)
    if vz >= vz_n:
        return _hermite(vz, vz_n, delta_n, d_delta_n, VZ_D, 0.0, 0.0)
    v_x, slope_x = baseline(vx, vz_x)
    delta_x, d_delta_x = (TOTAL_X - (vz_x + v_x)) * scale, -(1.0 + slope_x)
    if vz >= vz_x:
        return _hermite(vz, vz_x, delta_x, d_delta_x, vz_n, delta_n, d_delta_n)
    return _cubic_through_origin(vz, vz_x, delta_x, d_delta_x, vz_e, 0.0)[0]


@hot
def departure(vx: float, vz: float) -> tuple[float, bool]:
    """(v / v_h, True) where Johnson's model differs from momentum theory's climb branch
    (the baseline bridge below A for vx < VX_C, or inside the vortex ring boundary), else
    (NaN, False) without solving anything: the rotor's fast check."""
    vx = abs(vx)
    bridged, ring, vz_n, vz_x, vz_e = _region(vx, vz)
    if not (bridged or ring):
        return math.nan, False
    v = baseline(vx, vz)[0]
    if ring:
        v += GAIN * _correction(vx, vz, vz_n, vz_x, vz_e)
    return KAPPA * v, True


@hot
def departs(vx: float, vz: float) -> bool:
    """True where Johnson's model differs from momentum theory's climb branch."""
    bridged, ring, _, _, _ = _region(abs(vx), vz)
    return bridged or ring


@hot
def johnson_inflow(vx: float, vz: float) -> tuple[float, bool]:
    """v / v_h of Johnson's model everywhere, and whether it differs from momentum
    theory's climb branch there (:func:`departure`)."""
    v, modified = departure(vx, vz)
    if modified:
        return v, True
    return momentum_climb(abs(vx), vz)[0], False
