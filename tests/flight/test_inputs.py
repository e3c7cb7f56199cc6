"""Flight-test input shapes: timing, signs and sweep frequency, against their definitions."""
import math

import numpy as np
import pytest

from heli_flight_test.inputs import Maneuver

DT = 1e-4  # [s] sampling for the integral checks: error O(DT * amplitude)


def _samples(m, until):
    t = np.arange(0.0, until, DT)
    return t, np.array([m.deviation(x) for x in t])


def test_doublet_is_plus_then_minus_and_zero_outside():
    m = Maneuver('doublet', 'delta_long', 0.01, start=1.0, duration=0.5)
    assert m.deviation(0.99) == 0.0 and m.deviation(3.0) == 0.0
    assert m.deviation(1.1) == 0.01 and m.deviation(1.4) == -0.01
    t, u = _samples(m, 2.0)
    assert np.sum(u) * DT == pytest.approx(0.0, abs=2 * DT * 0.01)


def test_3211_pulse_lengths_are_3_2_1_1_sevenths():
    m = Maneuver('3211', 'delta_lat', 1.0, start=0.0, duration=7.0)
    expected = [1] * 3 + [-1] * 2 + [1] + [-1]
    assert [m.deviation(k + 0.5) for k in range(7)] == expected
    assert m.deviation(7.0) == 0.0


def test_sweep_frequency_rises_exponentially_from_f0_to_f1():
    m = Maneuver('sweep', 'delta_coll', 1.0, start=0.0, duration=20.0, f0=0.2, f1=2.0)
    t, u = _samples(m, 20.0)
    crossings = t[1:][(np.diff(np.sign(u)) != 0) & (t[1:] > DT)]
    # local frequency 1 / (2 spacing) of two zero crossings, at their midpoint, against
    # f0 exp(t ln(f1/f0) / T); the midpoint rule is good to (rate * spacing)^2 / 24 < 0.5 %
    local = 1.0 / (2.0 * np.diff(crossings))
    middle = 0.5 * (crossings[1:] + crossings[:-1])
    expected = 0.2 * np.exp(middle * np.log(10.0) / 20.0)
    assert np.allclose(local, expected, rtol=0.01)
    assert local[-1] == pytest.approx(2.0, rel=0.05)  # last midpoint: a half period before T
    assert np.max(np.abs(u)) == pytest.approx(1.0, abs=1e-3)


@pytest.mark.parametrize('kwargs', [dict(shape='pulse'), dict(duration=0.0), dict(start=-1.0),
                                    dict(amplitude=math.nan),
                                    dict(shape='sweep', f0=2.0, f1=1.0)])
def test_bad_maneuvers_are_refused(kwargs):
    args = dict(shape='doublet', input_name='delta_long', amplitude=0.01, start=1.0, duration=1.0)
    args.update(kwargs)
    with pytest.raises(ValueError):
        Maneuver(**args)
