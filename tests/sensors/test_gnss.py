"""GNSS receiver: geodetic fixes against known NED offsets from a known origin, the
latency, dropouts and the error statistics."""
import math

import numpy as np
import pytest

from heli_dynamics.sensors.gnss import Gnss, GnssSpec, Origin

# WGS-84 (NIMA TR8350.2)
A, F = 6378137.0, 1.0 / 298.257223563
E2 = F * (2.0 - F)
ORIGIN = Origin(math.radians(42.3601), math.radians(-71.0942), 30.0)


def _radii(latitude):
    """Meridian and prime-vertical radii of curvature [m] of WGS-84 at a latitude."""
    w = 1.0 - E2 * math.sin(latitude) ** 2
    return A * (1.0 - E2) / w ** 1.5, A / math.sqrt(w)


def _truth_receiver(latency=0.0):
    return Gnss(GnssSpec(latency=latency), ORIGIN, 0.2, np.random.default_rng(0), noisy=False)


def test_the_origin_maps_to_itself():
    gnss = _truth_receiver()
    gnss.measure(0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    fix = gnss.release(0.0)
    assert fix.fix
    assert (fix.latitude, fix.longitude) == pytest.approx((ORIGIN.latitude, ORIGIN.longitude),
                                                          abs=1e-14)
    assert fix.height == pytest.approx(ORIGIN.height, abs=1e-6)


@pytest.mark.parametrize('north, east, down', [(100.0, 0.0, 0.0), (0.0, 150.0, 0.0),
                                               (-120.0, -80.0, -40.0), (60.0, -200.0, 10.0)])
def test_fixes_match_known_offsets_from_the_origin(north, east, down):
    gnss = _truth_receiver()
    gnss.measure(0.0, [north, east, down], [0.0, 0.0, 0.0])
    fix = gnss.release(0.0)
    m, n = _radii(ORIGIN.latitude)
    # first order on the ellipsoid: the flat-earth offsets are off by (d / R) d, 6 mm at
    # 200 m, and the height by d^2 / 2R, 3 mm; 1 cm bounds both
    assert (fix.latitude - ORIGIN.latitude) * (m + ORIGIN.height) == pytest.approx(north, abs=0.01)
    assert ((fix.longitude - ORIGIN.longitude) * (n + ORIGIN.height) * math.cos(ORIGIN.latitude)
            == pytest.approx(east, abs=0.01))
    assert fix.height == pytest.approx(ORIGIN.height - down, abs=0.01)


def test_a_fix_is_delivered_after_the_latency():
    gnss = _truth_receiver(latency=0.1)
    gnss.measure(1.0, [10.0, 0.0, 0.0], [1.0, 2.0, 3.0])
    assert gnss.release(1.05) is None
    fix = gnss.release(1.1)
    assert fix.time == 1.0 and fix.velocity_ned == (1.0, 2.0, 3.0)
    assert gnss.release(1.2) is None   # delivered once


def test_a_dropout_gives_no_fix():
    gnss = _truth_receiver()
    gnss.dropout = True
    gnss.measure(0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    fix = gnss.release(0.0)
    assert not fix.fix and math.isnan(fix.latitude) and math.isnan(fix.height)


def test_errors_have_the_configured_deviation():
    spec = GnssSpec(latency=0.0)
    m, n = _radii(ORIGIN.latitude)
    errors = []
    for seed in range(3000):   # independent receivers: each starts with a settled drift
        gnss = Gnss(spec, ORIGIN, 0.2, np.random.default_rng(seed), noisy=True)
        gnss.measure(0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
        fix = gnss.release(0.0)
        errors.append([(fix.latitude - ORIGIN.latitude) * (m + ORIGIN.height),
                       (fix.longitude - ORIGIN.longitude) * (n + ORIGIN.height)
                       * math.cos(ORIGIN.latitude),
                       ORIGIN.height - fix.height, *fix.velocity_ned])
    errors = np.array(errors)
    # 3000 samples: a deviation to about 1.3 %; 5 %
    np.testing.assert_allclose(np.std(errors[:, :3], axis=0), np.sqrt(spec.position_variance()),
                               rtol=0.05)
    np.testing.assert_allclose(np.std(errors[:, 3:], axis=0), np.sqrt(spec.velocity_variance()),
                               rtol=0.05)


def test_a_bad_origin_is_refused():
    with pytest.raises(ValueError, match='latitude'):
        Origin(math.radians(91.0), 0.0, 0.0)
    with pytest.raises(ValueError, match='finite height'):
        Origin(0.0, 0.0, math.nan)
