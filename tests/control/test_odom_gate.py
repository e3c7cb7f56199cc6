"""The odometry the hold controller flies on (issue 26): the findings were a foreign
publisher (frame map, child elsewhere, an old pose) and odom_rate changed to 5 Hz."""
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_control.odom_gate import INTERVAL_RANGE, OdomGate

PERIOD = 0.02


def gate():
    return OdomGate('odom', 'base_link', PERIOD, max_age=0.5)


def test_the_sims_odometry_at_its_rate_is_flown_on():
    g = gate()
    g.clock = 10.0
    assert all(g.refusal('odom', 'base_link', 10.0 + k * PERIOD) is None for k in range(100))


def test_foreign_frames_stale_stamps_and_a_second_publisher_are_refused():
    g = gate()
    g.clock = 10.0
    assert 'expected' in g.refusal('map', 'elsewhere', 10.0) and g.reason == 'frames'
    assert 'stale' in g.refusal('odom', 'base_link', 9.0) and g.reason == 'stale'
    g.publishers = 2
    assert '2 publishers' in g.refusal('odom', 'base_link', 10.0)
    assert g.reason == 'publishers'
    g.publishers = 1
    assert g.refusal('odom', 'base_link', 10.02) is None and g.reason is None


def test_odometry_at_another_rate_than_the_design_is_refused():
    """5 Hz odometry for gains of 50 Hz: every message refused, the reason names both."""
    g = gate()
    reasons = [g.refusal('odom', 'base_link', k * 0.2) for k in range(10)]
    assert reasons[0] is None          # the first has nothing to compare with
    assert all('0.200 s after the last' in r and '50 Hz' in r for r in reasons[1:])
    g = gate()
    g.refusal('odom', 'base_link', 0.0)
    assert g.refusal('odom', 'base_link', 2 * PERIOD) is None   # one message lost


stamps = st.floats(0.0, 100.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(['odom', 'map', '']),
                          st.sampled_from(['base_link', 'elsewhere']), stamps,
                          st.integers(0, 3), st.one_of(st.none(), stamps)), max_size=50))
def test_whatever_arrives_only_the_configured_fresh_steady_odometry_is_flown(messages):
    """The rule stated on its own: the frames, one publisher at most, fresh, and the
    interval from the last message in the frames within INTERVAL_RANGE periods."""
    g, reference = gate(), None
    low, high = (bound * PERIOD for bound in INTERVAL_RANGE)
    for frame, child, stamp, publishers, clock in messages:
        g.publishers, g.clock = publishers, clock
        expected = False
        if (frame, child) == ('odom', 'base_link'):
            expected = (publishers <= 1 and (clock is None or clock - stamp <= 0.5)
                        and (reference is None or low <= stamp - reference <= high))
            reference = stamp
        assert (g.refusal(frame, child, stamp) is None) == expected
