"""Johnson's vortex ring model: every analytic slope against a central difference of its
own value, and the curve at zero in-plane speed against its limit as vx -> 0 (issue 25.1)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics.physics import vortex_ring as vr

#: Central-difference step in vz (normalized by v_h): its truncation error is of order
#: h^2 v''' ~ 1e-12 and its rounding error 1e-16 / h ~ 1e-10, so a slope agrees to 1e-6.
H, SLOPE_TOL = 1e-5, 1e-6


def _central(func, vx, vz):
    return (func(vx, vz + H)[0] - func(vx, vz - H)[0]) / (2.0 * H)


in_plane = st.one_of(st.just(0.0), st.floats(0.0, 2.0))


@settings(max_examples=300, deadline=None)
@given(vx=in_plane, vz=st.floats(-4.0, 3.0))
def test_the_climb_branch_slope_is_its_derivative(vx, vz):
    # the largest root is smooth everywhere (no fold) in vx >= 0
    assert vr.momentum_climb(vx, vz)[1] == pytest.approx(_central(vr.momentum_climb, vx, vz),
                                                         abs=SLOPE_TOL, rel=SLOPE_TOL)


@settings(max_examples=300, deadline=None)
@given(vx=in_plane, vz=st.floats(-5.0, -2.05))
def test_the_windmill_branch_slope_is_its_derivative(vx, vz):
    # at vx = 0 the windmill root exists from vz = -2 down, where its slope is infinite:
    # 0.05 short of that fold, the slope is at most 2.5 and smooth
    assert vr.momentum_windmill(vx, vz)[1] == pytest.approx(
        _central(vr.momentum_windmill, vx, vz), abs=SLOPE_TOL, rel=SLOPE_TOL)


@settings(max_examples=300, deadline=None)
@given(vx=st.floats(0.0, 1.0), vz=st.floats(-3.0, 0.5))
def test_the_baseline_slope_is_its_derivative(vx, vz):
    # away from its two joins (A and B, where the bridge meets momentum theory in value and
    # at A in slope, at B in value only) the baseline is smooth
    shift = 0.2 * (vx / vr.VX_C) ** 2
    vz_a, vz_b = vr.VZ_A + shift, vr.VZ_B + shift
    if vx / vr.VX_C > 0.5:
        vz_b += 0.7 * (vz_a - vz_b) * (2.0 * vx / vr.VX_C - 1.0) ** 3
    if any(abs(vz - edge) < 2 * H for edge in (0.0, vz_a, vz_b)):
        return
    assert vr.baseline(vx, vz)[1] == pytest.approx(_central(vr.baseline, vx, vz),
                                                   abs=SLOPE_TOL, rel=SLOPE_TOL)


@pytest.mark.parametrize('vz', np.linspace(-3.0, 0.5, 141))
def test_the_curve_at_zero_in_plane_speed_is_its_own_limit(vz):
    # vx enters every formula squared, so at 1e-7 the curve moves by ~1e-14 from its limit;
    # before the fix the vx = 0 branch differed by up to 3.75 % (vz = -2.05)
    at_zero, _ = vr.johnson_inflow(0.0, vz)
    near, _ = vr.johnson_inflow(1e-7, vz)
    assert at_zero == pytest.approx(near, rel=1e-9, abs=1e-12)


def _unstable_band(vx):
    """The vz interval where d(vz + v)/dvz < 0 (heave damping reversed), on a 1e-4 grid."""
    zs = np.arange(-2.5, 0.0, 1e-4)
    totals = np.array([z + vr.johnson_inflow(vx, z)[0] for z in zs])
    falling = zs[:-1][np.diff(totals) < 0.0]
    return falling.min(), falling.max()


def test_the_heave_unstable_band_at_zero_speed_is_johnsons():
    # Johnson's construction: (vz + v) falls from N (-0.45, 0.85) to X (-1.50, 1.25), with
    # zero slope of vz + v at both (the correction's slope there is -(1 + dv/dvz)); the
    # band is [X, N] up to the 1e-4 grid, at vx = 0 as at its vx -> 0 limit
    low, high = _unstable_band(0.0)
    assert low == pytest.approx(vr.VZ_X, abs=2e-3) and high == pytest.approx(vr.VZ_N, abs=2e-3)
    assert (low, high) == pytest.approx(_unstable_band(1e-7), abs=2e-4)
    assert math.isfinite(low)
