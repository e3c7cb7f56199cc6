"""Gaps in a recorded topic (issue 26): a recorder stopped for 10 s lost 8 s of every
topic and said only that the clock jumped."""
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_flight_test.gaps import GAP_FACTOR, MIN_GAP, MIN_INTERVALS, TopicGaps


def test_a_stop_in_a_steady_topic_is_one_gap_with_its_times():
    gaps = TopicGaps()
    stamps = [0.02 * k for k in range(500)] + [18.0 + 0.02 * k for k in range(100)]
    found = [g for g in map(gaps.add, stamps) if g]
    assert found == [(stamps[499], 18.0)]
    assert gaps.count == 1 and abs(gaps.seconds - (18.0 - stamps[499])) < 1e-12


def test_jitter_bursts_and_rare_topics_are_not_gaps():
    gaps = TopicGaps()
    stamps, t = [], 0.0
    for k in range(2000):               # lockstep bursts: 10 at once, then 0.2 s
        t += 0.2 if k % 10 == 0 else 0.0
        stamps.append(t)
    assert not any(map(gaps.add, stamps))
    latched = TopicGaps()
    assert not any(map(latched.add, [0.0, 100.0, 500.0]))     # too few to judge


@settings(max_examples=200, deadline=None)
@given(st.floats(0.001, 1.0), st.integers(MIN_INTERVALS + 1, 200), st.floats(0.0, 100.0))
def test_a_hole_is_a_gap_exactly_when_it_is_long_enough(period, before, hole):
    gaps = TopicGaps()
    stamps = [period * k for k in range(before)]
    stamps += [stamps[-1] + period + hole + period * k for k in range(5)]
    found = [g for g in map(gaps.add, stamps) if g]
    interval = period + hole
    long_enough = interval > max(GAP_FACTOR * period, MIN_GAP) * (1 + 1e-9)
    short_enough = interval < max(GAP_FACTOR * period, MIN_GAP) * (1 - 1e-9)
    if long_enough:
        assert len(found) == 1
    elif short_enough:
        assert found == []
