"""The sim's run-time logic without ROS: pacing, command time-out, decimation, settings."""
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_dynamics import runtime
from heli_dynamics.physics.rigid_body import quaternion_from_euler


class FakeClock:
    """A monotonic clock the test moves by hand [s]."""

    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_pacer_follows_wall_time_times_the_factor():
    clock = FakeClock()
    dt = 2.0 ** -7                          # binary fractions: the counts are exact
    pacer = runtime.Pacer(2.0, dt, clock)
    pacer.resync(10.0)
    clock.now += 0.125                      # 0.125 s of wall time at x2: 0.25 s of sim time
    assert pacer.steps_due(10.0) == 32
    assert pacer.steps_due(10.25) == 0      # caught up
    clock.now += 0.01                       # 0.02 s due = 2.56 steps: whole steps only
    assert pacer.steps_due(10.25) == 2 and pacer.lagged == 0.0


def test_pacer_gives_up_catching_up_beyond_the_lag_limit():
    clock = FakeClock()
    pacer = runtime.Pacer(1.0, 0.005, clock)
    pacer.resync(0.0)
    clock.now += runtime.MAX_LAG + 0.5
    assert pacer.steps_due(0.0) == 0
    assert pacer.lagged == pytest.approx(runtime.MAX_LAG + 0.5)
    clock.now += 0.01                       # from the resync on: 0.01 s due, 2 steps
    assert pacer.steps_due(0.0) == 2 and pacer.lagged == 0.0


def test_flat_out_batches_end_after_the_batch_wall_time():
    clock = FakeClock()
    pacer = runtime.Pacer(0.0, 0.005, clock)
    assert pacer.flat_out
    count = 0
    for _ in pacer.batch():
        count += 1
        clock.now += runtime.BATCH_WALL_TIME / 3.5   # past the batch time after 4 steps
    assert count == 4


@pytest.mark.parametrize('rtf', [10.0, 30.0, 60.0, 100.0, 1000.0])
def test_a_factor_beyond_the_machine_runs_as_fast_as_it_can_and_never_stalls(rtf):
    """Issue 26: a machine whose flat-out factor is 33 (as the sim node's on this one),
    ticked as the node's 5-ms timer ticks it. A factor it can reach is achieved to 1 %;
    beyond, the sim runs within 10 % of flat out and says it is short (before: 60 gave
    0.1-2.8 and 1000 froze, each tick resyncing and running nothing)."""
    clock, dt, flat_out = FakeClock(), 0.005, 33.0
    pacer = runtime.Pacer(rtf, dt, clock)
    sim_time, start = 0.0, clock.now
    pacer.resync(sim_time)
    while clock.now - start < 20.0:
        tick = clock.now
        for count in pacer.chunks(sim_time):
            sim_time += count * dt
            clock.now += count * dt / flat_out
        clock.now = max(clock.now, tick + 0.005)   # the next tick, or at once when late
    achieved = sim_time / (clock.now - start)
    assert min(rtf, flat_out) * (0.9 if rtf > flat_out else 0.99) <= achieved <= rtf * 1.01
    assert pacer.short == (rtf > flat_out)


def test_command_timeout_acts_once_with_its_policy_and_can_change():
    timeout = runtime.CommandTimeout(0.5, runtime.HOLD_TRIM, now=0.0)
    assert timeout.expired(0.5) is None            # not beyond the time-out yet
    assert timeout.expired(0.51) == runtime.HOLD_TRIM
    assert timeout.expired(0.6) is None            # once
    timeout.command(1.0)
    timeout.policy = runtime.HOLD_LAST
    assert timeout.expired(1.6) == runtime.HOLD_LAST
    timeout.command(2.0)
    timeout.timeout = 0.0                          # disabled
    assert timeout.expired(1e6) is None


def test_decimation_publishes_each_output_at_its_rate():
    decimator = runtime.Decimator(200.0, {'odom': 50.0, 'imu': 100.0, 'clock': 100.0,
                                          'fast': 1000.0})
    due = [decimator.due(k) for k in range(8)]
    assert [('odom' in d) for d in due] == [True, False, False, False] * 2
    assert [('imu' in d) for d in due] == [True, False] * 4
    assert all('fast' in d for d in due)           # faster than physics: every step


def test_rate_meter_measures_sim_seconds_per_wall_second():
    clock = FakeClock()
    meter = runtime.RateMeter(5.0, clock)
    clock.now += 2.0
    assert meter.read(11.0) == pytest.approx(3.0)
    clock.now += 1.0
    assert meter.read(11.5) == pytest.approx(0.5)


def test_status_line_shows_enu_position_and_attitude_in_degrees():
    attitude = quaternion_from_euler(math.radians(10.0), math.radians(-5.0), math.radians(90.0))
    line = runtime.status_line(12.5, 1.0, (3.0, 4.0, -5.0), attitude, 81.2, 'flying')
    assert 'ENU pos=(   4.00,    3.00,    5.00) m' in line     # east, north, up
    assert 'roll/pitch/heading=( 10.00,  -5.00,   90.00) deg' in line
    assert 'T_MR= 81.20 N' in line and line.endswith('flying')


@pytest.mark.parametrize('name, value', [
    ('command_timeout', 0.0), ('command_timeout', 3600.0), ('on_timeout', 'hold_last'),
    ('joy_axes', [0, -1, 64, 3]), ('joy_scales', [1.0, -1.0, 0.0, 10.0]),
])
def test_good_settings_pass(name, value):
    assert runtime.setting_error(name, value) is None


@pytest.mark.parametrize('name, value, says', [
    ('command_timeout', math.nan, 'command_timeout'), ('command_timeout', -1.0, '[0, 3600]'),
    ('on_timeout', 'garbage', 'hold_trim, hold_last'),
    ('joy_axes', [100, 0, 3, 4], '[-1, 64]'), ('joy_axes', [1, 0, 3], '4 axis'),
    ('joy_scales', [math.nan, 1.0, 1.0, 1.0], 'finite'), ('joy_scales', [1.0, 1.0, 1.0, 1e9], '10'),
    ('physics_rate', 100.0, 'not a run-time setting'),
])
def test_bad_settings_are_refused_with_the_reason(name, value, says):
    error = runtime.setting_error(name, value)
    assert error is not None and says in error and error.startswith(name)


@given(st.lists(st.floats(allow_nan=True, allow_infinity=True), min_size=0, max_size=6))
def test_joy_scales_pass_only_as_four_bounded_finite_numbers(values):
    ok = (len(values) == 4 and all(math.isfinite(v) and abs(v) <= runtime.MAX_JOY_SCALE
                                   for v in values))
    assert (runtime.setting_error('joy_scales', values) is None) == ok


@given(st.lists(st.integers(min_value=-1000, max_value=1000), min_size=0, max_size=6))
def test_joy_axes_pass_only_as_four_indices_in_range(values):
    ok = len(values) == 4 and all(-1 <= v <= runtime.MAX_JOY_AXIS for v in values)
    assert (runtime.setting_error('joy_axes', values) is None) == ok


@settings(max_examples=60, deadline=None)
@given(rates=st.lists(st.floats(1.0, 5000.0), min_size=1, max_size=8),
       steps=st.lists(st.integers(0, 10**9), min_size=1, max_size=20),
       change=st.floats(1.0, 5000.0))
def test_the_tabulated_due_sets_are_the_modulo_rule(rates, steps, change):
    names = [f'out{k}' for k in range(len(rates))]
    decimator = runtime.Decimator(997.0, dict(zip(names, rates)))   # a prime: long periods
    decimator.set_rate(names[0], change)
    for step in steps:
        expected = {n for n in names if step % max(1, round(997.0 / (change if n == names[0]
                                                              else rates[names.index(n)]))) == 0}
        assert decimator.due(step) == expected


@pytest.mark.parametrize('prefix, good', [('', True), ('heli1/', True), ('fleet/heli_2/', True),
                                          ('/heli1/', False), ('a b', False), ('x' * 65, False),
                                          ('héli/', False), ('a\n', False)])
def test_frame_prefixes_are_checked(prefix, good):
    assert (runtime.frame_prefix_error(prefix) is None) == good
