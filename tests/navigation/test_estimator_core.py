"""The estimator's ROS-free core (heli_navigation.estimator) under any message a node
could receive: stamps and values of every kind, in any order (hypothesis). Nothing
raises; what it publishes is finite; a sample that is not a measurement never makes the
estimate worse than dead reckoning would."""
import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from heli_dynamics.sensors.gnss import Origin
from heli_navigation.ekf import NavigationFilter
from heli_navigation.estimator import Estimator
from heli_navigation.spec import FilterSpec

ORIGIN = Origin(math.radians(42.36), math.radians(-71.09), 0.0)
FIELD = np.array([1.9e-5, -5.0e-6, 4.6e-5])
SPEC = FilterSpec.from_sensors(field_horizontal=float(np.hypot(*FIELD[:2])))
G = 9.80665


def _estimator():
    return Estimator(lambda: NavigationFilter(SPEC, ORIGIN, FIELD), 0.02)


def _hover(estimator, seconds, start=0.0):
    """A still vehicle at 10 m over the origin, heading north, its sensors exact; the
    estimates given."""
    out = []
    for k in range(int(round(seconds * 100))):
        t = start + k * 0.01
        estimator.clock(t)
        if k % 20 == 0:
            estimator.gnss_fix(t, ORIGIN.latitude, ORIGIN.longitude, 10.0, True)
            estimator.gnss_velocity(t, (0.0, 0.0, 0.0))
        if k % 2 == 0:
            estimator.baro(t, 101325.0 - 10.0 * 1.225 * G)
            estimator.mag(t, FIELD)
        e = estimator.imu(t, np.zeros(3), np.array([0.0, 0.0, -G]))
        if e is not None:
            out.append(e)
    return out


anything = st.floats(allow_nan=True, allow_infinity=True)
vector = st.lists(anything, min_size=3, max_size=3)
message = st.one_of(
    st.tuples(st.just('imu'), anything, vector, vector),
    st.tuples(st.just('fix'), anything, anything, anything, anything, st.booleans()),
    st.tuples(st.just('vel'), anything, vector),
    st.tuples(st.just('baro'), anything, anything),
    st.tuples(st.just('mag'), anything, vector),
    st.tuples(st.just('clock'), anything))


def _send(estimator, m):
    kind, *args = m
    if kind == 'imu':
        return estimator.imu(args[0], np.array(args[1]), np.array(args[2]))
    {'fix': estimator.gnss_fix, 'vel': estimator.gnss_velocity, 'baro': estimator.baro,
     'mag': estimator.mag, 'clock': estimator.clock}[kind](*args)
    return None


def _finite(e) -> bool:
    return all(np.all(np.isfinite(np.asarray(v, dtype=float)))
               for v in (e.time, e.position, e.attitude, e.velocity_body, e.rates,
                         e.pose_covariance, e.twist_covariance))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(message, max_size=40))
def test_any_messages_between_good_ones_leave_the_estimate_finite_and_near(messages):
    estimator = _estimator()
    _hover(estimator, 2.0)
    before = estimator.nav.position.copy()
    for m in messages:
        e = _send(estimator, m)
        assert e is None or _finite(e)
    # and the flight goes on: good samples after the bad ones give finite estimates
    # (a clock sent far ahead holds the samples back: none then, which is not a bad one)
    start = max(estimator.nav.time, estimator.latest_clock, 2.0)
    start = start + 0.01 if math.isfinite(start) and start < 1e9 else 2.0
    after = _hover(estimator, 2.0, start)
    assert all(_finite(e) for e in after)
    if after and not estimator.restarts:
        # a bad message may be fused only if it passed the gates: within 25 m (the
        # glitch reset's 5 s of refused fixes cannot happen in 40 messages)
        assert np.linalg.norm(after[-1].position - before) < 25.0


def test_the_hover_of_exact_sensors_is_estimated_where_it_is():
    e = _hover(_estimator(), 5.0)[-1]
    assert np.allclose(e.position, [0.0, 0.0, -10.0], atol=0.05), e.position
    assert np.allclose(e.velocity_body, 0.0, atol=0.01)
